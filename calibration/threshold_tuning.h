// Threshold tuning with NLopt: the threshold parameters that detect faults soonest on a set of
// stored runs while keeping false alarms rare.
//
//   minimise    D(θ) = mean detection delay over the faulty runs (a run not detected — missed,
//               or false-alarmed before its onset, core/monitor/detection_metrics.h — counts as
//               the window)
//   subject to  W⁺(FA(θ), N) ≤ α,   θ within bounds,
// FA(θ) the number of runs with a false alarm, N the number of runs, W⁺ the upper end of the
// Wilson 95 % score interval (core/monitor/detection_metrics.h). Candidates are scored by
// TraceScorer (threshold_scoring.h: exact replay, thresholds do not feed back before an alarm).
//
// Parameters θ (TuningSpace; each tuned one has bounds, the others keep the start value):
//   heading_c, velocity_c          th_c of each residual's adaptive threshold [rad], [m/s]
//   hpf_cutoff_hz, lpf_cutoff_hz   cut-off f_c (order 1) or f_n (order 2) of the HPF / LPF,
//                                  one value shared by both residuals' thresholds [Hz]
//   kappa                          κ of both thresholds
//   heading_static_rad, velocity_static_m_s   static levels (DetectorKind kStatic / ...OrStatic)
// A tuned parameter the detector does not use is rejected (it could not change the score).
// NLopt sees normalised coordinates u ∈ [0, 1]ⁿ: θ = lo + u(hi − lo), and for the cut-offs
// θ = lo·(hi/lo)^u (log scale; they span decades), so one step size suits every parameter.
//
// What the optimiser sees. Both the false-alarm count and the sampled delays are step functions
// of θ, which give derivative-free methods nothing to follow, so NLopt works on continuous
// stand-ins with the same optimum:
//   objective   D̃(θ) = mean_interpolated_delay_s (threshold_scoring.h): the delays with the
//               first alarm's crossing interpolated within its sample, continuous where the
//               sampled D is a staircase, and within one sample period of it (it still jumps to
//               the window where a faulty run starts to false-alarm before its onset, s*_i
//               crossing 1; the constraint keeps such runs few);
//   constraint  with k_max = max{k : W⁺(k, N) ≤ α} (MaxFalseAlarmRuns; none exists when
//               W⁺(0, N) > α, which is rejected) and s*_i the critical scale of run i
//               (threshold_scoring.h: run i false-alarms iff s*_i > 1),
//                 g(θ) = ln s*_(k_max+1),   s*_(j) the j-th largest s*_i (clamped to [1e-6, 1e6]),
//               continuous in θ wherever the thresholds are, with g ≤ 0 ⟺ at most k_max runs
//               false-alarm ⟺ W⁺ ≤ α, exactly; g is the log of the factor by which the thresholds
//               are too low (or high). The optimiser is given g + δ (constraint_margin δ = 1e-3),
//               so that points it approaches from the infeasible side are feasible.
// How the constraint enters (per algorithm, TuningAlgorithms):
//   inequality  (COBYLA, ISRES, which support nonlinear inequality constraints): minimise D̃
//               subject to g + δ ≤ 0;
//   penalty     (BOBYQA, CRS2, DIRECT, which do not): minimise D̃ + μ·window·max(0, g + δ)²,
//               μ = penalty_factor. Smooth (C¹), which BOBYQA's quadratic models need (an exact
//               penalty's kink at the boundary, or a jump, stalls them); its minimiser lies outside
//               the boundary by ≈ |∂D̃/∂g|/(2μ·window), and the selection below returns the best
//               feasible point evaluated near it.
// Result: the best feasible point among ALL evaluated points, by sampled mean delay D (ties: D̃).
// The start point is always evaluated first, so a feasible start — or any feasible point met on
// the way — guarantees a feasible result that is no worse. When no evaluated point is feasible,
// the result is the least infeasible one (smallest g), with feasible = false.
//
// Algorithms (by name): COBYLA (LN_COBYLA), BOBYQA (LN_BOBYQA, needs ≥ 2 tuned parameters) — local,
// from the start point; CRS2 (GN_CRS2_LM), ISRES (GN_ISRES), DIRECT (GN_DIRECT_L) — global over
// the bounds. The landscape is not smooth (the worst run, sample or residual changes with θ;
// first-passage times jump when a noise peak crosses the threshold), and local methods can stop
// on a kink: they are restarted from the best feasible point (initial_step again, the budget
// shared) while a restart improves it, at most local_restarts times. The default is CRS2, the most
// reliable on the synthetic problems of tests/calibration/threshold_tuning_test.cc. Determinism:
// nlopt::srand(seed) seeds NLopt's generator (CRS2, ISRES) before each NLopt run, so a result
// depends only on (runs, start, space, options).
//
// Pareto front: TuneParetoFront solves the problem for each α in ascending order, warm-starting
// each from the previous solution when it was feasible — it stays feasible for a larger α
// (k_max does not decrease), so the mean delay along the front never increases with α.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/threshold_scoring.h"
#include "core/monitor/health_monitor.h"

