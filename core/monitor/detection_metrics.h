// Detection metrics (docs/model.md §8): the toolkit's one scoring rule, the evaluation of a
// sampled alarm series that feeds it, the false-alarm rate per hour of driving with its exact
// Poisson interval, health recovery, and the Wilson score interval for ensembles.
//
// THE RULE (ScoreRun). Every consumer calls it: run, monitor and reproduce verdicts
// (mission/mission_runner.h ScoreDetection → EvaluateDetection), Monte Carlo records and report
// (studies/montecarlo), the detectability study (studies/detectability/alarm_rule.h), the
// tuner's replay scorer (calibration/threshold_scoring.h) and fault-isolation scoring
// (fault_isolation.h ScoreIsolation). What it reads of a run is an AlarmOutcome: whether the run
// alarmed before the onset t_f (a fault-free run: at all) and δ = t_a − t_f, t_a the first alarm
// at t ≥ t_f. For a window W:
//
//   fault-free run   false alarm         any alarm
//                    no alarm            otherwise
//   faulty run       false alarm         an alarm at some t < t_f — not a detection, whatever
//                                        follows; its isolation is scored wrong
//                    detected within W   no alarm before t_f, and t_a ∈ [t_f, t_f + W] (both
//                                        ends included: δ ≤ W + kWindowTolerance_s)
//                    missed              neither: no alarm before t_f and none in the window
//                                        (also a run whose series ends before t_f + W without
//                                        one: what was not seen was not detected)
//
// The three outcomes of a faulty run exclude each other and add up to its runs. An alarm counts
// only at a sample where the monitor is active (monitor_active = 1); "before the onset" is
// t < t_f (IsBeforeOnset), so an alarm at the onset sample is a detection with δ = 0.
// kWindowTolerance_s = 1e-9 s absorbs the rounding of δ = t_k − t_f (sample times are sums of
// periods; at 50 Hz 1e-9 s is 5e-8 of a sample), so that an alarm exactly W after the onset is
// inside the window.
//
// False alarms per hour (FalseAlarmsPerHour). Event: a run's first false alarm (one per run at
// most: after it an onboard monitor would have stopped the rover, and later alarms of the same
// run are not independent of it). Exposure: the time at risk, the monitored (active) driving
// time before the onset (a fault-free run: the whole run) up to that run's first false alarm —
// AtRiskTime; summed over fault-free runs and the pre-onset parts of faulty runs.
//   rate = k / T [1/h],  T = Σ at-risk time [h]; exact (Garwood 1936) 95 % interval
//   μ_L: P(X ≥ k | μ_L) = 0.025 (0 for k = 0),  μ_U: P(X ≤ k | μ_U) = 0.025,  X ~ Poisson(μ);
//   [μ_L, μ_U] / T  (the χ² form μ_L = χ²_{2k}(0.025)/2, μ_U = χ²_{2k+2}(0.975)/2).
// The rate assumes a constant hazard over the driving; runs are short (60–120 s) and begin
// with the start-up transient, so it says what those missions show, per hour of them.
//
// Series evaluation (EvaluateDetection), input (t_i, a_i, active_i), i = 0..n−1, t ascending,
// and the onset t_f (none for a fault-free run). An alarm is a_i ∧ active_i. Each sample holds
// until the next (ZOH); the last one holds the previous interval (t_{n−1} − t_{n−2}), or 0 for a
// single sample — for the time under alarm. The time at risk uses the intervals between samples:
//   T_risk = Σ_{i < n−1, active_i} |[t_i, t_{i+1}) ∩ (−∞, min(t_f, t_fa))|,  t_fa the first false alarm
//   first alarm time      t_a0 = min{ t_i : alarm_i }                       (NaN if none)
//   time under alarm      Σ_{i: alarm_i} hold_i, total and split before/after onset
//   alarm episodes        number of rising edges (a run that starts alarmed counts one)
//
// Health recovery (series (t_i, H_i), onset t_f):
//   pre-fault level  L = mean{ H_i : t_f − prefault_window ≤ t_i < t_f }
//   departure        first t_i ≥ t_f with |H_i − L| > ε
//   recovery time    t_r − t_f, t_r the first t_i after the departure with |H_j − L| ≤ ε for all
//                    t_j ∈ [t_i, t_i + hold]; the hold must lie within the series. If H never
//                    departs, the rover is "recovered" with recovery time 0.
//
// Wilson score interval for k successes in n trials (z = 1.959964 for 95%):
//   p̂ = k/n,  centre = (p̂ + z²/2n)/(1 + z²/n),  half = z/(1 + z²/n)·√(p̂(1−p̂)/n + z²/4n²);
//   n = 0 gives [0, 1]. A "≥ p" target is shown when the lower end is ≥ p, a "≤ p" one when the
//   upper end is ≤ p.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/config/field_table.h"

