// Calibration of the rover vitals (core/monitor/vitals.h) from recorded signals, with Ceres.
//
// ---- σ of a Gaussian vital (normalised form V = 1 − exp(−x²/2σ²)) ----
// Requirement: on nominal driving the q-quantile of the vital equals a target v_nom (e.g. 95 % of
// nominal samples read V ≤ 0.1). V is increasing in |x|, so the q-quantile of V is V(x_q) with
// x_q the q-quantile of |x|, and
//   σ = x_q / √(−2 ln(1 − v_nom)).
// The empirical x_q of the recorded samples is not used directly: nominal runs contain the
// start-up turn (a minority of large samples) that would dominate the upper quantiles. Instead a
// robust half-normal scale s of the nominal |x| is fitted and x_q = s·z_{(1+q)/2} (z = Φ⁻¹):
//   1. s₀ = median|x| / z_{0.75}                                       (MAD start, ≤ 50 % outliers)
//   2. inliers: |x| ≤ outlier_cutoff·s (default 4: a half-normal exceeds it with p = 6e-5);
//      their order statistics are re-ranked among the inliers alone, so the rejected samples do
//      not shift the plotting positions of the rest.
//   3. QQ fit (Ceres): m = qq_points levels p_j = (j − ½)/m,
//      y_j = SortedQuantile(|x|_inliers, p_j), z_j = Φ⁻¹((1 + p_j)/2);
//        min_s Σ_j ρ((y_j − s z_j)²)
//      with a robust loss ρ (Cauchy by default, scale loss_scale·s₀) that discounts the
//      remaining heavy upper tail;
//      bounds s ∈ [s₀/scale_bound_factor, s₀·scale_bound_factor].
//   4. repeat 2–3 until the inlier set no longer changes (≤ max_rejection_rounds).
// The QQ residuals are order statistics, strongly correlated, so the Ceres covariance of s would
// understate its error: the uncertainty is a bootstrap (fit_summary.h) over whole runs, or over
// blocks of bootstrap_block_samples consecutive samples of a run (the signals are smoothed, hence
// autocorrelated: blocks should span several smoothing time constants).
//
// ---- k, x0 of the logistic distance-rate vital V = 1/(1 + exp(−k(ḋ − x0))) ----
// Labelled samples (ḋ_i, y_i), y = 0 nominal, 1 degraded. Maximum likelihood of the Bernoulli
// model p_i = V(ḋ_i) with Ceres, as least squares on the deviance residuals
//   r_i = √(2·softplus(−z_i)) (y_i = 1),   r_i = √(2·softplus(z_i)) (y_i = 0),   z_i = k(ḋ_i − x0),
// so that ½Σr_i² = −log-likelihood; bounds k ∈ [k_lower, k_upper] (k > 0: degraded rovers have
// the larger ḋ, the distance to target shrinks less or grows), x0 ∈ [x0_lower, x0_upper]
// (default: the sample range widened by its width on both sides). Uncertainty: ceres::Covariance
// of the Fisher residuals e_i = √(p̂_i(1 − p̂_i))·z_i(k, x0) at the estimate, whose JᵀJ is the
// Fisher information of the Bernoulli likelihood — Cov = I(θ̂)⁻¹, the asymptotic MLE covariance
// (the JᵀJ of the deviance residuals is not). Samples of a time series are autocorrelated, so
// with many samples per run the interval is optimistic. Separable classes (every nominal ḋ below
// every degraded ḋ) have no maximum-likelihood k (the likelihood grows as k → ∞): the fit flags
// them and reports no covariance, as it does when an estimate ends on a bound.
// FitSummary flags (fit_summary.h): at_bound lists "sigma" (s on a bound of step 3) or "k" /
// "x0"; no_covariance is set when a requested bootstrap gave no interval (fewer than 2 runs or
// blocks, or no identifiable replicate) and when the logistic fit has no covariance.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "calibration/fit_summary.h"
#include "calibration/run_trace.h"
#include "core/monitor/vitals.h"