namespace roverhm {

enum class TunedParameter {
  kHeadingC,
  kVelocityC,
  kHpfCutoff,
  kLpfCutoff,
  kKappa,
  kHeadingStatic,
  kVelocityStatic
};
constexpr int kTunedParameterCount = 7;
// "heading_threshold.c", "velocity_threshold.c", "hpf.cutoff_hz", "lpf.cutoff_hz", "kappa",
// "static_thresholds.heading_rad", "static_thresholds.velocity_m_s"
const char* ToString(TunedParameter p);
// The parameter's value in m (the heading threshold's for the shared cut-offs and κ).
double TunedParameterValue(const HealthMonitorParams& m, TunedParameter p);

struct ParameterRange {
  bool tuned = false;
  double lower = 0.0;  // bounds, finite, 0 ≤ lower < upper (cut-offs: lower > 0)
  double upper = 0.0;
};

struct TuningSpace {
  ParameterRange heading_c{true, 0.0, 0.2};        // rad
  ParameterRange velocity_c{true, 0.0, 0.2};       // m/s
  ParameterRange hpf_cutoff_hz{true, 0.02, 5.0};   // Hz, log scale
  ParameterRange lpf_cutoff_hz{true, 0.05, 10.0};  // Hz, log scale
  ParameterRange kappa{true, 0.0, 5.0};
  ParameterRange heading_static_rad{false, 0.0, 0.5};   // rad
  ParameterRange velocity_static_m_s{false, 0.0, 0.5};  // m/s

