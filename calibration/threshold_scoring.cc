#include "calibration/threshold_scoring.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "calibration/synthetic_traces.h"
#include "core/monitor/monitor_replay.h"

namespace roverhm {

namespace {

// Threshold replays, one per family, rebuilt only when the family's parameters, the initial
// state or the sample period change: one per candidate, never per run (building one allocates
// its ZOH matrices). ForEachTest keeps one per thread, so that consecutive runs of a Score reuse
// it.
class FamilyReplays {
 public:
  const ThresholdReplay& At(ResidualFamily f, const HealthMonitorParams& p, double T) {
    const int i = static_cast<int>(f);
    std::optional<ThresholdReplay>& r = replay_[i];
    if (!r || r->period_s() != T || init_[i] != p.initial_state || !(r->block().params() == p.Threshold(f))) {
      r.emplace(p.Threshold(f), T, p.initial_state);
      init_[i] = p.initial_state;
    }
    return *r;
  }

 private:
  std::array<std::optional<ThresholdReplay>, kResidualFamilyCount> replay_;
  std::array<FilterInit, kResidualFamilyCount> init_{};
};

// A run's outcome over the detector's tests: the largest s*, the earliest first alarm at or
// after onset (sampled and interpolated; NaN: none yet).
struct RunOutcome {
  double s_star = 0.0;
  double first_after = NAN, first_after_interpolated = NAN;
  void Fold(const RunTrace& run, const std::vector<double>& statistic, const std::vector<double>& level) {
    s_star = std::max(s_star, CalcCriticalScale(run.t_s, statistic, level, run.active, run.onset_s));
    if (run.fault_free()) return;
    const FirstAlarms a = FindFirstAlarms(run.t_s, statistic, level, run.active, run.onset_s);
    if (std::isnan(a.after_onset_s)) return;
    if (!(a.after_onset_s >= first_after)) first_after = a.after_onset_s;
    if (!(a.after_onset_interpolated_s >= first_after_interpolated))
      first_after_interpolated = a.after_onset_interpolated_s;
  }
};

bool UsesAdaptive(DetectorKind d) { return d == DetectorKind::kAdaptive || d == DetectorKind::kAdaptiveOrStatic; }
bool UsesStatic(DetectorKind d) { return d == DetectorKind::kStatic || d == DetectorKind::kAdaptiveOrStatic; }

// Folds D_k = ratio of one channel into the running per-sample maximum.
void FoldRatio(const std::vector<double>& statistic, const std::vector<double>& level, std::vector<double>& D) {
  for (size_t k = 0; k < D.size(); ++k) {
    const double d = std::abs(statistic[k]), l = level[k];
    // d > s·l for s < d/l when l > 0; for every s when l ≤ 0 < d (an LPF of order 2 may undershoot).
    const double r = l > 0 ? d / l : (d > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    D[k] = std::max(D[k], r);
  }
}

}  // namespace

const char* ToString(DetectorKind d) {
  switch (d) {
    case DetectorKind::kAdaptive: return "adaptive";
    case DetectorKind::kStatic: return "static";
    case DetectorKind::kAdaptiveOrStatic: return "adaptive-or-static";
    case DetectorKind::kCusum: return "cusum";
  }
  return "?";
}

DetectorKind ParseDetectorKind(const std::string& s, const std::string& option) {
  if (s == "adaptive") return DetectorKind::kAdaptive;
  if (s == "static") return DetectorKind::kStatic;
  if (s == "adaptive-or-static") return DetectorKind::kAdaptiveOrStatic;
  if (s == "cusum") return DetectorKind::kCusum;
  throw std::invalid_argument(option + ": unknown value '" + s +
                              "' (allowed: adaptive|static|adaptive-or-static|cusum)");
}

DetectorKind DetectorKindOf(Detector d) {
  switch (d) {
    case Detector::kAdaptive: return DetectorKind::kAdaptive;
    case Detector::kStatic: return DetectorKind::kStatic;
    case Detector::kCusum: return DetectorKind::kCusum;
  }
  return DetectorKind::kAdaptive;
}

// ---- AlarmProfile ----

const AlarmRecord* AlarmProfile::FirstBefore(double scale) const {
  for (const AlarmRecord& r : before)
    if (r.ratio > scale) return &r;
  return nullptr;
}

const AlarmRecord* AlarmProfile::FirstAfter(double scale) const {
  for (const AlarmRecord& r : after)
    if (r.ratio > scale) return &r;
  return nullptr;
}

double AlarmProfile::DelayAt(double scale) const {
  if (!fault_present) return NAN;
  const AlarmRecord* a = FirstAfter(scale);
  return a ? a->t_s - onset_s : NAN;
}

bool AlarmProfile::DetectedAt(double scale, double window_s) const {
  return fault_present && !FalseAlarmAt(scale) && DelayAt(scale) <= window_s;
}

double AlarmProfile::AtRiskAt(double scale) const {
  const AlarmRecord* fa = FirstBefore(scale);
  return fa ? fa->at_risk_s : at_risk_s;
}

// ---- TraceScorer ----

TraceScorer::TraceScorer(const std::vector<RunTrace>& runs, const HealthMonitorParams& monitor,
                         const DetectionParams& detection)
    : runs_(&runs), detection_(detection) {
  monitor.Validate();
  detection_.Validate("scoring.detection");
  health_.reserve(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    runs[i].Validate("runs[" + std::to_string(i) + "]");
    health_.push_back(ReplayTraceHealth(runs[i], monitor));
  }
}

template <class Visit>
void TraceScorer::ForEachTest(long i, const HealthMonitorParams& candidate, DetectorKind detector,
                              ScoringWorkspace& ws, Visit&& visit) const {
  const RunTrace& run = (*runs_)[i];
  thread_local FamilyReplays replay;
  const int channels = std::min(candidate.ChannelsUsed(), run.ChannelCount());
  const size_t n = run.t_s.size();
  for (int c = 0; c < channels; ++c) {
    const ResidualFamily f = ChannelAt(c).family;
    const ChannelSeries series = run.Channel(c, health_[i]);
    if (UsesAdaptive(detector)) {
      replay.At(f, candidate, run.sample_period_s).CalcSeries(series, ws.level);
      visit(run.residual[c], ws.level);
    }
    if (UsesStatic(detector)) {
      ws.level.assign(n, candidate.Static(f).level);
      visit(run.residual[c], ws.level);
    }
    if (detector == DetectorKind::kCusum) {
      replay.At(f, candidate, run.sample_period_s).CalcSeries(series, ws.statistic, &ws.cusum);
      ws.level.assign(n, candidate.Threshold(f).cusum.threshold);
      visit(ws.cusum, ws.level);
    }
  }
}

CandidateScore TraceScorer::Score(const HealthMonitorParams& candidate, DetectorKind detector,
                                  ScoringWorkspace& ws) const {
  candidate.Validate();
  const double window = detection_.window_s;
  const long n_runs = run_count();
  ws.critical_scale.resize(n_runs);
  ws.delay_s.resize(n_runs);
  ws.interpolated_delay_s.resize(n_runs);

  CandidateScore score;
  score.runs = n_runs;
  double delay_sum = 0.0, detected_delay_sum = 0.0, interpolated_sum = 0.0;
  for (long i = 0; i < n_runs; ++i) {
    const RunTrace& run = (*runs_)[i];
    RunOutcome o;
    ForEachTest(i, candidate, detector, ws,
                [&](const std::vector<double>& d, const std::vector<double>& l) { o.Fold(run, d, l); });
    ws.critical_scale[i] = o.s_star;
    // The run's alarm facts, scored by the rule (core/monitor/detection_metrics.h).
    AlarmOutcome alarms;
    alarms.fault_present = !run.fault_free();
    alarms.alarm_before_onset = o.s_star > 1.0;
    alarms.delay_s = o.first_after - run.onset_s;  // NaN when no alarm after onset
    score.false_alarm_runs += IsFalseAlarm(alarms);
    ws.delay_s[i] = ws.interpolated_delay_s[i] = NAN;
    if (run.fault_free()) continue;
    ++score.faulty_runs;
    const bool detected = DetectedWithin(alarms, window);
    const double delay = alarms.delay_s;
    ws.delay_s[i] = detected ? delay : window;
    ws.interpolated_delay_s[i] =
        detected ? std::min(o.first_after_interpolated - run.onset_s, window) : window;
    delay_sum += ws.delay_s[i];
    interpolated_sum += ws.interpolated_delay_s[i];
    if (detected) {
      ++score.detected_runs;
      detected_delay_sum += delay;
    }
  }
  score.false_alarm_rate = n_runs > 0 ? static_cast<double>(score.false_alarm_runs) / n_runs : NAN;
  score.false_alarm_interval = WilsonScoreInterval(score.false_alarm_runs, n_runs);
  const double faulty = static_cast<double>(score.faulty_runs);
  score.detection_rate = score.faulty_runs > 0 ? score.detected_runs / faulty : NAN;
  score.mean_delay_s = score.faulty_runs > 0 ? delay_sum / faulty : NAN;
  score.mean_interpolated_delay_s = score.faulty_runs > 0 ? interpolated_sum / faulty : NAN;
  score.mean_detected_delay_s = score.detected_runs > 0
                                    ? detected_delay_sum / static_cast<double>(score.detected_runs)
                                    : NAN;
  return score;
}

CandidateScore TraceScorer::Score(const HealthMonitorParams& candidate,
                                  DetectorKind detector) const {
  ScoringWorkspace ws;
  return Score(candidate, detector, ws);
}

std::vector<AlarmProfile> TraceScorer::CalcAlarmProfiles(const HealthMonitorParams& candidate,
                                                         DetectorKind detector) const {
  candidate.Validate();
  ScoringWorkspace ws;
  std::vector<double> D;
  std::vector<AlarmProfile> out(static_cast<size_t>(run_count()));
  for (long i = 0; i < run_count(); ++i) {
    const RunTrace& run = (*runs_)[i];
    D.assign(run.t_s.size(), 0.0);
    ForEachTest(i, candidate, detector, ws,
                [&](const std::vector<double>& d, const std::vector<double>& l) { FoldRatio(d, l, D); });
    AlarmProfile& p = out[i];
    p.fault_present = !run.fault_free();
    p.onset_s = run.onset_s;
    double at_risk = 0.0;
    double best_before = 0.0, best_after = 0.0;
    for (long k = 0; k < run.size(); ++k) {
      if (!run.active[k]) continue;
      const bool before = run.fault_free() || run.t_s[k] < run.onset_s;
      if (before && D[k] > best_before) {
        best_before = D[k];
        p.before.push_back({D[k], run.t_s[k], at_risk});
      } else if (!before && D[k] > best_after) {
        best_after = D[k];
        p.after.push_back({D[k], run.t_s[k], at_risk});
      }
      // The interval [t_k, t_{k+1}) of an active sample before the onset is time at risk.
      if (before && k + 1 < run.size())
        at_risk += (run.fault_free() ? run.t_s[k + 1] : std::min(run.t_s[k + 1], run.onset_s)) - run.t_s[k];
    }
    p.at_risk_s = at_risk;
  }
  return out;
}

double BenchmarkScoring(int runs, int samples, int repeats) {
  if (runs < 1 || samples < 2 || repeats < 1)
    throw std::invalid_argument("BenchmarkScoring: need runs >= 1, samples >= 2, repeats >= 1");
  std::vector<RunTrace> traces;
  traces.reserve(runs);
  for (int i = 0; i < runs; ++i) {
    SyntheticTraceSpec spec;
    spec.samples = samples;
    spec.noise_correlation_s = 0.2;
    if (i % 2) {
      spec.onset_s = 0.5 * samples * spec.sample_period_s;
      spec.heading_step_rad = 0.1;
    }
    traces.push_back(MakeSyntheticTrace(spec, 1, static_cast<uint64_t>(i)));
  }
  const HealthMonitorParams params;
  const TraceScorer scorer(traces, params);
  ScoringWorkspace ws;
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    scorer.Score(params, DetectorKind::kAdaptive, ws);
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace roverhm
