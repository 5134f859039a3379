#include "calibration/threshold_scoring.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "calibration/synthetic_traces.h"
#include "core/monitor/monitor_replay.h"

namespace roverhm {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The candidate's threshold replays, rebuilt only when the sample period changes between runs.
class ReplayPair {
 public:
  explicit ReplayPair(const HealthMonitorParams& p) : p_(p) {}
  void SetPeriod(double T) {
    if (heading_ && T == heading_->period_s()) return;
    heading_.emplace(p_.heading_threshold, T, p_.initial_state);
    velocity_.emplace(p_.velocity_threshold, T, p_.initial_state);
  }
  const ThresholdReplay& heading() const { return *heading_; }
  const ThresholdReplay& velocity() const { return *velocity_; }

 private:
  const HealthMonitorParams& p_;
  std::optional<ThresholdReplay> heading_, velocity_;
};

// A run's outcome over the detector's thresholds: the largest s*, the earliest first alarm at or
// after onset (sampled and interpolated; NaN: none yet).
struct RunOutcome {
  double s_star = 0.0;
  double first_after = kNaN, first_after_interpolated = kNaN;
  void Fold(const RunTrace& run, const std::vector<double>& residual,
            const std::vector<double>& tolerance) {
    s_star =
        std::max(s_star, CalcCriticalScale(run.t_s, residual, tolerance, run.active, run.onset_s));
    if (run.fault_free()) return;
    const FirstAlarms a = FindFirstAlarms(run.t_s, residual, tolerance, run.active, run.onset_s);
    if (std::isnan(a.after_onset_s)) return;
    if (!(a.after_onset_s >= first_after)) first_after = a.after_onset_s;
    if (!(a.after_onset_interpolated_s >= first_after_interpolated))
      first_after_interpolated = a.after_onset_interpolated_s;
  }
};

}  // namespace

const char* ToString(DetectorKind d) {
  switch (d) {
    case DetectorKind::kAdaptive:
      return "adaptive";
    case DetectorKind::kStatic:
      return "static";
    case DetectorKind::kAdaptiveOrStatic:
      return "adaptive-or-static";
  }
  return "?";
}

DetectorKind ParseDetectorKind(const std::string& s, const std::string& option) {
  if (s == "adaptive") return DetectorKind::kAdaptive;
  if (s == "static") return DetectorKind::kStatic;
  if (s == "adaptive-or-static") return DetectorKind::kAdaptiveOrStatic;
  throw std::invalid_argument(option + ": unknown value '" + s +
                              "' (allowed: adaptive|static|adaptive-or-static)");
}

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

CandidateScore TraceScorer::Score(const HealthMonitorParams& candidate, DetectorKind detector,
                                  ScoringWorkspace& ws) const {
  candidate.Validate();
  const bool adaptive = detector != DetectorKind::kStatic;
  const bool fixed = detector != DetectorKind::kAdaptive;
  const double window = detection_.window_s;
  ReplayPair replay(candidate);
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
    if (adaptive) {
      replay.SetPeriod(run.sample_period_s);
      replay.heading().CalcTolerances(run.heading_residual, run.heading_command, health_[i],
                                      ws.heading_tolerance);
      replay.velocity().CalcTolerances(run.velocity_residual, run.velocity_command, health_[i],
                                       ws.velocity_tolerance);
      o.Fold(run, run.heading_residual, ws.heading_tolerance);
      o.Fold(run, run.velocity_residual, ws.velocity_tolerance);
    }
    if (fixed) {
      ws.heading_level.assign(run.t_s.size(), candidate.heading_static.level);
      ws.velocity_level.assign(run.t_s.size(), candidate.velocity_static.level);
      o.Fold(run, run.heading_residual, ws.heading_level);
      o.Fold(run, run.velocity_residual, ws.velocity_level);
    }
    ws.critical_scale[i] = o.s_star;
    // The run's alarm facts, scored by the rule (core/monitor/detection_metrics.h).
    AlarmOutcome alarms;
    alarms.fault_present = !run.fault_free();
    alarms.alarm_before_onset = o.s_star > 1.0;
    alarms.delay_s = o.first_after - run.onset_s;  // NaN when no alarm after onset
    score.false_alarm_runs += IsFalseAlarm(alarms);
    ws.delay_s[i] = ws.interpolated_delay_s[i] = kNaN;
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
  score.false_alarm_rate = n_runs > 0 ? static_cast<double>(score.false_alarm_runs) / n_runs : kNaN;
  score.false_alarm_interval = WilsonScoreInterval(score.false_alarm_runs, n_runs);
  const double faulty = static_cast<double>(score.faulty_runs);
  score.detection_rate = score.faulty_runs > 0 ? score.detected_runs / faulty : kNaN;
  score.mean_delay_s = score.faulty_runs > 0 ? delay_sum / faulty : kNaN;
  score.mean_interpolated_delay_s = score.faulty_runs > 0 ? interpolated_sum / faulty : kNaN;
  score.mean_detected_delay_s = score.detected_runs > 0
                                    ? detected_delay_sum / static_cast<double>(score.detected_runs)
                                    : kNaN;
  return score;
}

CandidateScore TraceScorer::Score(const HealthMonitorParams& candidate,
                                  DetectorKind detector) const {
  ScoringWorkspace ws;
  return Score(candidate, detector, ws);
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
