// Calibration of the threshold constant c (calibration/threshold_constant_fit.h): a known c
// recovered where the rest of the threshold vanishes (κ = 0, HPF on a constant command), so that
// c is the (1 + m)-scaled q-quantile of |R| with a closed form; the envelope (q = 1) with the full
// default threshold leaves the nominal samples alarm-free by exactly the margin and one ulp less
// does not; bounds, sample selection and malformed input.
#include "calibration/threshold_constant_fit.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calibration/statistics.h"
#include "calibration/synthetic_traces.h"
#include "core/monitor/monitor_replay.h"
#include "tests/calibration/calibration_test_util.h"

namespace roverhm {
namespace {

using ::testing::HasSubstr;

// κ = 0 and the HPF on the (constant) command: th_d = th_l = 0, so ΔR_tol = c exactly.
HealthMonitorParams ConstantOnlyThresholds() {
  HealthMonitorParams p;
  for (ThresholdParams* t : {&p.heading_threshold, &p.velocity_threshold}) {
    t->kappa = 0.0;
    t->input = ThresholdInput::kCommand;
  }
  return p;
}

std::vector<RunTrace> NoiseRuns(int runs, long samples, double tau_s, uint64_t seed) {
  std::vector<RunTrace> out;
  for (int i = 0; i < runs; ++i) {
    SyntheticTraceSpec s;
    s.samples = samples;
    s.noise_correlation_s = tau_s;
    out.push_back(MakeSyntheticTrace(s, seed, i));
  }
  return out;
}

TEST(FitThresholdConstant, RecoversTheScaledResidualQuantile) {
  std::vector<RunTrace> runs = NoiseRuns(20, 1000, 0.0, 3);
  // Samples that must not count: after a large fault, and while the monitor is inactive.
  SyntheticTraceSpec faulty;
  faulty.samples = 1000;
  faulty.onset_s = 10.0;
  faulty.heading_step_rad = faulty.velocity_step_m_s = 1.0;
  runs.push_back(MakeSyntheticTrace(faulty, 3, 100));
  SyntheticTraceSpec inactive = faulty;
  inactive.onset_s = NAN;
  inactive.active_until_s = 10.0;
  runs.push_back(MakeSyntheticTrace(inactive, 3, 101));
  for (int k = 500; k < 1000; ++k)
    runs.back().heading_residual[k] = runs.back().velocity_residual[k] = 1.0;

  ThresholdConstantFitOptions o;
  o.quantile = 0.99;
  o.margin = 0.1;
  const HealthMonitorParams p = ConstantOnlyThresholds();
  const double z = NormalQuantile((1 + o.quantile) / 2);
  const struct {
    ResidualFamily channel;
    double sigma;
  } cases[] = {{ResidualFamily::kHeading, SyntheticTraceSpec{}.heading_noise_rad},
               {ResidualFamily::kVelocity, SyntheticTraceSpec{}.velocity_noise_m_s}};
  for (const auto& c : cases) {
    const ThresholdConstantFit fit = FitThresholdConstant(runs, p, c.channel, o);
    const double expected = (1 + o.margin) * c.sigma * z;  // c* = (1 + m) σ z_{(1+q)/2}
    // The 0.99 quantile of 21 000 |R| samples has a relative standard error of ≈ 1 %
    // (√(q(1−q)/n) / (2φ(z) z)); 4 % is 4 of them.
    EXPECT_NEAR(fit.c, expected, 0.04 * expected) << ToString(c.channel);
    EXPECT_TRUE(fit.c_uncertainty.Contains(expected))
        << "[" << fit.c_uncertainty.lower << ", " << fit.c_uncertainty.upper << "]";
    EXPECT_EQ(fit.samples, 20 * 1000 + 500 + 500);
    EXPECT_EQ(fit.runs, 22);
    EXPECT_GE(fit.coverage, o.quantile);
    EXPECT_LT(fit.coverage, o.quantile + 1e-3);
    EXPECT_FALSE(fit.at_lower_bound || fit.at_upper_bound);
    EXPECT_TRUE(fit.summary.Trusted()) << fit.summary.BriefReport();
    EXPECT_EQ(fit.summary.termination, "CLOSED_FORM");
    EXPECT_LT(fit.summary.final_cost, fit.summary.initial_cost);  // pinball loss at ĉ vs at 0
  }
}

TEST(FitThresholdConstant, EnvelopeKeepsNominalRunsAlarmFreeByTheMargin) {
  const std::vector<RunTrace> runs = NoiseRuns(8, 1500, 0.3, 5);
  // Both wirings: the defaults (HPF on the command, κ = 0.3) and the paper figure's (HPF on the
  // residual, κ = 1); heading unwrapped in both.
  HealthMonitorParams paper;
  paper.heading_threshold = ThresholdParams::PaperFigureHeading();
  paper.velocity_threshold = ThresholdParams::PaperFigureVelocity();
  ThresholdConstantFitOptions o;
  o.quantile = 1.0;
  o.margin = 0.2;
  for (const HealthMonitorParams& p : {HealthMonitorParams{}, paper})
  for (ResidualFamily channel : {ResidualFamily::kHeading, ResidualFamily::kVelocity}) {
    SCOPED_TRACE(std::string(ToString(p.Threshold(channel).input)) + " " + ToString(channel));
    const ThresholdConstantFit fit = FitThresholdConstant(runs, p, channel, o);
    ASSERT_GT(fit.c, 0.0);
    EXPECT_EQ(fit.coverage, 1.0);
    // q = 1: the bootstrap cannot exceed the sample envelope.
    EXPECT_LE(fit.c_uncertainty.upper, fit.c);
    const bool heading = channel == ResidualFamily::kHeading;
    auto max_scale = [&](double c) {
      ThresholdParams tp = heading ? p.heading_threshold : p.velocity_threshold;
      tp.c = c;
      double s = 0.0;
      for (const RunTrace& r : runs) {
        std::vector<double> tol;
        const auto& res = heading ? r.heading_residual : r.velocity_residual;
        const auto& cmd = heading ? r.heading_command : r.velocity_command;
        ThresholdReplay(tp, r.sample_period_s)
            .CalcTolerances(res, cmd, ReplayTraceHealth(r, p), tol);
        s = std::max(s, CalcCriticalScale(r.t_s, res, tol, r.active, r.onset_s));
      }
      return s;  // max |R|/ΔR_tol over the nominal samples
    };
    // At ĉ the tightest sample has ΔR_tol = (1 + m)|R| exactly (rounding only).
    EXPECT_NEAR(max_scale(fit.c), 1.0 / (1 + o.margin), 1e-12);
    EXPECT_GT(max_scale(fit.c * (1 - 1e-6)), 1.0 / (1 + o.margin));
  }
}

TEST(FitThresholdConstant, BoundsAreReported) {
  const std::vector<RunTrace> runs = NoiseRuns(3, 500, 0.0, 9);
  ThresholdConstantFitOptions o;
  o.c_max = 1e-4;  // far below the noise
  o.bootstrap_replicates = 20;
  const ThresholdConstantFit high =
      FitThresholdConstant(runs, ConstantOnlyThresholds(), ResidualFamily::kHeading, o);
  EXPECT_EQ(high.c, 1e-4);
  EXPECT_TRUE(high.at_upper_bound);
  EXPECT_LT(high.coverage, 0.1);
  EXPECT_THAT(high.summary.message, HasSubstr("c_max"));
  EXPECT_EQ(high.summary.at_bound, std::vector<std::string>{"c"});
  EXPECT_FALSE(high.summary.Trusted());
  // A large κ·H·|R| covers (1 + m)|R| by itself (κ H ≥ 1 + m with H ≈ 1): c = 0.
  HealthMonitorParams p;
  p.heading_threshold.kappa = 5.0;
  p.heading_threshold.lpf = FilterSpec::LowPass(1, 1e3);  // fast: ΔR_tol ≈ w of the sample before
  std::vector<RunTrace> constant = runs;
  for (RunTrace& r : constant)
    std::fill(r.heading_residual.begin(), r.heading_residual.end(), 0.01);
  const ThresholdConstantFit low = FitThresholdConstant(constant, p, ResidualFamily::kHeading, {});
  EXPECT_EQ(low.c, 0.0);
  EXPECT_TRUE(low.at_lower_bound);
  EXPECT_EQ(low.coverage, 1.0);
  // c = 0 is the clamp (the order statistic is negative), not an estimate: flagged as well.
  EXPECT_EQ(low.summary.at_bound, std::vector<std::string>{"c"});
  EXPECT_FALSE(low.summary.no_covariance);  // 3 runs: the bootstrap interval exists
  EXPECT_FALSE(low.summary.Trusted());
  // A bootstrap over a single run is impossible: no interval, flagged.
  const ThresholdConstantFit one = FitThresholdConstant({runs[0]}, ConstantOnlyThresholds(),
                                                        ResidualFamily::kHeading, {});
  EXPECT_TRUE(one.summary.at_bound.empty()) << one.summary.BriefReport();
  EXPECT_TRUE(one.summary.no_covariance);
  EXPECT_EQ(one.summary.Flags(), "no covariance");
}

TEST(FitThresholdConstant, RejectsMalformedInput) {
  const std::vector<RunTrace> runs = NoiseRuns(2, 100, 0.0, 1);
  const HealthMonitorParams p;
  ExpectInvalid([&] { FitThresholdConstant({}, p, ResidualFamily::kHeading); },
                "no nominal samples");
  std::vector<RunTrace> late = runs;
  for (RunTrace& r : late) r.onset_s = 0.0;  // every sample after onset
  ExpectInvalid([&] { FitThresholdConstant(late, p, ResidualFamily::kHeading); },
                "no nominal samples");
  std::vector<RunTrace> bad = runs;
  bad[1].velocity_residual.pop_back();
  ExpectInvalid([&] { FitThresholdConstant(bad, p, ResidualFamily::kVelocity); },
                "runs[1].velocity_residual: 99 samples, t_s has 100");
  bad = runs;
  bad[0].heading_residual[3] = NAN;
  ExpectInvalid([&] { FitThresholdConstant(bad, p, ResidualFamily::kHeading); },
                "runs[0].heading_residual[3]: nan is not finite");
  bad = runs;
  bad[0].t_s[50] += 0.001;
  ExpectInvalid([&] { FitThresholdConstant(bad, p, ResidualFamily::kHeading); },
                "runs[0].t_s[50]");
  HealthMonitorParams zero = p;
  zero.initial_state = FilterInit::kZero;
  ExpectInvalid([&] { FitThresholdConstant(runs, zero, ResidualFamily::kHeading); },
                "steady-state");
  ThresholdConstantFitOptions o;
  o.quantile = 0.0;
  ExpectInvalid([&] { FitThresholdConstant(runs, p, ResidualFamily::kHeading, o); },
                "threshold_constant_fit.quantile = 0");
  o = {};
  o.margin = -0.1;
  ExpectInvalid([&] { FitThresholdConstant(runs, p, ResidualFamily::kHeading, o); },
                "margin = -0.1");
}

}  // namespace
}  // namespace roverhm
