// Calibration of the constant component c of a residual's adaptive threshold
// (core/monitor/adaptive_threshold.h: ΔR_tol = LPF(c + |HPF(U)| + κ H |R|)) on nominal runs.
//
// Requirement: on nominal samples the threshold keeps a margin m over the residual,
//   ΔR_tol,k(c) ≥ (1 + m)·|R_k|,
// for a fraction q of them (q = 1: all, the envelope), with the smallest such c.
//
// The LPF is linear with unit DC gain and starts at rest (FilterInit::kSteadyState), so the
// constant c passes through it unchanged at every sample and
//   ΔR_tol,k(c) = c + ΔR_tol,k(0)     exactly
// (checked by replay in tests/core/monitor/monitor_replay_test.cc). Each nominal sample then
// needs c ≥ c_k with
//   c_k = (1 + m)|R_k| − ΔR_tol,k(0),
// ΔR_tol,k(0) from ThresholdReplay with c = 0 and the health H_f replayed from the run's vital
// signals with the given monitor parameters (ReplayTraceHealth). The smallest c covering a
// fraction q of the N nominal samples is the order statistic
//   ĉ = c_(⌈qN⌉)      (the minimiser of the pinball loss Σ ρ_q(c_k − c), ρ_q(u) = u·(q − [u < 0])),
// clamped to [0, c_max]. It is computed directly — exact, where a smoothed pinball loss given to
// an iterative solver would only approximate it — so the summary reports "closed-form" with the
// mean pinball loss at c = 0 (initial cost) and at ĉ (final cost).
//
// Uncertainty: bootstrap over whole runs (samples within a run are autocorrelated), seeded. For
// q = 1 the bootstrap replicates never exceed ĉ (a resample cannot contain a larger sample than
// the data), so the interval is one-sided by construction: use more runs, or q < 1 with a margin.
//
// FitSummary flags (fit_summary.h): at_bound = {"c"} when ĉ is clamped — to 0 (the order
// statistic is negative: the threshold without c already covers the samples, so 0 is the bound,
// not an estimate) or to c_max with coverage below q; no_covariance when a bootstrap was
// requested but fewer than 2 runs have nominal samples.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/fit_summary.h"
#include "calibration/run_trace.h"
#include "core/monitor/health_monitor.h"

namespace roverhm {


struct ThresholdConstantFitOptions {
  double margin = 0.1;             // m ≥ 0: ΔR_tol ≥ (1 + m)|R| on the covered samples
  double quantile = 1.0;           // q in (0, 1]: fraction of nominal samples covered
  double c_max = 1.0;              // upper bound of c, > 0 (residual unit: rad or m/s)
  int bootstrap_replicates = 200;  // ≥ 0
  double confidence = 0.95;        // in (0, 1)
  std::uint64_t seed = 1;          // bootstrap stream
  void Validate(const std::string& name = "threshold_constant_fit") const;
};

struct ThresholdConstantFit {
  double c = 0.0;  // ĉ, in [0, c_max]
  Uncertainty c_uncertainty;
  double coverage = 0.0;        // fraction of nominal samples with ΔR_tol(ĉ) ≥ (1 + m)|R|
  bool at_lower_bound = false;  // the threshold without c already covers them (ĉ = 0)
  bool at_upper_bound = false;  // c_max was not enough (coverage < q)
  long samples = 0;             // nominal samples
  long runs = 0;                // runs with at least one nominal sample
  FitSummary summary;
};

// nominal_runs: traces whose nominal samples (RunTrace::Nominal) are used; monitor: the
// parameters with which they are replayed (the fitted residual's c is ignored; initial_state must
// be kSteadyState, on which the identity above rests). Throws std::invalid_argument on an invalid
// trace (naming runs[i]), no nominal samples, FilterInit::kZero, or invalid options.
ThresholdConstantFit FitThresholdConstant(const std::vector<RunTrace>& nominal_runs,
                                          const HealthMonitorParams& monitor,
                                          ResidualFamily residual,
                                          const ThresholdConstantFitOptions& options = {});

}  // namespace roverhm
