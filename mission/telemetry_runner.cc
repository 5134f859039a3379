#include "mission/telemetry_runner.h"

#include "core/sim/telemetry_system.h"

namespace roverhm {

TelemetryRunResult MonitorTelemetry(const RunConfig& config, const TelemetryLog& log,
                                    const RunOptions& options) {
  config.ValidateFields();
  if (config.observer == ObserverMode::kNone)
    throw std::invalid_argument("observer: none: the monitor needs an observer (closed_loop or open_loop)");
  TelemetryRunResult out;
  RunResult& result = out.run;
  std::shared_ptr<const Terrain> terrain = options.terrain ? options.terrain : BuildTerrain(config.terrain);
  result.terrain_description = terrain->BriefReport();
  auto observer_model = std::make_shared<RoverModel>(ObserverParameters(config), terrain);

  RoverAgentConfig obs;
  obs.sample_period_s = log.period_s;
  obs.sensors = SensorParams::Ideal();
  obs.navigation = config.navigation;
  obs.guidance = config.guidance;
  obs.control = config.control;
  obs.seed = config.seed;
  obs.run_index = config.run_index;

  TelemetrySystemOptions to;
  to.observer = config.observer;
  to.observer_follows_waypoints = config.observer_follows_waypoints;
  to.monitor_params = config.monitor;
  TelemetrySystem system(observer_model, config.mission, obs, log, to);

  IntegratorOptions io = config.integrator;
  io.atol_vector = system.AbsoluteTolerances(config.atol_scale);
  auto integrator = MakeIntegrator(system, io);
  Eigen::VectorXd x = system.InitialState();
  HybridDriverOptions ho;
  ho.t_start_s = log.t0_s;
  // Half a period past the last row: its sample is the last one (OnSample stops there).
  ho.t_final_s = log.t0_s + (static_cast<double>(log.LastSample()) + 0.5) * log.period_s;
  if (options.progress)
    ho.on_sample = [&](long, double t, const Eigen::VectorXd&) { options.progress(t, ho.t_final_s); };
  result.report = RunHybrid(system, *integrator, x, ho);
  result.outcome = system.outcome();
  result.status = RunStatusOf(result.report, result.outcome);
  result.series = system.series();
  result.monitored = true;
  out.held_samples = system.held_samples();
  ScoreMonitoredRun(config, result);
  return out;
}

}  // namespace roverhm
