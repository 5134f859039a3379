// Scoring candidate thresholds on stored runs: false alarms and detection delays of the monitor
// with other threshold parameters, by replay (core/monitor/monitor_replay.h) instead of
// simulation. This is exact, not an approximation: before its first alarm a threshold has no
// influence on the plant, the observer, the residuals or the health, so the recorded R_ψ, R_V,
// commands and vital signals are what the rover would have produced with any candidate.
//
// Detector. A run's alarm at sample k is the OR over both residuals of
//   kAdaptive          |R_k| > ΔR_tol,k   (ThresholdReplay of the candidate's threshold params)
//   kStatic            |R_k| > level      (candidate's heading_static / velocity_static)
//   kAdaptiveOrStatic  either,
// counted at active samples only. Per run, with onset t_f (fault-free: no onset), the alarm
// facts go to the toolkit's one scoring rule (core/monitor/detection_metrics.h ScoreRun):
//   false alarm   an alarm at some t_k < t_f (any alarm in a fault-free run)
//   delay         δ = t_a − t_f, t_a the first alarm at t_k ≥ t_f; detected iff no false alarm
//                 and δ ≤ window (the scorer's DetectionParams::window_s, the run configuration's
//                 scoring.detection.window_s); a run that is not detected — missed, or a faulty
//                 run that false-alarmed before its onset — counts as δ = window
//   s*            the critical scale: the largest, over the detector's thresholds, of
//                 CalcCriticalScale — the run false-alarms iff s* > 1, and would with every
//                 threshold scaled by s iff s* > s (a continuous measure of how far a run is from
//                 or into a false alarm, used by the tuning constraint)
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
// Cost. The health H_f is replayed once per run at construction (candidates change only
// thresholds); Score replays two threshold blocks per sample and scans the residuals, with no
// allocation once the workspace has grown to the longest run. BenchmarkScoring measures it.
#pragma once

#include <string>
#include <vector>

#include "calibration/run_trace.h"
#include "core/monitor/detection_metrics.h"
#include "core/monitor/health_monitor.h"

namespace roverhm {

enum class DetectorKind { kAdaptive, kStatic, kAdaptiveOrStatic };
const char* ToString(DetectorKind d);  // "adaptive" | "static" | "adaptive-or-static"
DetectorKind ParseDetectorKind(const std::string& s, const std::string& option);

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
  std::vector<double> heading_tolerance, velocity_tolerance, heading_level, velocity_level;
};

class TraceScorer {
 public:
  // Validates every run (naming runs[i]) and replays its health with monitor.vitals, .health and
  // .initial_state; `detection` gives the missed-detection window of every score. `runs` must
  // outlive the scorer (it is not copied).
  TraceScorer(const std::vector<RunTrace>& runs, const HealthMonitorParams& monitor,
              const DetectionParams& detection = {});

  // Score of the candidate's heading/velocity thresholds, static levels and initial_state (for
  // the threshold filters); its vitals and health are not used (the health was replayed at
  // construction). Throws std::invalid_argument if the candidate is invalid.
  CandidateScore Score(const HealthMonitorParams& candidate, DetectorKind detector,
                       ScoringWorkspace& workspace) const;
  CandidateScore Score(const HealthMonitorParams& candidate, DetectorKind detector) const;

  long run_count() const { return static_cast<long>(runs_->size()); }
  const RunTrace& run(long i) const { return (*runs_)[i]; }
  const std::vector<double>& health(long i) const { return health_[i]; }  // H_f (dim run(i).size())
  const DetectionParams& detection() const { return detection_; }

 private:
  const std::vector<RunTrace>* runs_;
  DetectionParams detection_;
  std::vector<std::vector<double>> health_;
};

// Seconds of wall time of one TraceScorer::Score (default HealthMonitorParams, kAdaptive) over
// `runs` synthetic runs (calibration/synthetic_traces.h) of `samples` samples each, half of them
// with a heading fault at mid-run; generation and health replay are not timed; the best of
// `repeats` calls. The `roverhm bench` hook for the scoring cost (target: 1000 × 3000 ≤ 1 s).
double BenchmarkScoring(int runs, int samples, int repeats = 3);

}  // namespace roverhm
