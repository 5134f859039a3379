#include "studies/montecarlo/run_record.h"

#include <cmath>
#include <exception>
#include <stdexcept>

#include "core/faults/fault.h"
#include "core/plant/rover_state.h"

namespace roverhm {

const char* ToString(Residual r) {
  return r == Residual::kAny ? "any" : ToString(static_cast<ResidualFamily>(static_cast<int>(r)));
}
const char* ToString(ThresholdKind k) { return k == ThresholdKind::kAdaptive ? "adaptive" : "static"; }

namespace {

bool SameNumber(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// alarms.fault_present is not compared: it is the record's fault_type, which SameResult compares.
bool SameDetection(const DetectionRecord& a, const DetectionRecord& b) {
  return SameNumber(a.first_alarm_s, b.first_alarm_s) && SameNumber(a.alarms.delay_s, b.alarms.delay_s) &&
         a.alarms.alarm_before_onset == b.alarms.alarm_before_onset &&
         SameNumber(a.at_risk_s, b.at_risk_s) && a.detected == b.detected;
}

bool SameDecisions(const IsolationResult& a, const IsolationResult& b) {
  if (a.decisions.size() != b.decisions.size()) return false;
  for (size_t i = 0; i < a.decisions.size(); ++i) {
    const IsolationDecision &x = a.decisions[i], &y = b.decisions[i];
    if (x.fault != y.fault || x.wheel != y.wheel || x.side != y.side || !SameNumber(x.time_s, y.time_s) ||
        !SameNumber(x.decided_s, y.decided_s) || x.row != y.row || !SameNumber(x.strength, y.strength) ||
        x.evidence != y.evidence)
      return false;
  }
  return true;
}

bool SameRoc(const RocRecord& a, const RocRecord& b) {
  if (a.false_alarm != b.false_alarm || a.delay_s.size() != b.delay_s.size()) return false;
  for (size_t i = 0; i < a.delay_s.size(); ++i)
    if (!SameNumber(a.delay_s[i], b.delay_s[i])) return false;
  return true;
}

}  // namespace

DetectionRecord MakeDetectionRecord(const DetectionResult& d) {
  DetectionRecord r;
  r.first_alarm_s = d.any_alarm ? d.first_alarm_s : NAN;
  r.alarms = d.alarms;
  r.at_risk_s = d.at_risk_s;
  r.detected = d.detected;
  return r;
}

namespace {

// The residual and threshold columns of a residual group's channels; static thresholds are
// the constant levels of the run's configuration.
struct GroupTraces {
  std::vector<std::vector<double>> residual, adaptive_tol;
  std::vector<double> static_level;
};

GroupTraces TracesOf(const TimeSeries& s, Residual group, const HealthMonitorParams& m) {
  GroupTraces g;
  for (int c = 0; c < m.ChannelsUsed(); ++c) {
    const ResidualChannel ch = ChannelAt(c);
    if (group != Residual::kAny && static_cast<int>(ch.family) != static_cast<int>(group)) continue;
    const ResidualSignals cols = ResidualSignalsOf(c);
    auto column = [&](Signal sig) {
      return cols.wheel < 0 ? s.Column(sig) : s.Column(ColumnName(sig, cols.wheel));
    };
    g.residual.push_back(column(cols.residual));
    g.adaptive_tol.push_back(column(cols.threshold));
    g.static_level.push_back(m.Static(ch.family).level);
  }
  return g;
}

// Alarm series of a group's thresholds scaled by each factor (a sample alarms when any channel
// does), scored like the run itself.
RocRecord Roc(const TimeSeries& s, const GroupTraces& g, ThresholdKind kind,
              std::optional<double> onset, const DetectionParams& p,
              const std::vector<double>& scales) {
  const std::vector<double> t = s.Column(Signal::kTime), active_column = s.Column(Signal::kMonitorActive);
  std::vector<bool> active(t.size());
  for (size_t i = 0; i < t.size(); ++i) active[i] = active_column[i] > 0.5;
  RocRecord roc;
  std::vector<bool> alarm(t.size());
  for (double k : scales) {
    for (size_t i = 0; i < t.size(); ++i) {
      bool a = false;
      for (size_t c = 0; c < g.residual.size() && !a; ++c) {
        const double tol = kind == ThresholdKind::kAdaptive ? g.adaptive_tol[c][i] : g.static_level[c];
        a = std::abs(g.residual[c][i]) > k * tol;
      }
      alarm[i] = a;
    }
    const DetectionResult d = EvaluateDetection(t, alarm, active, onset, p);
    roc.false_alarm.push_back(d.false_alarm ? 1 : 0);
    roc.delay_s.push_back(d.detected ? d.detection_delay_s : NAN);
  }
  return roc;
}

// The record of a run that threw: invalid-configuration for rejected input, error otherwise.
void RecordException(const std::exception& e, RunRecord& rec) {
  rec.status = dynamic_cast<const std::invalid_argument*>(&e) ? RunStatus::kInvalidConfiguration
                                                              : RunStatus::kError;
  rec.reason = e.what();
}

RunRecord BaseRecord(const StudyRun& run) {
  RunRecord rec;
  rec.run_index = run.run_index;
  rec.group = run.group;
  rec.seed = run.config.seed;
  rec.mission_kind = ToString(run.config.mission.kind);
  if (const FaultSpec* f = run.config.FirstFault()) {
    rec.fault_type = ToString(f->type);
    rec.fault_onset_s = f->onset_s;
    rec.fault_magnitude = f->magnitude;
    if (IsWheelFault(f->type)) rec.fault_wheel = WheelName(static_cast<Wheel>(f->wheel));
    for (auto& per_kind : rec.detection)
      for (DetectionRecord& d : per_kind) d.alarms.fault_present = true;
  }
  for (const auto& [k, v] : run.sampled) rec.sampled[k] = v.ToString();
  rec.config_yaml = WriteRunConfig(run.config);
  return rec;
}

}  // namespace

bool RunRecord::SameResult(const RunRecord& o) const {
  for (int r = 0; r < kResidualCount; ++r)
    for (int k = 0; k < 2; ++k)
      if (!SameDetection(detection[r][k], o.detection[r][k]) || !SameRoc(roc[r][k], o.roc[r][k]))
        return false;
  return run_index == o.run_index && group == o.group && seed == o.seed && status == o.status &&
         reason == o.reason && mission_kind == o.mission_kind && fault_type == o.fault_type &&
         fault_wheel == o.fault_wheel && SameNumber(fault_onset_s, o.fault_onset_s) &&
         SameNumber(fault_magnitude, o.fault_magnitude) && completed == o.completed &&
         SameNumber(mission_time_s, o.mission_time_s) && SameNumber(health_min, o.health_min) &&
         SameNumber(health_min_time_s, o.health_min_time_s) &&
         SameNumber(health_min_after_onset, o.health_min_after_onset) && steps == o.steps &&
         rhs_evals == o.rhs_evals && jac_evals == o.jac_evals &&
         SameNumber(simulated_s, o.simulated_s) && sampled == o.sampled &&
         config_yaml == o.config_yaml && SameDecisions(isolation, o.isolation);
}

RunRecord MakeRunRecord(const StudyRun& run, const RunResult& result,
                        const std::vector<double>& roc_scales) {
  RunRecord rec = BaseRecord(run);
  const HybridReport& rep = result.report;
  rec.status = result.status;
  if (!rec.ok()) rec.reason = rep.message;  // who stopped it and when, or the CVODE flag
  rec.completed = result.outcome.completed;
  rec.mission_time_s = rec.completed ? result.outcome.completion_time_s : rep.t_end_s;
  rec.simulated_s = rep.t_end_s;
  rec.steps = rep.stats.steps;
  rec.rhs_evals = rep.stats.rhs_evals;
  rec.jac_evals = rep.stats.jac_evals;
  rec.wall_s = rep.wall_s;
  if (result.monitored) {
    rec.health_min = result.health_min;
    rec.health_min_time_s = result.health_min_time_s;
    rec.health_min_after_onset = result.health_min_after_onset;
    const DetectionParams& dp = run.config.scoring.detection;
    for (Residual g : kResiduals) {
      const int r = static_cast<int>(g);
      const ResidualDetection& det = g == Residual::kAny ? result.detection.any : result.detection.family[r];
      rec.detection[r][0] = MakeDetectionRecord(det.adaptive);
      rec.detection[r][1] = MakeDetectionRecord(det.fixed);
      const GroupTraces traces = TracesOf(result.series, g, run.config.monitor);
      for (ThresholdKind k : kThresholdKinds)
        rec.roc[r][int(k)] = Roc(result.series, traces, k, result.fault_onset_s, dp, roc_scales);
    }
    rec.isolation = result.isolation;
  }
  return rec;
}

RunRecord ExecuteStudyRun(const StudySpec& spec, uint64_t run_index,
                          const TerrainProvider& terrain, const RunResultSink& sink) {
  StudyRun run;
  try {
    run = MakeStudyRun(spec, run_index);
  } catch (const std::exception& e) {
    RunRecord rec;
    rec.run_index = run_index;
    rec.seed = spec.seed;
    try {
      rec.group = spec.GroupOf(run_index).name;
    } catch (const std::exception&) {
    }
    RecordException(e, rec);
    return rec;
  }
  try {
    if (run.config.observer == ObserverMode::kNone)
      throw std::invalid_argument("observer.mode none: a study needs the observer and monitor");
    RunOptions options;
    if (terrain) options.terrain = terrain(run.config);
    const RunResult result = RunMission(run.config, options);
    if (sink) {
      try {
        sink(run, result);
      } catch (const std::exception& e) {  // the run was fine, what consumes it was not
        RunRecord rec = BaseRecord(run);
        rec.status = RunStatus::kError;
        rec.reason = std::string("result sink: ") + e.what();
        return rec;
      }
    }
    return MakeRunRecord(run, result, spec.roc_scales);
  } catch (const std::exception& e) {
    RunRecord rec = BaseRecord(run);
    RecordException(e, rec);
    return rec;
  }
}

}  // namespace roverhm
