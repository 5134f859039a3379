// Calibration of every residual channel's detector constants on nominal runs, to a stated
// false-alarm budget per hour of driving (docs/model.md §9.1): for each residual family f
// (heading, velocity, wheel speed ×6, motor current ×6, effort ×2; one parameter set per family,
// shared by its channels) the adaptive threshold's c, κ, HPF and LPF cut-offs and terrain gains
// β_s, β_q (core/monitor/adaptive_threshold.h), the CUSUM's drift ν and decision threshold h, and
// the static level.
//
// Budget and its split. The monitor false-alarms when any of its N channels does. The budget B
// (false alarms per hour of monitored nominal driving, for the whole monitor) is split equally
// per channel, B/N, so a family with n_f channels gets B_f = B·n_f/N, and by the union bound the
// monitor's rate is at most Σ B_f = B. Why equal: without fault data no channel is a priori more
// valuable, and the level a budget buys grows only with the logarithm of 1/B_f (the exponential
// tail below: dℓ/d ln B_f = −β̂), so any other split moves the levels little — halving a
// family's share raises its level by β̂·ln 2 (0.69 tail scales) — while the equal split needs no
// argument about which faults matter more.
//
// Tail model (peaks over threshold; Coles, An Introduction to Statistical Modeling of Extreme
// Values, Springer 2001, ch. 4–5). For a test with a level parameter v (c, h or the static level)
// the family alarms at a nominal sample k iff Y_k > v, where Y_k is the largest over the family's
// channels of the level each channel's sample requires:
//   adaptive  y_k = (|R_k| − ΔR_tol,k(c = 0)) / T̃_k,   T̃_k = ΔR_tol,k(c = 1) − ΔR_tol,k(c = 0)
//             (the tolerance is linear in c: ΔR_tol(c) = ΔR_tol(0) + c·T̃, T̃ the LPF of the
//             terrain factor T, exact by linearity of the filters with the steady-state start)
//   CUSUM     y_k = G_k (the statistic without restart: ThresholdReplay::CalcSeries)
//   static    y_k = |R_k|.
// Exceedances of Y over a base level u₀ are grouped into clusters (samples above u₀ less than
// `cluster_gap_s` apart are one cluster: one excursion, one alarm), and each cluster is
// represented by its peak. u₀ is the highest level with at least 4·n_u clusters. Above the
// (n_u + 1)-th largest peak u the peaks' excesses are modelled as exponential (the generalized
// Pareto tail with shape 0, the limit for light-tailed noise), with the maximum-likelihood scale
// β̂ = mean excess of the n_u largest peaks. With E the nominal exposure [h] and λ_u = n_u/E the
// rate of clusters above u, the level of budget λ is
//   v = u + β̂·ln(λ_u / λ)         when λ < λ_u (the budget is below what the data resolve),
//   v = p_(m+1), m = ⌊λ E⌋        otherwise (the empirical level: exactly m peaks exceed it),
// clamped at 0 (c, static) — a level the rest of the tolerance already covers. Uncertainty:
// bootstrap over whole runs (the peaks of each run resampled together), seeded.
//
// Shape (grid search). c is determined by the budget for any (κ, f_h, f_l, β_s, β_q); the shape
// is chosen to make the threshold most sensitive at that budget, judged on nominal data alone by
// the smallest persistent offset a the threshold alarms on: in steady state a fault that adds a
// to R alarms iff |a|(1 − κH) > c·T̃ + ΔR_tol(0) (th_l grows with the fault by κH|a|), so
//   J_adaptive = mean over nominal samples and channels of (ĉ·T̃_k + ΔR_tol,k(0)) / (1 − κ H_k)
// in the residual's unit (κH ≥ 1 never alarms: J = ∞). For the CUSUM, with the scale s_k =
// th_c,k + th_d,k of its normalised residual, an offset a gives z = a/s, and the test alarms
// within W s (N_W = W/T samples) iff |z| ≥ ν + h/N_W, so
//   J_cusum = mean of (ν + ĥ(ν)/N_W)·s_k.
// Coordinate search: starting at the start values of the options, each parameter in turn is set
// to the grid value that minimises J with the others fixed (ties keep the earlier grid value),
// for `sweeps` passes; then ν by the same rule for the CUSUM. The terrain gains' grids are given
// as shares m of the mean terrain factor, β = m / mean_nominal(S) (and Q), scale-free for any map.
// The start point is part of the options, not the monitor's current values, so a calibration is
// a function of the runs and the options only: regenerating the defaults from a calibration that
// used them gives the same values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/fit_summary.h"
#include "calibration/run_trace.h"
#include "core/monitor/health_monitor.h"

