#include "mission/mission_runner.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "terrain/dtm_loader.h"
#include "terrain/onboard_map.h"
#include "terrain/synthetic_terrain.h"

namespace roverhm {

std::shared_ptr<const Terrain> BuildTerrain(const TerrainConfig& c) {
  if (c.source == "synthetic") return std::make_shared<HeightField>(MakeSyntheticTerrain(c.synthetic));
  return std::make_shared<HeightField>(LoadDtm(c.source, c.dtm));
}

std::shared_ptr<const Terrain> ObserverTerrain(const RunConfig& c, std::shared_ptr<const Terrain> truth) {
  if (!c.observer_knowledge.onboard_map) return truth;
  const auto* field = dynamic_cast<const HeightField*>(truth.get());
  if (!field)
    throw std::invalid_argument("observer.map.source: onboard: the onboard map resamples a height field, and the "
                                "terrain (" + truth->BriefReport() + ") is not one (use observer.map.source: truth)");
  return std::make_shared<HeightField>(MakeOnboardMap(*field, c.observer_knowledge.map_spacing_m));
}

RoverParameters ObserverParameters(const RunConfig& c) {
  RoverParameters p = c.rover;
  if (c.observer_knowledge.nominal_soil)
    p.traction.peak_friction_coefficient = c.observer_knowledge.soil_peak_friction_coefficient;
  p.body.mass_kg *= c.mismatch.mass_scale;
  p.motor.resistance_ohm *= c.mismatch.motor_resistance_scale;
  p.motor.torque_constant_Nm_per_A *= c.mismatch.motor_torque_scale;
  p.motor.back_emf_constant_Vs_per_rad *= c.mismatch.motor_torque_scale;
  p.motor.viscous_friction_Nms_per_rad *= c.mismatch.friction_scale;
  p.traction.rolling_resistance_coefficient *= c.mismatch.friction_scale;
  return p;
}

std::string RunResult::BriefReport() const {
  std::ostringstream os;
  os << ToString(status);
  if (!report.message.empty()) os << ": " << report.message;
  return os.str();
}

RunStatus RunStatusOf(const HybridReport& report, const MissionOutcome& outcome) {
  if (report.status == HybridStatus::kSolverFailure) return RunStatus::kSolverFailure;
  if (outcome.stop_status) return *outcome.stop_status;
  return outcome.completed ? RunStatus::kCompleted : RunStatus::kTimeLimit;
}

namespace {
std::vector<uint8_t> ActiveAlarms(const std::vector<double>& alarm, const std::vector<double>& active) {
  std::vector<uint8_t> b(alarm.size());
  for (size_t i = 0; i < alarm.size(); ++i) b[i] = alarm[i] > 0.5 && active[i] > 0.5;
  return b;
}
std::vector<double> ColumnOf(const TimeSeries& s, Signal signal, int wheel) {
  return wheel < 0 ? s.Column(signal) : s.Column(ColumnName(signal, wheel));
}
ResidualDetection Evaluate(const std::vector<double>& t, const std::vector<uint8_t>& adaptive,
                           const std::vector<uint8_t>& fixed, const std::vector<bool>& active,
                           std::optional<double> onset, const DetectionParams& p) {
  ResidualDetection d;
  d.adaptive = EvaluateDetection(t, std::vector<bool>(adaptive.begin(), adaptive.end()), active, onset, p);
  d.fixed = EvaluateDetection(t, std::vector<bool>(fixed.begin(), fixed.end()), active, onset, p);
  return d;
}
}  // namespace

RunDetection ScoreDetection(const TimeSeries& s, std::optional<double> onset, const DetectionParams& p) {
  const std::vector<double> t = s.Column(Signal::kTime);
  const std::vector<double> active = s.Column(Signal::kMonitorActive);
  const size_t n = t.size();
  std::vector<bool> is_active(n);
  for (size_t k = 0; k < n; ++k) is_active[k] = active[k] > 0.5;
  RunDetection d;
  std::vector<uint8_t> any_a(n, 0), any_s(n, 0);
  for (ResidualFamily f : kResidualFamilies) {
    std::vector<uint8_t> fam_a(n, 0), fam_s(n, 0);
    for (int i = 0; i < ChannelCount(f); ++i) {
      const int c = ChannelIndex(f, i);
      const ResidualSignals cols = ResidualSignalsOf(c);
      const auto a = ActiveAlarms(ColumnOf(s, cols.alarm, cols.wheel), active);
      const auto st = ActiveAlarms(ColumnOf(s, cols.static_alarm, cols.wheel), active);
      d.channel[c] = Evaluate(t, a, st, is_active, onset, p);
      for (size_t k = 0; k < n; ++k) {
        fam_a[k] |= a[k];
        fam_s[k] |= st[k];
      }
    }
    d.family[static_cast<int>(f)] = Evaluate(t, fam_a, fam_s, is_active, onset, p);
    for (size_t k = 0; k < n; ++k) {
      any_a[k] |= fam_a[k];
      any_s[k] |= fam_s[k];
    }
  }
  d.any = Evaluate(t, any_a, any_s, is_active, onset, p);
  return d;
}

IsolationTraces IsolationTracesOf(const TimeSeries& s) {
  IsolationTraces tr;
  tr.t_s = s.Column(Signal::kTime);
  const std::vector<double> active = s.Column(Signal::kMonitorActive);
  tr.active.assign(active.size(), 0);
  for (size_t k = 0; k < active.size(); ++k) tr.active[k] = active[k] > 0.5;
  for (int c = 0; c < kResidualChannelCount; ++c) {
    const ResidualSignals cols = ResidualSignalsOf(c);
    tr.residual[c] = ColumnOf(s, cols.residual, cols.wheel);
    tr.threshold[c] = ColumnOf(s, cols.threshold, cols.wheel);
    const std::vector<double> alarm = ColumnOf(s, cols.alarm, cols.wheel);
    tr.alarm[c].assign(alarm.size(), 0);
    for (size_t k = 0; k < alarm.size(); ++k) tr.alarm[c][k] = alarm[k] > 0.5;
    const ResidualChannel ch = ChannelAt(c);
    switch (ch.family) {
      case ResidualFamily::kHeading: tr.expected[c] = s.Column(Signal::kHeadingCommand); break;
      case ResidualFamily::kVelocity: tr.expected[c] = s.Column(Signal::kVelocityCommand); break;
      case ResidualFamily::kWheelSpeed: tr.expected[c] = s.Column(ColumnName(Signal::kObserverWheelSpeed, ch.index)); break;
      case ResidualFamily::kMotorCurrent: tr.expected[c] = s.Column(ColumnName(Signal::kObserverMotorCurrent, ch.index)); break;
      case ResidualFamily::kEffort:
        tr.expected[c] = s.Column(ch.index == 0 ? Signal::kObserverLeftVoltage : Signal::kObserverRightVoltage);
        break;
    }
  }
  return tr;
}

void ScoreMonitoredRun(const RunConfig& config, RunResult& result) {
  const double onset = config.FirstFaultOnset();
  if (onset >= 0) result.fault_onset_s = onset;
  if (result.monitored && result.series.RowCount() > 0) {
    const DetectionParams& dp = config.scoring.detection;
    result.detection = ScoreDetection(result.series, result.fault_onset_s, dp);
    result.isolation = IsolateFault(IsolationTracesOf(result.series), config.scoring.isolation);
    const auto h = result.series.Column(Signal::kHealth);
    const auto t = result.series.Column(Signal::kTime);
    result.health_min = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < h.size(); ++i) {
      if (h[i] < result.health_min) {
        result.health_min = h[i];
        result.health_min_time_s = t[i];
      }
      if (result.fault_onset_s && t[i] >= *result.fault_onset_s &&
          !(h[i] >= result.health_min_after_onset)) {
        result.health_min_after_onset = h[i];
        result.health_min_after_onset_time_s = t[i];
      }
    }
  }
}

