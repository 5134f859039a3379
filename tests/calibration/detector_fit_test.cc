// Detector calibration (calibration/detector_fit.h) on a synthetic ensemble whose answer is known
// in closed form, for every residual family at once: each channel's residual is 0 except one
// spike per run at its own sample, so every test's nominal level is read off the spike heights.
//   static    Y = |R|: the cluster peaks are the family's spike heights p; with n_u = 5 and a
//             budget below what the data resolve the level is v = u + β ln(λ_u/λ) with u the 6th
//             largest peak, β = mean of the 5 largest − u, λ_u = 5/E, λ = B·n_f/16.
//   adaptive  with the command input at U = 0 (th_d = 0) and R = 0 before a spike, the tolerance
//             at the spike sample is ΔR_tol(0) = 0 and T̃ = 1 (the LPF holds the previous
//             samples' w, strictly proper), so y = |R| and ĉ = v for every shape; the objective
//             J = ĉ·mean(1/(1 − κH)) is smallest at κ = 0 and ties in the cut-offs, which keep
//             their start values; the map shows nothing (S = Q = 0), so no terrain gain.
//   CUSUM     z = R/ĉ, so the cluster peak is p/ĉ − ν, an affine image of p: ĥ = v/ĉ − ν = 1 − ν,
//             and J_cusum = (ν + (1 − ν)/N_W)·ĉ is smallest at the smallest drift of the grid.
#include "calibration/detector_fit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/calibration/calibration_test_util.h"