namespace roverhm {

struct DetectorFitOptions {
  double false_alarms_per_hour = 0.02;  // B, for the whole monitor, > 0
  int tail_exceedances = 30;            // n_u ≥ 5
  double cluster_gap_s = 1.0;           // ≥ 0
  double cusum_window_s = 5.0;          // W of J_cusum, > 0
  int sweeps = 2;                       // ≥ 1
  // Grids (each non-empty, within the field's range) and the search's start point.
  std::vector<double> kappa_grid = {0.0, 0.1, 0.2, 0.3, 0.5};
  std::vector<double> hpf_cutoff_grid_hz = {0.1, 0.2, 0.5, 1.0, 2.0};
  std::vector<double> lpf_cutoff_grid_hz = {0.5, 1.0, 2.0, 5.0};
  std::vector<double> terrain_share_grid = {0.0, 0.25, 0.5, 1.0, 2.0};  // m of β = m / mean(S or Q)
  std::vector<double> cusum_drift_grid = {0.1, 0.2, 0.3, 0.5, 0.75, 1.0};
  double start_kappa = 0.3, start_hpf_cutoff_hz = 0.5, start_lpf_cutoff_hz = 1.0;
  double start_cusum_drift = 0.5;
  int bootstrap_replicates = 200;  // ≥ 0
  double confidence = 0.95;        // in (0, 1)
  std::uint64_t seed = 1;          // bootstrap stream
  // Throws std::invalid_argument naming "<name>.<field>".
  void Validate(const std::string& name = "detector_fit") const;
};

// The tail fit of one level (header comment).
struct TailLevel {
  double level = 0.0;         // v (c, h or the static level), in the test's unit
  Uncertainty uncertainty;    // bootstrap over runs
  double budget_per_hour = 0.0;  // λ = B_f
  double exposure_h = 0.0;    // E
  long clusters = 0;          // clusters above u₀
  long tail_peaks = 0;        // n_u used (fewer when the data have fewer clusters)
  double threshold = 0.0;     // u
  double scale = 0.0;         // β̂
  bool extrapolated = false;  // λ < λ_u: the level is the exponential tail's, beyond the data
  long empirical_exceedances = 0;  // clusters whose peak exceeds the level (in-sample check)
  std::string Describe() const;    // "u = …, beta = …, 30 of 412 clusters, E = 14.2 h, extrapolated ×…"
};

// One evaluated point of the coordinate search.
struct GridStep {
  std::string parameter;  // "kappa", "hpf.cutoff_hz", "lpf.cutoff_hz", "terrain_slope_gain",
                          // "terrain_roughness_gain_per_m", "cusum.drift"
  double value = 0.0;
  double level = 0.0;      // ĉ or ĥ at this point
  double objective = 0.0;  // J
};

struct FamilyFit {
  ResidualFamily family = ResidualFamily::kHeading;
  int channels = 0;
  ThresholdParams threshold;  // the start parameters with c, κ, cut-offs, β_s, β_q, ν, h fitted
  double static_level = 0.0;
  TailLevel adaptive, cusum, fixed;  // the levels of c, h and the static level
  double adaptive_objective = 0.0;   // J_adaptive at the result [residual unit]
  double cusum_objective = 0.0;      // J_cusum
  double mean_slope = 0.0, mean_roughness_m = 0.0;  // over nominal samples (the grids' scale)
  long samples = 0;                  // nominal samples (per channel)
  std::vector<GridStep> path;        // every point evaluated, in order
  FitSummary summary;                // solver "grid search + POT"; no_covariance without bootstrap
};

struct DetectorFit {
  std::vector<FamilyFit> families;   // the families the monitor runs, in family order
  double exposure_h = 0.0;           // nominal monitored driving [h]
  long runs = 0;                     // runs with nominal samples
  HealthMonitorParams params;        // `monitor` with every fitted value
};

// nominal_runs: traces whose nominal samples (RunTrace::Nominal) are used (faulty runs
// contribute their samples before onset); monitor: its vitals and health give H_f (replayed),
// its thresholds give what is not fitted (input, demand gain, unwrap, filter orders) and its
// detector choice is kept; initial_state must be kSteadyState (the linearity in c rests on it).
// Throws std::invalid_argument on invalid options, an invalid trace (naming runs[i]), no
// nominal samples, or FilterInit::kZero.
DetectorFit FitDetectors(const std::vector<RunTrace>& runs, const HealthMonitorParams& monitor,
                         const DetectorFitOptions& options = {});

}  // namespace roverhm