RoverAgentConfig RealAgentConfig(const RunConfig& config) {
  RoverAgentConfig real;
  real.sample_period_s = config.sample_period_s;
  real.sensors = config.sensors;
  real.navigation = config.navigation;  // the observer runs the same estimator on ideal samples
  real.guidance = config.guidance;
  real.control = config.control;
  real.faults = config.faults;
  real.seed = config.seed;
  real.run_index = config.run_index;
  return real;
}

RoverAgentConfig ObserverAgentConfig(const RunConfig& config) {
  RoverAgentConfig obs = RealAgentConfig(config);
  obs.sensors = SensorParams::Ideal();
  obs.faults.clear();
  return obs;
}

HybridReport IntegrateRun(HybridSystem& system, const RunConfig& config, std::vector<double> atol,
                          Eigen::VectorXd x0, HybridDriverOptions driver, const RunOptions& options) {
  IntegratorOptions io = config.integrator;
  io.atol_vector = std::move(atol);
  auto integrator = MakeIntegrator(system, io);
  driver.restart = config.restart;
  if (options.progress)
    driver.on_sample = [&](long, double t, const Eigen::VectorXd&) { options.progress(t, driver.t_final_s); };
  return RunHybrid(system, *integrator, x0, driver);
}

RunResult RunMission(const RunConfig& config, const RunOptions& options) {
  config.Validate();
  RunResult result;
  std::shared_ptr<const Terrain> terrain = options.terrain ? options.terrain : BuildTerrain(config.terrain);
  result.terrain_description = terrain->BriefReport();

  auto real_model = std::make_shared<RoverModel>(config.rover, terrain);
  // The oracle observer with an exact model is the plant itself; mode none has no observer.
  const bool same = config.observer == ObserverMode::kNone ||
                    (config.mismatch.IsExact() && config.observer_knowledge.IsOracle());
  auto observer_model =
      same ? real_model
           : std::make_shared<RoverModel>(ObserverParameters(config), ObserverTerrain(config, terrain));

  MissionSystemOptions mo;
  mo.observer = config.observer;
  mo.observer_starts_from_navigation = config.observer_knowledge.start_from_navigation;
  mo.stop_when_complete = config.stop_when_complete;
  mo.observer_follows_waypoints = config.observer_follows_waypoints;
  mo.monitor = config.observer != ObserverMode::kNone;
  mo.monitor_params = config.monitor;
  MissionSystem system(real_model, observer_model, config.mission, RealAgentConfig(config),
                       ObserverAgentConfig(config), mo);
  HybridDriverOptions ho;
  ho.t_final_s = config.mission.duration_s;
  result.report = IntegrateRun(system, config, system.AbsoluteTolerances(config.atol_scale),
                               system.InitialState(), ho, options);
  result.outcome = system.outcome();
  result.status = RunStatusOf(result.report, result.outcome);
  result.series = system.series();
  result.monitored = system.monitor() != nullptr;
  ScoreMonitoredRun(config, result);
  return result;
}

}  // namespace roverhm