namespace roverhm {

// How runs are scored (the `scoring.detection` section of a run configuration); not used by
// the monitor itself. Ranges: DetectionFields().
struct DetectionParams {
  double window_s = 10.0;           // W of the run's own verdict (detected within W) [s]
  double recovery_epsilon = 0.05;   // ε, in health units (H ∈ [0, 1])
  double prefault_window_s = 2.0;   // averaging window before onset for L [s]
  double recovery_hold_s = 1.0;     // H must stay within ε this long [s]
  // Throws std::invalid_argument naming "<name>.<field>" and its value.
  void Validate(const std::string& name = "detection") const;
  bool operator==(const DetectionParams& o) const;
};

// The YAML keys of DetectionParams.
const FieldTable<DetectionParams>& DetectionFields();

// t < t_f; every time is "before the onset" of a fault-free run (onset_s NaN).
inline bool IsBeforeOnset(double t_s, double onset_s) { return std::isnan(onset_s) || t_s < onset_s; }

constexpr double kWindowTolerance_s = 1e-9;  // header comment

// What the rule reads of one run's alarm series (header comment).
struct AlarmOutcome {
  bool fault_present = false;
  bool alarm_before_onset = false;  // an alarm at t < t_f; a fault-free run: any alarm
  double delay_s = NAN;             // δ = first alarm at t ≥ t_f − t_f; NaN: none (or fault-free)
};

// The alarm facts of the OR of two alarm series of the same run (an alarm of either).
AlarmOutcome EitherAlarm(const AlarmOutcome& a, const AlarmOutcome& b);

enum class RunVerdict { kNoAlarm, kFalseAlarm, kDetected, kMissed };
const char* ToString(RunVerdict v);  // "no alarm" | "false alarm" | "detected" | "missed"

// The rule (header comment). window_s ≥ 0.
RunVerdict ScoreRun(const AlarmOutcome& alarms, double window_s);
inline bool IsFalseAlarm(const AlarmOutcome& a) { return ScoreRun(a, 0.0) == RunVerdict::kFalseAlarm; }
inline bool DetectedWithin(const AlarmOutcome& a, double window_s) {
  return ScoreRun(a, window_s) == RunVerdict::kDetected;
}
// δ of a run that can be a detection (faulty, no false alarm, an alarm at or after the onset);
// NaN otherwise. A value above the window is a late alarm of a missed run.
double DetectionDelay(const AlarmOutcome& a);

struct DetectionResult {
  AlarmOutcome alarms;                   // the rule's input
  RunVerdict verdict = RunVerdict::kNoAlarm;  // ScoreRun(alarms, window_s)
  bool fault_present = false;
  double onset_s = 0.0;                  // NaN when fault-free
  bool any_alarm = false;
  double first_alarm_s = 0.0;            // NaN when no alarm
  double detection_delay_s = 0.0;        // DetectionDelay(alarms)
  // The verdict as flags: a faulty run is exactly one of false_alarm, detected, missed.
  bool detected = false;
  bool missed_detection = false;
  bool false_alarm = false;
  double at_risk_s = 0.0;                // monitored time before the onset and the first false alarm
  double time_under_alarm_s = 0.0;
  double time_under_alarm_before_onset_s = 0.0;  // all of it when fault-free
  double time_under_alarm_after_onset_s = 0.0;
  int alarm_episodes = 0;
};

// t_s, alarm and active have the same length; t_s strictly ascending (throws
// std::invalid_argument otherwise). An alarm counts where active is true.
DetectionResult EvaluateDetection(const std::vector<double>& t_s, const std::vector<bool>& alarm,
                                  const std::vector<bool>& active, std::optional<double> onset_s,
                                  const DetectionParams& p);

// A Poisson rate: k events over an exposure, with its exact 95 % interval (header comment).
struct PoissonRate {
  long events = 0;
  double exposure_h = 0.0;
  double per_hour = NAN;  // events / exposure_h; NaN without exposure
  double lower = 0.0, upper = INFINITY;  // [1/h]; [0, ∞) without exposure
};
// Garwood's exact interval [μ_L, μ_U] of the mean of a Poisson count k ≥ 0 at the two-sided
// level `confidence` ∈ (0, 1) (throws std::invalid_argument otherwise).
struct CountInterval {
  double lower = 0.0, upper = 0.0;
};
CountInterval GarwoodInterval(long events, double confidence = 0.95);
// False alarms per hour from the number of runs with a false alarm and their summed time at
// risk [s] (header comment). Without time at risk the rate is NaN (no event) or +∞ (a run that
// alarmed at its first monitored sample), the interval [0, ∞) or [∞, ∞). Throws
// std::invalid_argument for events < 0 or a negative or non-finite time.
PoissonRate FalseAlarmsPerHour(long false_alarm_runs, double at_risk_s);

struct HealthRecovery {
  double prefault_level = 0.0;   // L (NaN if no sample in the pre-fault window)
  bool departed = false;         // |H − L| > ε at some t ≥ onset
  bool recovered = false;
  double recovery_time_s = 0.0;  // t_r − onset; NaN if not recovered
};

HealthRecovery EvaluateHealthRecovery(const std::vector<double>& t_s,
                                      const std::vector<double>& health, double onset_s,
                                      const DetectionParams& p);

struct WilsonInterval {
  double lower = 0.0;
  double upper = 1.0;
};
constexpr double kZ95 = 1.959964;
// k in [0, n] (throws std::invalid_argument otherwise).
WilsonInterval WilsonScoreInterval(long successes, long trials, double z = kZ95);

}  // namespace roverhm
