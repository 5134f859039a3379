// Vital calibration (calibration/vital_fit.h): σ of a Gaussian vital recovered from nominal
// samples drawn with a known σ under a start-up-turn contamination that a plain quantile would
// follow; k, x0 of the logistic vital recovered from Bernoulli labels drawn with known values;
// each estimate inside its reported interval; malformed inputs rejected with their reason.
#include "calibration/vital_fit.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calibration/statistics.h"
#include "calibration/synthetic_traces.h"
#include "core/monitor/vitals.h"
#include "core/random/random_stream.h"
#include "tests/calibration/calibration_test_util.h"

namespace roverhm {
namespace {

using ::testing::HasSubstr;

// Nominal samples x ~ N(0, s²) with s chosen so that the q-quantile of the normalised vital with
// σ_true equals v_nom: x_q = σ√(−2 ln(1 − v_nom)) = s·z_{(1+q)/2}. Each run opens with a start-up
// turn: its first `turn` samples are 6–12 s in magnitude.
std::vector<std::vector<double>> GaussianRuns(double sigma_true, double q, double v_nom, int runs,
                                              int per_run, int turn, uint64_t seed) {
  const double s = sigma_true * std::sqrt(-2 * std::log(1 - v_nom)) / NormalQuantile((1 + q) / 2);
  std::vector<std::vector<double>> out(runs);
  for (int r = 0; r < runs; ++r) {
    const RandomStream noise(seed, r, "nominal"), big(seed, r, "turn");
    for (int k = 0; k < per_run; ++k)
      out[r].push_back(k < turn ? (k % 2 ? -1 : 1) * s * (6 + 6 * big.Uniform(k))
                                : s * noise.Normal(k));
  }
  return out;
}

TEST(FitGaussianVitalSigma, RecoversSigmaDespiteStartupTurn) {
  const double sigma = 0.4, q = 0.95, v_nom = 0.1;
  const auto runs = GaussianRuns(sigma, q, v_nom, 20, 500, 25, 7);  // 5 % turn samples
  GaussianVitalFitOptions o;
  o.quantile = q;
  o.nominal_vital = v_nom;
  const GaussianVitalFit fit = FitGaussianVitalSigma(runs, o);
  // 9500 nominal samples: the bootstrap standard error of σ is ≈ 0.8 % (0.5–1 % over seeds);
  // 4 % is 5 standard errors.
  EXPECT_NEAR(fit.sigma, sigma, 0.04 * sigma) << fit.summary.BriefReport();
  EXPECT_EQ(fit.sigma_uncertainty.method, "bootstrap");
  EXPECT_TRUE(fit.sigma_uncertainty.Contains(sigma))
      << "[" << fit.sigma_uncertainty.lower << ", " << fit.sigma_uncertainty.upper << "]";
  EXPECT_LT(fit.sigma_uncertainty.std_error, 0.02 * sigma);
  EXPECT_EQ(fit.samples, 10000);
  EXPECT_NEAR(fit.samples - fit.inliers, 500, 5);  // the turn samples, and about none else
  EXPECT_TRUE(fit.summary.usable);
  EXPECT_EQ(fit.summary.solver, "ceres");
  EXPECT_GT(fit.summary.iterations, 0);
  EXPECT_EQ(fit.summary.solver_runs, fit.rejection_rounds);  // one Ceres solve per round
  EXPECT_TRUE(fit.summary.Trusted()) << fit.summary.BriefReport();
  EXPECT_EQ(fit.summary.Flags(), "");
  // The requirement itself: the q-quantile of V over the nominal samples is v_nom.
  std::vector<double> v;
  for (const auto& r : runs)
    for (size_t k = 25; k < r.size(); ++k)
      v.push_back(GaussianVital(r[k], fit.sigma, GaussianForm::kNormalised));
  std::sort(v.begin(), v.end());
  EXPECT_NEAR(SortedQuantile(v, q), v_nom, 0.01);
  // A plain empirical quantile of all samples follows the turn (the test can tell them apart).
  std::vector<double> a;
  for (const auto& r : runs)
    for (double x : r) a.push_back(std::abs(x));
  std::sort(a.begin(), a.end());
  const double naive = SortedQuantile(a, q) / std::sqrt(-2 * std::log(1 - v_nom));
  EXPECT_GT(naive, 1.3 * sigma);
  // The other losses: the rejection step removes the turn, so each recovers σ as well.
  o.bootstrap_replicates = 0;
  for (RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kNone}) {
    o.loss = loss;
    const GaussianVitalFit f = FitGaussianVitalSigma(runs, o);
    EXPECT_NEAR(f.sigma, sigma, 0.04 * sigma) << ToString(loss);
    EXPECT_EQ(f.sigma_uncertainty.method, "none");
    EXPECT_THAT(f.summary.message, HasSubstr("no bootstrap requested"));
    EXPECT_FALSE(f.summary.no_covariance);  // an interval not asked for is not missing
  }
}

TEST(FitGaussianVitalSigma, ScaleOnItsBoundIsFlagged) {
  // Uniform |x| on (0, 1): median 0.5, so s₀ = 0.5/z_0.75 = 0.741, while the QQ line through the
  // uniform quantiles against the half-normal ones has a slope about 20 % lower; bounds within
  // 0.1 % of s₀ cannot hold it, so s ends on one of them.
  std::vector<double> run;
  for (int i = 0; i < 400; ++i) run.push_back((i + 0.5) / 400);
  GaussianVitalFitOptions o;
  o.scale_bound_factor = 1.001;
  o.bootstrap_replicates = 0;
  const GaussianVitalFit fit = FitGaussianVitalSigma({run}, o);
  ASSERT_EQ(fit.summary.at_bound.size(), 1u) << fit.summary.BriefReport();
  EXPECT_EQ(fit.summary.at_bound.front(), "sigma");
  EXPECT_FALSE(fit.summary.Trusted());
  EXPECT_THAT(fit.summary.message, HasSubstr("s at a bound"));
  // The same data with the default bounds: the optimum is inside, nothing flagged.
  o.scale_bound_factor = GaussianVitalFitOptions{}.scale_bound_factor;
  EXPECT_TRUE(FitGaussianVitalSigma({run}, o).summary.Trusted());
}

TEST(FitGaussianVitalSigma, BlockBootstrapOnASingleRun) {
  const auto runs = GaussianRuns(0.25, 0.9, 0.2, 1, 4000, 100, 11);
  GaussianVitalFitOptions o;
  o.quantile = 0.9;
  o.nominal_vital = 0.2;
  o.bootstrap_block_samples = 200;
  o.bootstrap_replicates = 100;
  const GaussianVitalFit fit = FitGaussianVitalSigma(runs, o);
  EXPECT_NEAR(fit.sigma, 0.25, 0.05 * 0.25);  // 3900 samples: ~1.3 % standard error, ~4×
  EXPECT_TRUE(fit.sigma_uncertainty.Contains(0.25));
  EXPECT_EQ(fit.sigma_uncertainty.replicates, 100);
  EXPECT_THAT(fit.summary.message, HasSubstr("20 blocks"));
  // Whole-run bootstrap of a single run is impossible, and said so.
  o.bootstrap_block_samples = 0;
  const GaussianVitalFit one = FitGaussianVitalSigma(runs, o);
  EXPECT_EQ(one.sigma_uncertainty.method, "none");
  EXPECT_THAT(one.summary.message, HasSubstr("at least 2 runs"));
  EXPECT_TRUE(one.summary.no_covariance);  // asked for, not available
  EXPECT_FALSE(one.summary.Trusted());
  EXPECT_TRUE(fit.summary.Trusted()) << fit.summary.BriefReport();
}

TEST(FitGaussianVitalSigma, RejectsMalformedInput) {
  const auto runs = GaussianRuns(0.4, 0.95, 0.1, 2, 50, 0, 3);
  ExpectInvalid([] { FitGaussianVitalSigma({}); }, "0 samples given");
  ExpectInvalid([] { FitGaussianVitalSigma({{}, {}}); }, "0 samples given");
  auto bad = runs;
  bad[1][7] = NAN;
  ExpectInvalid([&] { FitGaussianVitalSigma(bad); }, "sample 7 of run 1 is nan");
  ExpectInvalid([] { FitGaussianVitalSigma({std::vector<double>(30, 0.0)}); }, "not identifiable");
  GaussianVitalFitOptions o;
  o.quantile = 1.0;
  ExpectInvalid([&] { FitGaussianVitalSigma(runs, o); }, "gaussian_vital_fit.quantile = 1");
  o = {};
  o.nominal_vital = 0.0;
  ExpectInvalid([&] { FitGaussianVitalSigma(runs, o); }, "gaussian_vital_fit.nominal_vital = 0");
  o = {};
  o.confidence = 1.5;
  ExpectInvalid([&] { FitGaussianVitalSigma(runs, o); }, "confidence = 1.5");
}

// Synthetic runs with known vital-signal noise (synthetic_traces.h): each σ of the normalised
// vital follows from its signal's standard deviation s as σ = s·z_{(1+q)/2}/√(−2 ln(1 − v_nom)).
TEST(CalibrateGaussianVitals, FitsTheThreeSigmasFromNominalRuns) {
  std::vector<RunTrace> runs;
  SyntheticTraceSpec spec;
  spec.samples = 1000;
  for (int i = 0; i < 10; ++i) runs.push_back(MakeSyntheticTrace(spec, 8, i));
  GaussianVitalFitOptions o;
  o.bootstrap_replicates = 50;
  VitalParams start;
  start.k_distance_rate = 7.0;
  const GaussianVitalsCalibration cal = CalibrateGaussianVitals(runs, start, o);
  const double factor =
      NormalQuantile((1 + o.quantile) / 2) / std::sqrt(-2 * std::log(1 - o.nominal_vital));
  // 10 000 samples each: ~0.8 % standard error (as above); 4 %.
  EXPECT_NEAR(cal.vitals.sigma_accel, spec.accel_noise_m_s2 * factor,
              0.04 * spec.accel_noise_m_s2 * factor);
  EXPECT_NEAR(cal.vitals.sigma_heading_rate, spec.heading_rate_noise_rad_s * factor,
              0.04 * spec.heading_rate_noise_rad_s * factor);
  EXPECT_NEAR(cal.vitals.sigma_voltage_rate, spec.voltage_rate_noise_V_s * factor,
              0.04 * spec.voltage_rate_noise_V_s * factor);
  EXPECT_EQ(cal.vitals.sigma_accel, cal.accel.sigma);
  EXPECT_EQ(cal.vitals.gaussian_form, GaussianForm::kNormalised);
  EXPECT_EQ(cal.vitals.k_distance_rate, 7.0);  // not a Gaussian vital: kept
  EXPECT_EQ(cal.heading_rate.sigma_uncertainty.replicates, 50);
}

// Labels y ~ Bernoulli(1/(1 + exp(−k(ḋ − x0)))) at ḋ uniform over [−0.4, 0.6] m/s.
void LogisticSamples(double k, double x0, int n, uint64_t seed, std::vector<double>& x,
                     std::vector<std::uint8_t>& y) {
  const RandomStream rs(seed, 0, "logistic");
  for (int i = 0; i < n; ++i) {
    x.push_back(-0.4 + rs.Uniform(i, 0));
    y.push_back(rs.Uniform(i, 1) < LogisticVital(x.back(), k, x0) ? 1 : 0);
  }
}

TEST(FitLogisticVital, RecoversPaperValuesWithFisherCovariance) {
  std::vector<double> x;
  std::vector<std::uint8_t> y;
  LogisticSamples(20.0, 0.1, 5000, 5, x, y);
  const LogisticVitalFit fit = FitLogisticVital(x, y);
  ASSERT_TRUE(fit.summary.usable) << fit.summary.BriefReport();
  EXPECT_EQ(fit.summary.termination, "CONVERGENCE");
  EXPECT_EQ(fit.k_uncertainty.method, "covariance");
  // Fisher standard errors for this design: σ_k ≈ 0.70 s/m, σ_x0 ≈ 0.0032 m/s (equal to the
  // spread of the estimates over 200 seeds, whose 95 % intervals covered the truth 95 % of the
  // time); the tolerances are ~4 of them, and the truth must lie inside the reported intervals.
  EXPECT_NEAR(fit.k, 20.0, 3.0) << fit.summary.BriefReport();
  EXPECT_NEAR(fit.x0, 0.1, 0.013);
  EXPECT_TRUE(fit.k_uncertainty.Contains(20.0)) << fit.k << " ± " << fit.k_uncertainty.std_error;
  EXPECT_TRUE(fit.x0_uncertainty.Contains(0.1)) << fit.x0 << " ± " << fit.x0_uncertainty.std_error;
  EXPECT_NEAR(fit.k_uncertainty.std_error, 0.70, 0.07);  // 0.665–0.717 over seeds
  EXPECT_FALSE(fit.k_at_bound);
  EXPECT_TRUE(fit.summary.Trusted()) << fit.summary.BriefReport();
  EXPECT_EQ(fit.samples, 5000);
  // The covariance is the Fisher information's inverse: a 4× larger sample halves the errors.
  std::vector<double> x4;
  std::vector<std::uint8_t> y4;
  LogisticSamples(20.0, 0.1, 20000, 6, x4, y4);
  const LogisticVitalFit fit4 = FitLogisticVital(x4, y4);
  EXPECT_NEAR(fit4.k_uncertainty.std_error / fit.k_uncertainty.std_error, 0.5, 0.1);
}

TEST(FitLogisticVital, SeparableClassesAndInvertedLabelsAreFlagged) {
  const std::vector<double> x = {-0.3, -0.25, -0.2, 0.3, 0.35, 0.4};
  const LogisticVitalFit fit = FitLogisticVital(x, {0, 0, 0, 1, 1, 1});
  EXPECT_TRUE(fit.classes_separable);
  EXPECT_GT(fit.k, 50.0);  // heading for +∞
  EXPECT_EQ(fit.k_uncertainty.method, "none");
  EXPECT_THAT(fit.summary.message, HasSubstr("separable"));
  EXPECT_TRUE(fit.summary.no_covariance);
  EXPECT_FALSE(fit.summary.Trusted());
  EXPECT_THAT(fit.summary.Flags(), HasSubstr("no covariance"));
  // Degraded samples with the smaller ḋ want k < 0: k ends on its lower bound.
  std::vector<double> xi;
  std::vector<std::uint8_t> yi;
  LogisticSamples(20.0, 0.1, 500, 9, xi, yi);
  for (auto& v : yi) v = 1 - v;
  const LogisticVitalFit inv = FitLogisticVital(xi, yi);
  EXPECT_FALSE(inv.classes_separable);
  EXPECT_TRUE(inv.k_at_bound);
  EXPECT_NEAR(inv.k, LogisticVitalFitOptions{}.k_lower, 1e-9);
  EXPECT_EQ(inv.x0_uncertainty.method, "none");
  EXPECT_THAT(inv.summary.message, HasSubstr("at a bound (k"));
  // The flags a report and `calibrate` act on: k on its bound, no covariance, not trusted.
  ASSERT_FALSE(inv.summary.at_bound.empty());
  EXPECT_EQ(inv.summary.at_bound.front(), "k");
  EXPECT_EQ(inv.summary.at_bound.size(), inv.x0_at_bound ? 2u : 1u);
  EXPECT_TRUE(inv.summary.no_covariance);
  EXPECT_FALSE(inv.summary.Trusted());
  EXPECT_THAT(inv.summary.Flags(), HasSubstr("at bound (k"));
  EXPECT_THAT(inv.summary.BriefReport(), HasSubstr("[at bound (k"));
}

TEST(FitLogisticVital, RejectsMalformedInput) {
  ExpectInvalid([] { FitLogisticVital({0.1, 0.2}, {0}); }, "2 distance rates but 1 labels");
  ExpectInvalid([] { FitLogisticVital({0.1, NAN}, {0, 1}); }, "sample 1 has distance rate nan");
  ExpectInvalid([] { FitLogisticVital({0.1, 0.2}, {0, 2}); }, "label 2");
  ExpectInvalid([] { FitLogisticVital({0.1, 0.2}, {0, 0}); }, "0 degraded");
  ExpectInvalid([] { FitLogisticVital({}, {}); }, "0 nominal and 0 degraded");
  ExpectInvalid([] { FitLogisticVital({0.1, 0.1}, {0, 1}); }, "all distance rates are equal");
  LogisticVitalFitOptions o;
  o.k_lower = 0.0;
  ExpectInvalid([&] { FitLogisticVital({0.1, 0.2}, {0, 1}, o); }, "logistic_vital_fit.k_lower = 0");
}

}  // namespace
}  // namespace roverhm
