// Scoring candidate detectors on stored runs: false alarms and detection delays of the monitor
// with other threshold or CUSUM parameters, by replay (core/monitor/monitor_replay.h) instead of
// simulation. This is exact, not an approximation: before its first alarm a detector has no
// influence on the plant, the observer, the residuals or the health, so the recorded residuals,
// commands, map features and vital signals are what the rover would have produced with any
// candidate.
//
// Detector. Every channel the candidate runs (HealthMonitorParams::ChannelsUsed, of those the
// trace holds) reduces to a decision statistic d_k ≥ 0 and a level ℓ_k > 0, with an alarm at an
// active sample where d_k > s·ℓ_k (s = 1: the candidate itself; s ≠ 1: every level scaled, for
// ROC curves):
//   kAdaptive          d = |R_k|, ℓ = ΔR_tol,k   (ThresholdReplay of the family's parameters)
//   kStatic            d = |R_k|, ℓ = the family's static level
//   kCusum             d = G_k, the CUSUM statistic without restart (ThresholdReplay::CalcSeries:
//                      up to the first alarm it is the monitor's), ℓ = the family's h
//   kAdaptiveOrStatic  either of the first two.
// A run alarms when any of its channels does. Per run, with onset t_f (fault-free: no onset),
// the alarm facts go to the scoring rule (core/monitor/detection_metrics.h):
//   false alarm   an alarm at some t_k < t_f (any alarm in a fault-free run)
//   delay         δ = t_a − t_f, t_a the first alarm at t_k ≥ t_f; detected iff no false alarm
//                 and δ ≤ window (the scorer's DetectionParams::window_s, the run configuration's
//                 scoring.detection.window_s); a run that is not detected — missed, or a faulty
//                 run that false-alarmed before its onset — counts as δ = window
//   s*            the critical scale: the largest, over channels and samples before onset, of
//                 d_k/ℓ_k — the run false-alarms iff s* > 1, and would with every level scaled
//                 by s iff s* > s (used by the tuning constraint)
// (EvaluateDetection of the replayed alarm series gives the same verdict, run by run).
// Over N runs, F of them faulty:
//   false_alarm_rate   = #false alarms / N,  with its Wilson 95 % interval
//   detection_rate     = #detected / F
//   mean_delay_s       = (1/F) Σ_faulty (δ if detected, else window)
//   mean_detected_delay_s over the detected runs only
//   mean_interpolated_delay_s  as mean_delay_s with δ̃ = t̃ − t_f, t̃ the first alarm's crossing
//                      time interpolated within its sample interval (FindFirstAlarms): within one
//                      sample period of mean_delay_s, but continuous in the thresholds where the
//                      sampled delay is a staircase (the tuning objective, threshold_tuning.h).
//
// Alarm profiles (CalcAlarmProfiles): what a run does at EVERY scale s at once. Let
// D_k = max over channels of d_k/ℓ_k. A run's first alarm before onset at scale s is the first
// pre-onset sample with D_k > s: the first of the pre-onset upper records of D (samples where
// D exceeds every earlier pre-onset D) above s; likewise after onset. A profile keeps those two
// record lists with their times and times at risk (active time before the sample), so ROC
// curves, false alarms per hour and detection rates at a chosen false-alarm rate follow for any
// s in O(records) (studies/calibrate/detectors_command.h).
//
// Cost. The health H_f is replayed once per run at construction (candidates change only
// thresholds); Score replays one threshold block per channel and sample, with no allocation
// once the workspace has grown to the longest run. BenchmarkScoring measures it.
#pragma once

#include <string>
#include <vector>

#include "calibration/run_trace.h"
#include "core/monitor/detection_metrics.h"
#include "core/monitor/health_monitor.h"