  // The defaults above with `tuned` set to exactly the parameters `detector` uses.
  static TuningSpace ForDetector(DetectorKind detector);
  const ParameterRange& at(TunedParameter p) const;
  ParameterRange& at(TunedParameter p);
  // Throws std::invalid_argument naming "tuning_space.<parameter>" for bad bounds, a tuned
  // parameter `detector` does not use, or nothing tuned.
  void Validate(DetectorKind detector) const;
};

struct TuningOptions {
  std::string algorithm = "CRS2";  // COBYLA | BOBYQA | CRS2 | ISRES | DIRECT
  DetectorKind detector = DetectorKind::kAdaptive;
  double max_false_alarm_rate = 0.05;  // α in (0, 1), bound on the Wilson 95 % upper limit
  int max_evaluations = 400;           // ≥ 1, candidates scored after the start point (all runs)
  double xtol = 1e-4;                  // ≥ 0, step tolerance in normalised coordinates (local)
  double initial_step = 0.1;           // in (0, 1], first step in normalised coordinates (local)
  int population = 0;                  // ≥ 0, CRS2/ISRES population; 0: NLopt's default
  int local_restarts = 5;              // ≥ 0, COBYLA/BOBYQA restarts (header comment)
  double penalty_factor = 10.0;        // μ > 0 of the penalty form
  double constraint_margin = 1e-3;     // δ ≥ 0: the optimiser sees g + δ (header comment)
  std::uint64_t seed = 1;              // nlopt::srand
  // Throws std::invalid_argument naming "tuning.<field>" (and listing the algorithms).
  void Validate() const;
};

// Algorithm names accepted by TuningOptions::algorithm, with how each handles the constraint.
struct TuningAlgorithm {
  const char* name;        // "COBYLA"
  const char* nlopt_name;  // "LN_COBYLA"
  bool inequality;         // true: inequality constraint; false: penalty
  bool global;             // searches the whole box (ignores the start point's position)
};
const std::vector<TuningAlgorithm>& TuningAlgorithms();

// k_max = max{k : W⁺(k, runs) ≤ alpha}, or −1 if even k = 0 exceeds alpha.
long MaxFalseAlarmRuns(double alpha, long runs);
// The fewest runs for which α can be met at all: min{n : W⁺(0, n) ≤ α}. W⁺(0, n) = z²/(n + z²),
// so n = ⌈z²(1 − α)/α⌉ (73 for α = 0.05, 35 for 0.1); alpha in (0, 1).
long MinRunsForFalseAlarmBound(double alpha);

struct TunedValue {
  TunedParameter parameter;
  double value = 0.0, lower = 0.0, upper = 0.0;
};

struct TuningSummary {
  std::string algorithm, nlopt_algorithm;
  std::string constraint_handling;  // "inequality" | "penalty"
  std::string nlopt_result;         // "NLOPT_MAXEVAL_REACHED", "NLOPT_XTOL_REACHED", ...
  int evaluations = 0;              // candidates scored, start point included
  int feasible_evaluations = 0;
  double start_mean_delay_s = 0.0;
  bool start_feasible = false;
  std::uint64_t seed = 0;
  std::string message;
  // "COBYLA (LN_COBYLA, inequality): NLOPT_XTOL_REACHED after 87 evaluations (40 feasible); ..."
  std::string BriefReport() const;
};

struct TuningResult {
  HealthMonitorParams params;      // the start parameters with the tuned values
  std::vector<TunedValue> values;  // tuned parameters, in TunedParameter order
  CandidateScore score;
  bool feasible = false;          // W⁺(false alarms) ≤ α
  double constraint = 0.0;        // g(θ) at the result (≤ 0 when feasible)
  long max_false_alarm_runs = 0;  // k_max
  TuningSummary summary;
};

// scorer: the runs (with at least one faulty run) and the missed-detection window
// (scorer.detection()); start: the parameters to start from and to keep where not tuned. Throws
// std::invalid_argument on invalid options/space, no faulty run, or an α below W⁺(0, N) (fewer
// than MinRunsForFalseAlarmBound(α) runs; the message names that count).
TuningResult TuneThresholds(const TraceScorer& scorer, const HealthMonitorParams& start,
                            const TuningSpace& space, const TuningOptions& options);

struct ParetoPoint {
  double alpha = 0.0;
  bool feasible = false;
  double false_alarm_rate = 0.0, false_alarm_upper = 0.0;  // rate and its Wilson 95 % upper limit
  double mean_delay_s = 0.0, detection_rate = 0.0;  // mean delay: a miss counts as the window
  double mean_detected_delay_s = 0.0;                // over the detected runs only
  std::vector<TunedValue> values;
  HealthMonitorParams params;
  TuningSummary summary;
};

// One point per α (any order given; returned in ascending α). options.max_false_alarm_rate is
// replaced by each α; every α must be valid as in TuneThresholds.
std::vector<ParetoPoint> TuneParetoFront(const TraceScorer& scorer,
                                         const HealthMonitorParams& start, const TuningSpace& space,
                                         const TuningOptions& options, std::vector<double> alphas);

}  // namespace roverhm