namespace roverhm {
namespace {

constexpr double kT = 0.02;          // sample period [s]
constexpr long kSamples = 1200;      // 24 s per run
constexpr int kRuns = 10;
constexpr double kLevelTol = 1e-9;   // relative: steady-state filters hold 1 to rounding

// Spike heights, heights[run][channel], in (1, 2) × the family's scale.
std::vector<std::vector<double>> Heights() {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(1.0, 2.0);
  std::vector<std::vector<double>> h(kRuns, std::vector<double>(kResidualChannelCount));
  for (auto& run : h)
    for (double& v : run) v = u(rng);
  return h;
}
double Scale(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return 0.01;
    case ResidualFamily::kVelocity: return 0.02;
    case ResidualFamily::kWheelSpeed: return 0.1;
    case ResidualFamily::kMotorCurrent: return 0.05;
    case ResidualFamily::kEffort: return 0.2;
  }
  return 1.0;
}

std::vector<RunTrace> SpikeEnsemble(const std::vector<std::vector<double>>& heights) {
  std::vector<RunTrace> runs;
  for (int r = 0; r < kRuns; ++r) {
    RunTrace t;
    t.sample_period_s = kT;
    for (long k = 0; k < kSamples; ++k) {
      MonitorInputs in;
      for (int c = 0; c < kResidualChannelCount; ++c) {
        if (k != 40 + 70 * c) continue;  // 70 samples (1.4 s) apart: one cluster per spike
        const double v = heights[r][c] * Scale(ChannelAt(c).family);
        if (c == 0) in.heading_residual_rad = v;
        else if (c == 1) in.velocity_residual_m_s = v;
        else in.actuator_residual[c - kPaperChannelCount] = v;
      }
      t.Append(k * kT, true, in, VitalInputs{});
    }
    runs.push_back(std::move(t));
  }
  return runs;
}

TEST(FitDetectors, EveryChannelOfASpikeEnsembleByHand) {
  const auto heights = Heights();
  const std::vector<RunTrace> runs = SpikeEnsemble(heights);
  DetectorFitOptions o;
  o.tail_exceedances = 5;
  o.bootstrap_replicates = 0;
  const DetectorFit fit = FitDetectors(runs, HealthMonitorParams{}, o);
  const double E = kRuns * kSamples * kT / 3600.0;
  EXPECT_NEAR(fit.exposure_h, E, 1e-12);
  EXPECT_EQ(fit.runs, kRuns);
  ASSERT_EQ(fit.families.size(), std::size(kResidualFamilies));
  const double nu_min = *std::min_element(o.cusum_drift_grid.begin(), o.cusum_drift_grid.end());
  for (const FamilyFit& ff : fit.families) {
    SCOPED_TRACE(ToString(ff.family));
    std::vector<double> p;
    for (int r = 0; r < kRuns; ++r)
      for (int c = FirstChannel(ff.family); c < FirstChannel(ff.family) + ChannelCount(ff.family); ++c)
        p.push_back(heights[r][c] * Scale(ff.family));
    std::sort(p.begin(), p.end(), std::greater<double>());
    const double u = p[5];
    const double beta = (p[0] + p[1] + p[2] + p[3] + p[4]) / 5.0 - u;
    const double budget = o.false_alarms_per_hour * ChannelCount(ff.family) / kResidualChannelCount;
    const double v = u + beta * std::log((5.0 / E) / budget);
    EXPECT_TRUE(ff.fixed.extrapolated);
    EXPECT_NEAR(ff.static_level, v, kLevelTol * v);
    EXPECT_NEAR(ff.threshold.c, v, kLevelTol * v);
    EXPECT_EQ(ff.threshold.kappa, 0.0);
    EXPECT_EQ(ff.threshold.hpf.cutoff_hz, o.start_hpf_cutoff_hz);
    EXPECT_EQ(ff.threshold.lpf.cutoff_hz, o.start_lpf_cutoff_hz);
    EXPECT_EQ(ff.threshold.terrain_slope_gain, 0.0);
    EXPECT_EQ(ff.threshold.terrain_roughness_gain_per_m, 0.0);
    EXPECT_EQ(ff.threshold.cusum.drift, nu_min);
    EXPECT_NEAR(ff.threshold.cusum.threshold, 1.0 - nu_min, kLevelTol);
    // The monitor the fit returns carries every fitted value.
    EXPECT_TRUE(fit.params.Threshold(ff.family) == ff.threshold);
    EXPECT_EQ(fit.params.Static(ff.family).level, ff.static_level);
  }
}

// A budget the data resolve: the empirical level, exactly m = ⌊λE⌋ peaks above it.
TEST(FitDetectors, EmpiricalLevelWhenTheBudgetIsWithinTheData) {
  const auto heights = Heights();
  const std::vector<RunTrace> runs = SpikeEnsemble(heights);
  DetectorFitOptions o;
  o.tail_exceedances = 5;
  o.bootstrap_replicates = 0;
  const double E = kRuns * kSamples * kT / 3600.0;
  o.false_alarms_per_hour = 16 * 6.5 / E;  // heading: λE = 6.5 ≥ n_u = 5, m = 6
  const DetectorFit fit = FitDetectors(runs, HealthMonitorParams{}, o);
  const FamilyFit& heading = fit.families.front();
  ASSERT_EQ(heading.family, ResidualFamily::kHeading);
  std::vector<double> p;
  for (int r = 0; r < kRuns; ++r) p.push_back(heights[r][0] * Scale(ResidualFamily::kHeading));
  std::sort(p.begin(), p.end(), std::greater<double>());
  EXPECT_FALSE(heading.fixed.extrapolated);
  EXPECT_EQ(heading.static_level, p[6]);
  EXPECT_EQ(heading.fixed.empirical_exceedances, 6);
}

TEST(FitDetectors, RejectsBadInput) {
  DetectorFitOptions o;
  o.false_alarms_per_hour = 0.0;
  ExpectInvalid([&] { o.Validate(); }, "detector_fit.false_alarms_per_hour");
  o = {};
  o.kappa_grid = {};
  ExpectInvalid([&] { o.Validate(); }, "detector_fit.kappa_grid");
  o = {};
  o.tail_exceedances = 4;
  ExpectInvalid([&] { o.Validate(); }, "detector_fit.tail_exceedances");
  const auto runs = SpikeEnsemble(Heights());
  HealthMonitorParams zero;
  zero.initial_state = FilterInit::kZero;
  ExpectInvalid([&] { FitDetectors(runs, zero); }, "steady-state");
  std::vector<RunTrace> inactive = {runs.front()};
  for (auto& a : inactive.front().active) a = 0;
  ExpectInvalid([&] { FitDetectors(inactive, HealthMonitorParams{}); }, "no nominal samples");
}

}  // namespace
}  // namespace roverhm
