#include "mission/telemetry_runner.h"

#include "core/sim/telemetry_system.h"

namespace roverhm {

namespace {
// The mission with its start where the rover's navigation put it at the log's first row:
// x_meas, y_meas and heading_est when the log carries it (else heading_meas) — what
// observer.start.source: navigation gives a simulated run's observer at sample 0.
MissionSpec StartFromNavigation(MissionSpec mission, const TelemetryLog& log) {
  if (log.real.empty()) return mission;  // TelemetrySystem refuses an empty log
  const Measurement& first = log.real.front().measurement;
  mission.start = {first.x_m, first.y_m};
  mission.start_heading_rad = first.heading_rad;
  const std::vector<SignalColumn> cols = SignalColumns(false, false);
  for (size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].signal != Signal::kHeadingEstimate) continue;
    const auto it = log.rover_columns.find(static_cast<int>(i));
    if (it != log.rover_columns.end()) mission.start_heading_rad = it->second.front();
  }
  return mission;
}
}  // namespace

TelemetryRunResult MonitorTelemetry(const RunConfig& config, const TelemetryLog& log,
                                    const RunOptions& options) {
  config.ValidateFields();
  if (config.observer == ObserverMode::kNone)
    throw std::invalid_argument("observer: none: the monitor needs an observer (closed_loop or open_loop)");
  TelemetryRunResult out;
  RunResult& result = out.run;
  std::shared_ptr<const Terrain> terrain = options.terrain ? options.terrain : BuildTerrain(config.terrain);
  result.terrain_description = terrain->BriefReport();
  // The observer knows the map, soil and start config.observer_knowledge gives it; the truth of
  // a log's start is unknown, so `truth` there is mission.start, the pose the operator gives.
  auto observer_model = std::make_shared<RoverModel>(ObserverParameters(config), ObserverTerrain(config, terrain));

  TelemetrySystemOptions to;
  to.observer = config.observer;
  to.observer_follows_waypoints = config.observer_follows_waypoints;
  to.monitor_params = config.monitor;
  to.soil_estimator = ObserverSoilEstimator(config);
  // The system takes the observer's sample period from the log.
  const MissionSpec mission =
      config.observer_knowledge.start_from_navigation ? StartFromNavigation(config.mission, log) : config.mission;
  TelemetrySystem system(observer_model, mission, ObserverAgentConfig(config), log, to);

  HybridDriverOptions ho;
  ho.t_start_s = log.t0_s;
  // Half a period past the last row: its sample is the last one (OnSample stops there).
  ho.t_final_s = log.t0_s + (static_cast<double>(log.LastSample()) + 0.5) * log.period_s;
  result.report = IntegrateRun(system, config, system.AbsoluteTolerances(config.atol_scale),
                               system.InitialState(), ho, options);
  result.outcome = system.outcome();
  result.status = RunStatusOf(result.report, result.outcome);
  result.series = system.series();
  result.monitored = true;
  out.held_samples = system.held_samples();
  ScoreMonitoredRun(config, result);
  return out;
}

}  // namespace roverhm