namespace roverhm {

enum class RobustLoss { kNone, kHuber, kCauchy };
const char* ToString(RobustLoss l);  // "none" | "huber" | "cauchy"

struct GaussianVitalFitOptions {
  double quantile = 0.95;         // q in (0, 1): fraction of nominal samples with V ≤ v_nom
  double nominal_vital = 0.1;     // v_nom in (0, 1)
  int qq_points = 256;            // m ≥ 8 probability levels of the QQ fit
  double outlier_cutoff = 4.0;    // > 0, in units of s: samples beyond are excluded
  int max_rejection_rounds = 10;  // ≥ 1
  RobustLoss loss = RobustLoss::kCauchy;
  double loss_scale = 0.1;          // > 0: the loss scale a = loss_scale·s₀
  double scale_bound_factor = 1e3;  // > 1: s ∈ [s₀/F, s₀·F]
  int bootstrap_replicates = 200;   // ≥ 0 (0: no interval)
  int bootstrap_block_samples = 0;  // 0: resample whole runs; > 0: blocks of that many samples
  double confidence = 0.95;         // in (0, 1)
  std::uint64_t seed = 1;           // bootstrap stream
  // Throws std::invalid_argument naming "<name>.<field>" and its value.
  void Validate(const std::string& name = "gaussian_vital_fit") const;
};

struct GaussianVitalFit {
  double sigma = 0.0;         // σ (the vital's parameter, signal units)
  double robust_scale = 0.0;  // s, the half-normal scale of the nominal |x|
  double abs_quantile = 0.0;  // x_q = s·z_{(1+q)/2}
  Uncertainty sigma_uncertainty;
  long samples = 0;  // all samples given
  long inliers = 0;  // samples within the outlier cutoff at the estimate
  int rejection_rounds = 0;
  FitSummary summary;
};

// samples_per_run: the nominal samples of x, one vector per run (CollectSignal). Throws
// std::invalid_argument on fewer than kMinGaussianFitSamples samples in all, a non-finite sample
// (naming run and index), all samples zero, or invalid options.
constexpr long kMinGaussianFitSamples = 20;
GaussianVitalFit FitGaussianVitalSigma(const std::vector<std::vector<double>>& samples_per_run,
                                       const GaussianVitalFitOptions& options = {});

// The three Gaussian vitals (a_x, ψ̇, V̇_c) fitted on the nominal samples of `nominal_runs`
// (CollectSignal, SampleSelection::kNominal) with the same options: `vitals` is `start` with the
// three σ replaced and gaussian_form = kNormalised (the form the σ are fitted for).
struct GaussianVitalsCalibration {
  VitalParams vitals;
  GaussianVitalFit accel, heading_rate, voltage_rate;
};
GaussianVitalsCalibration CalibrateGaussianVitals(const std::vector<RunTrace>& nominal_runs,
                                                  const VitalParams& start,
                                                  const GaussianVitalFitOptions& options = {});

struct LogisticVitalFitOptions {
  double k_lower = 1e-2;                                       // [s/m], > 0
  double k_upper = 1e4;                                        // [s/m], > k_lower
  double x0_lower = std::numeric_limits<double>::quiet_NaN();  // [m/s]; NaN: min ḋ − (max − min)
  double x0_upper = std::numeric_limits<double>::quiet_NaN();  // [m/s]; NaN: max ḋ + (max − min)
  int max_iterations = 200;                                    // ≥ 1, Ceres iterations
  double confidence = 0.95;                                    // in (0, 1)
  void Validate(const std::string& name = "logistic_vital_fit") const;
};

struct LogisticVitalFit {
  double k = 0.0;   // [s/m]
  double x0 = 0.0;  // [m/s]
  Uncertainty k_uncertainty, x0_uncertainty;
  double k_x0_covariance = std::numeric_limits<double>::quiet_NaN();
  long samples = 0, degraded_samples = 0;
  bool k_at_bound = false;         // k reached k_lower or k_upper
  bool x0_at_bound = false;        // x0 reached x0_lower or x0_upper
  bool classes_separable = false;  // max nominal ḋ < min degraded ḋ: k is not identifiable
  FitSummary summary;
};

// distance_rate_m_s[i] with label degraded[i] (0 nominal, 1 degraded). Throws
// std::invalid_argument on different lengths, a non-finite ḋ, a label other than 0/1, fewer than
// one sample of either class, all ḋ equal, or invalid options.
LogisticVitalFit FitLogisticVital(const std::vector<double>& distance_rate_m_s,
                                  const std::vector<std::uint8_t>& degraded,
                                  const LogisticVitalFitOptions& options = {});

}  // namespace roverhm