namespace roverhm {

enum class DetectorKind { kAdaptive, kStatic, kAdaptiveOrStatic, kCusum };
const char* ToString(DetectorKind d);  // "adaptive" | "static" | "adaptive-or-static" | "cusum"
DetectorKind ParseDetectorKind(const std::string& s, const std::string& option);
// The monitor's detector as a scorer's (monitor.detector).
DetectorKind DetectorKindOf(Detector d);

struct CandidateScore {
  long runs = 0, faulty_runs = 0;
  long false_alarm_runs = 0, detected_runs = 0;
  double false_alarm_rate = 0.0;
  WilsonInterval false_alarm_interval;     // 95 %
  double detection_rate = 0.0;             // NaN without faulty runs
  double mean_delay_s = 0.0;               // NaN without faulty runs
  double mean_detected_delay_s = 0.0;      // NaN without detections
  double mean_interpolated_delay_s = 0.0;  // NaN without faulty runs
};

// Scratch of Score (one per thread). After Score: critical_scale[i] = s*, delay_s[i] =
// min(δ, window) and interpolated_delay_s[i] = min(δ̃, window) (both window if missed, NaN for a
// fault-free run) of run i.
struct ScoringWorkspace {
  std::vector<double> critical_scale, delay_s, interpolated_delay_s;
  std::vector<double> statistic, level, cusum;
};

// One upper record of a run's D_k (header comment).
struct AlarmRecord {
  double ratio = 0.0;      // D_k = max_c d_k / ℓ_k
  double t_s = 0.0;        // t_k
  double at_risk_s = 0.0;  // active time before t_k (Σ of the sample intervals of active samples)
};

// A run's alarms at every scale of its detector's levels (header comment).
struct AlarmProfile {
  bool fault_present = false;
  double onset_s = 0.0;           // NaN when fault-free
  double at_risk_s = 0.0;         // active time before the onset (fault-free: the whole run)
  std::vector<AlarmRecord> before, after;  // upper records of D before / at and after onset
  // First alarm before the onset at scale s: the first record of `before` with ratio > s (null
  // when none).
  const AlarmRecord* FirstBefore(double scale) const;
  const AlarmRecord* FirstAfter(double scale) const;
  // At scale s: an alarm before the onset (a fault-free run: at all); δ of the first alarm at or
  // after the onset (NaN: none, or fault-free); detected within W: faulty, no false alarm and
  // δ ≤ W.
  bool FalseAlarmAt(double scale) const { return FirstBefore(scale) != nullptr; }
  double DelayAt(double scale) const;
  bool DetectedAt(double scale, double window_s) const;
  // Time at risk at scale s: active time before the onset and before a first false alarm.
  double AtRiskAt(double scale) const;
};

class TraceScorer {
 public:
  // Validates every run (naming runs[i]) and replays its health with monitor.vitals, .health and
  // .initial_state; `detection` gives the missed-detection window of every score. `runs` must
  // outlive the scorer (it is not copied).
  TraceScorer(const std::vector<RunTrace>& runs, const HealthMonitorParams& monitor,
              const DetectionParams& detection = {});

  // Score of the candidate's thresholds, static levels, CUSUM and initial_state (for the
  // threshold filters) on every channel it runs; its vitals and health are not used (the health
  // was replayed at construction). Throws std::invalid_argument if the candidate is invalid.
  CandidateScore Score(const HealthMonitorParams& candidate, DetectorKind detector,
                       ScoringWorkspace& workspace) const;
  CandidateScore Score(const HealthMonitorParams& candidate, DetectorKind detector) const;
  // The alarm profile of every run (header comment), in run order.
  std::vector<AlarmProfile> CalcAlarmProfiles(const HealthMonitorParams& candidate, DetectorKind detector) const;

  long run_count() const { return static_cast<long>(runs_->size()); }
  const RunTrace& run(long i) const { return (*runs_)[i]; }
  const std::vector<double>& health(long i) const { return health_[i]; }  // H_f (dim run(i).size())
  const DetectionParams& detection() const { return detection_; }

 private:
  // Calls visit(statistic, level) for each channel of run i the candidate runs, for each of the
  // detector's tests.
  template <class Visit>
  void ForEachTest(long i, const HealthMonitorParams& candidate, DetectorKind detector, ScoringWorkspace& ws,
                   Visit&& visit) const;
  const std::vector<RunTrace>* runs_;
  DetectionParams detection_;
  std::vector<std::vector<double>> health_;
};

// Seconds of wall time of one TraceScorer::Score (default HealthMonitorParams, kAdaptive) over
// `runs` synthetic runs (calibration/synthetic_traces.h) of `samples` samples each, half of them
// with a heading fault at mid-run; generation and health replay are not timed; the best of
// `repeats` calls. The `roverhm bench` hook for the scoring cost.
double BenchmarkScoring(int runs, int samples, int repeats = 3);

}  // namespace roverhm
