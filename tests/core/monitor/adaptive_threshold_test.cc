// Adaptive threshold ΔR_tol = LPF(c + |HPF(U)| + κH|R|) on held inputs (paper Fig. 5): the
// formula at one sample by hand, the placement of the hold over a residual step (replayed with
// scalar recurrences), the command input option, angle unwrapping, initial states, Jacobian.
#include "core/monitor/adaptive_threshold.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

constexpr double kThresholdHandTol = 1e-14;    // a few additions of O(1) numbers
constexpr double kReplayTol = 1e-12;  // ZOH Φ, Γ vs exp(): series truncation + rounding

ThresholdParams Params(double c, double kappa) {
  ThresholdParams p;
  p.c = c;
  p.kappa = kappa;
  return p;  // HPF 1st order 0.5 Hz, LPF 1st order 1 Hz
}

TEST(ThresholdBlock, FormulaOnHeldInputsByHand) {
  const ThresholdBlock b(Params(0.02, 1.0));
  ASSERT_EQ(b.StateSize(), 2);
  Eigen::Vector2d x(0.3, 0.07);  // x_h (low-passed U inside the HPF), x_l (LPF state)
  ThresholdHeld held;
  const ThresholdSample s = b.OnSample(x, 0.1, 0.0, 0.8, {}, held);
  EXPECT_NEAR(s.th_c, 0.02, kThresholdHandTol);
  EXPECT_NEAR(s.th_d, 0.2, kThresholdHandTol);   // |U − x_h| = |0.1 − 0.3|
  EXPECT_NEAR(s.th_l, 0.08, kThresholdHandTol);  // κ H |R| = 0.8 · 0.1
  EXPECT_NEAR(s.tolerance, 0.07, kThresholdHandTol);  // LPF output = x_l at the sample (D_l = 0)
  EXPECT_TRUE(s.alarm);                      // 0.1 > 0.07
  EXPECT_EQ(held.hpf_input, 0.1);
  EXPECT_NEAR(held.lpf_input, 0.3, kThresholdHandTol);  // w = c + th_d + th_l
  // Derivatives with those held inputs: ẋ_h = (U − x_h)/τ_h, ẋ_l = (w − x_l)/τ_l.
  Eigen::Vector2d xdot;
  b.CalcDerivatives(x, held, xdot);
  const double tau_h = 1.0 / (2 * M_PI * 0.5), tau_l = 1.0 / (2 * M_PI * 1.0);
  EXPECT_NEAR(xdot(0), (0.1 - 0.3) / tau_h, 1e-12);
  EXPECT_NEAR(xdot(1), (0.3 - 0.07) / tau_l, 1e-12);
  // A negative residual enters through |R|.
  ThresholdHeld held2;
  const ThresholdSample n = b.OnSample(x, -0.1, 0.0, 0.8, {}, held2);
  EXPECT_NEAR(n.th_d, 0.4, kThresholdHandTol);  // |−0.1 − 0.3|
  EXPECT_NEAR(n.th_l, 0.08, kThresholdHandTol);
  EXPECT_TRUE(n.alarm);
}

// Step in R at sample kf with constant H; the block's states are propagated exactly over each
// interval with the held inputs and compared with hand recurrences:
//   x_h,k+1 = a_h x_h,k + (1 − a_h) U_k,   x_l,k+1 = a_l x_l,k + (1 − a_l) w_k,   a = e^{−T/τ}.
TEST(ThresholdBlock, HoldPlacementOverAResidualStep) {
  const double c = 0.02, kappa = 1.0, H = 0.9, T = 0.02, r0 = 0.001, r1 = 0.17;
  const int kf = 10, n = 60;
  const ThresholdBlock b(Params(c, kappa));
  const auto dh = b.hpf().Discretize(T), dl = b.lpf().Discretize(T);
  const double ah = std::exp(-T * 2 * M_PI * 0.5), al = std::exp(-T * 2 * M_PI * 1.0);

  Eigen::Vector2d x;
  b.CalcInitialState(r0, 0.0, H, {}, FilterInit::kSteadyState, x);
  ThresholdHeld held;
  double xh = r0, xl = c + kappa * H * r0;  // hand: both filters at rest for the first inputs
  std::vector<bool> alarms;
  for (int k = 0; k < n; ++k) {
    const double R = k < kf ? r0 : r1;
    const ThresholdSample s = b.OnSample(x, R, 0.0, H, {}, held);
    // Hand value of this sample.
    const double th_d = std::abs(R - xh), w = c + th_d + kappa * H * std::abs(R);
    ASSERT_NEAR(s.th_d, th_d, kReplayTol) << k;
    ASSERT_NEAR(s.tolerance, xl, kReplayTol) << k;
    alarms.push_back(s.alarm);
    // Exact propagation of the block over [t_k, t_k+1) with held U_k = R, w_k.
    x.head<1>() = dh.Phi * x.head<1>() + dh.Gamma * held.hpf_input;
    x.tail<1>() = dl.Phi * x.tail<1>() + dl.Gamma * held.lpf_input;
    xh = ah * xh + (1 - ah) * R;
    xl = al * xl + (1 - al) * w;
  }
  for (int k = 0; k < kf; ++k) EXPECT_FALSE(alarms[k]) << k;
  // The step sample is compared with a tolerance that has not seen it: alarm at once.
  EXPECT_TRUE(alarms[kf]);
  // Then the threshold tracks the residual (c + |HPF| + κH|R| > |R| once the LPF catches up):
  // the alarm clears within a few LPF time constants (τ_l = 0.16 s = 8 samples).
  EXPECT_FALSE(alarms[kf + 16]);
  EXPECT_FALSE(alarms[n - 1]);
}

TEST(ThresholdBlock, CommandInputDrivesTheHighPass) {
  ThresholdParams p = Params(0.02, 0.0);
  p.input = ThresholdInput::kCommand;
  const ThresholdBlock b(p);
  Eigen::Vector2d x(0.0, 0.0);
  ThresholdHeld held;
  const ThresholdSample s = b.OnSample(x, 0.1, 0.5, 1.0, {}, held);
  EXPECT_NEAR(s.th_d, 0.5, kThresholdHandTol);  // |U − x_h| with U = command
  EXPECT_EQ(held.hpf_input, 0.5);
  EXPECT_EQ(s.th_l, 0.0);  // κ = 0
}

TEST(ThresholdBlock, UnwrapsAngleInputAcrossPi) {
  ThresholdParams p = Params(0.02, 1.0);
  p.unwrap_angle = true;
  const ThresholdBlock wrapped(p);
  p.unwrap_angle = false;
  const ThresholdBlock raw(p);
  const double r_before = M_PI - 0.01, r_after = -M_PI + 0.01;  // a +0.02 rad change
  Eigen::Vector2d xw, xr;
  wrapped.CalcInitialState(r_before, 0.0, 1.0, {}, FilterInit::kSteadyState, xw);
  raw.CalcInitialState(r_before, 0.0, 1.0, {}, FilterInit::kSteadyState, xr);
  ThresholdHeld hw, hr;
  wrapped.OnSample(xw, r_before, 0.0, 1.0, {}, hw);
  raw.OnSample(xr, r_before, 0.0, 1.0, {}, hr);
  const ThresholdSample sw = wrapped.OnSample(xw, r_after, 0.0, 1.0, {}, hw);
  const ThresholdSample sr = raw.OnSample(xr, r_after, 0.0, 1.0, {}, hr);
  EXPECT_NEAR(sw.th_d, 0.02, 1e-12);                  // the real change
  EXPECT_NEAR(sr.th_d, 2 * M_PI - 0.02, 1e-12);       // the wrap seen as a 2π step
  EXPECT_NEAR(hw.hpf_input, M_PI + 0.01, 1e-12);      // unwrapped input held
  EXPECT_NEAR(sw.th_l, M_PI - 0.01, 1e-12);           // th_l keeps the wrapped |R|
}

TEST(ThresholdBlock, InitialStates) {
  const ThresholdBlock b(Params(0.02, 1.0));
  Eigen::Vector2d x;
  ThresholdHeld held;
  b.CalcInitialState(0.05, 0.0, 0.6, {}, FilterInit::kSteadyState, x);
  ThresholdSample s = b.OnSample(x, 0.05, 0.0, 0.6, {}, held);
  EXPECT_NEAR(s.th_d, 0.0, kThresholdHandTol);
  EXPECT_NEAR(s.tolerance, 0.02 + 0.6 * 0.05, kThresholdHandTol);
  Eigen::Vector2d xdot;
  b.CalcDerivatives(x, held, xdot);
  EXPECT_LT(xdot.norm(), 1e-12);  // at rest: no start-up transient
  b.CalcInitialState(0.05, 0.0, 0.6, {}, FilterInit::kZero, x);
  held = ThresholdHeld{};
  s = b.OnSample(x, 0.05, 0.0, 0.6, {}, held);
  EXPECT_EQ(s.tolerance, 0.0);
  EXPECT_NEAR(s.th_d, 0.05, kThresholdHandTol);
  EXPECT_TRUE(s.alarm);
}

TEST(ThresholdBlock, JacobianIsBlockDiagonalAndMatchesTriplets) {
  ThresholdParams p = Params(0.02, 1.0);
  p.hpf = FilterSpec::HighPass(2, 0.5);
  const ThresholdBlock b(p);
  ASSERT_EQ(b.StateSize(), 3);
  Eigen::MatrixXd J(3, 3);
  b.CalcJacobian(J);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(3, 3);
  expected.topLeftCorner(2, 2) = b.hpf().A();
  expected(2, 2) = b.lpf().a(0, 0);
  EXPECT_TRUE(J.isApprox(expected));
  std::vector<Eigen::Triplet<double>> t;
  b.AppendJacobianTriplets(5, t);
  Eigen::MatrixXd from_t = Eigen::MatrixXd::Zero(8, 8);
  for (const auto& e : t) from_t(e.row(), e.col()) += e.value();
  EXPECT_TRUE(from_t.bottomRightCorner(3, 3).isApprox(J));
  EXPECT_EQ(t.size(), 4u);  // A_h has a structural zero at (0, 0)
  // Finite differences of CalcDerivatives (linear: exact up to rounding).
  Eigen::Vector3d x(0.1, -0.2, 0.3), f0, f1;
  ThresholdHeld held{0.4, 0.5, true};
  b.CalcDerivatives(x, held, f0);
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d xp = x;
    xp(j) += 1e-6;
    b.CalcDerivatives(xp, held, f1);
    EXPECT_TRUE((((f1 - f0) / 1e-6) - J.col(j)).norm() < 1e-6 * (1 + J.norm())) << j;
  }
}

TEST(StaticThreshold, StrictlyGreater) {
  const StaticThreshold s{0.05};
  EXPECT_FALSE(s.Alarm(0.05));
  EXPECT_TRUE(s.Alarm(-0.0501));
  EXPECT_THROW(StaticThreshold{-1.0}.Validate("monitor.static_thresholds.heading"), std::invalid_argument);
}

TEST(ThresholdParams, ValidateNamesTheField) {
  // Defaults (docs/model.md §7): command input, with c and κ from the committed calibration
  // (their values: tests/studies/calibrate/committed_calibration_test.cc); the paper figure's
  // wiring keeps the residual input, κ = 1 and the original c_ψ = 2°, c_V = 0.02 m/s.
  ThresholdParams p = ThresholdParams::HeadingDefaults();
  EXPECT_EQ(p.input, ThresholdInput::kCommand);
  EXPECT_TRUE(p.unwrap_angle);
  EXPECT_FALSE(ThresholdParams::VelocityDefaults().unwrap_angle);
  EXPECT_EQ(ThresholdParams::VelocityDefaults().input, ThresholdInput::kCommand);
  const ThresholdParams ph = ThresholdParams::PaperFigureHeading(), pv = ThresholdParams::PaperFigureVelocity();
  EXPECT_NEAR(ph.c, 2.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(ph.kappa, 1.0);
  EXPECT_EQ(ph.input, ThresholdInput::kResidual);
  EXPECT_TRUE(ph.unwrap_angle);
  EXPECT_EQ(pv.c, 0.02);
  EXPECT_EQ(pv.kappa, 1.0);
  EXPECT_EQ(pv.input, ThresholdInput::kResidual);
  p.c = -0.1;
  try {
    p.Validate("monitor.heading_threshold");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monitor.heading_threshold.c = -0.1"), std::string::npos) << e.what();
  }
  p = ThresholdParams::HeadingDefaults();
  p.lpf.kind = FilterKind::kHighPass;
  EXPECT_THROW(p.Validate("t"), std::invalid_argument);
  p = ThresholdParams::HeadingDefaults();
  p.hpf.cutoff_hz = 0.0;
  EXPECT_THROW(ThresholdBlock{p}, std::invalid_argument);
}

// CUSUM (Basseville & Nikiforov 1993, §2.2): with th_d = 0 (demand gain 0) and no terrain the
// scale is c, so z = R / c; ν = 0.5, h = 2. By hand:
//   k  R     z     g⁺                      g⁻                     G     alarm
//   0  0.2   1.0   max(0, 0 + 1 − .5) = .5  max(0, 0 − 1 − .5) = 0  0.5   no
//   1  0.3   1.5   .5 + 1.5 − .5 = 1.5      0                      1.5   no
//   2  0.04  0.2   1.5 + .2 − .5 = 1.2      0                      1.2   no
//   3  0.4   2.0   1.2 + 2 − .5 = 2.7       0                      2.7   yes → both restart at 0
//   4  −0.6  −3.0  0                        0 + 3 − .5 = 2.5       2.5   yes → restart
//   5  0.08  0.4   0 (0.4 − .5 < 0)         0                      0     no
TEST(ThresholdBlock, CusumStatisticAndRestartByHand) {
  ThresholdParams p = Params(0.2, 0.0);
  p.demand_gain = 0.0;
  p.cusum = {0.5, 2.0};
  const ThresholdBlock b(p);
  Eigen::Vector2d x(0.0, 0.2);
  ThresholdHeld held;
  const double R[] = {0.2, 0.3, 0.04, 0.4, -0.6, 0.08};
  const double z[] = {1.0, 1.5, 0.2, 2.0, -3.0, 0.4};
  const double G[] = {0.5, 1.5, 1.2, 2.7, 2.5, 0.0};
  const bool alarm[] = {false, false, false, true, true, false};
  for (int k = 0; k < 6; ++k) {
    const ThresholdSample s = b.OnSample(x, R[k], 0.0, 1.0, {}, held);
    EXPECT_NEAR(s.normalised, z[k], kThresholdHandTol) << "k = " << k;
    EXPECT_NEAR(s.cusum, G[k], kThresholdHandTol) << "k = " << k;
    EXPECT_EQ(s.cusum_alarm, alarm[k]) << "k = " << k;
  }
  EXPECT_EQ(held.cusum_up, 0.0);
  EXPECT_EQ(held.cusum_down, 0.0);
  // The recursion alone (no restart) keeps accumulating past h: after k = 3 it continues from 2.7.
  double up = 0.0, down = 0.0, g = 0.0;
  for (int k = 0; k < 5; ++k) g = CusumUpdate(z[k], 0.5, up, down);
  EXPECT_NEAR(up, 0.0, kThresholdHandTol);            // 2.7 − 3 − .5 < 0
  EXPECT_NEAR(down, 2.5, kThresholdHandTol);          // 0 + 3 − .5
  EXPECT_NEAR(g, 2.5, kThresholdHandTol);
  // A zero scale: z = ±∞ under a nonzero residual (an immediate alarm), 0 under a zero one.
  ThresholdParams zero = p;
  zero.c = 0.0;
  const ThresholdBlock bz(zero);
  ThresholdHeld hz;
  EXPECT_EQ(bz.OnSample(x, 0.0, 0.0, 1.0, {}, hz).normalised, 0.0);
  const ThresholdSample inf = bz.OnSample(x, -1e-9, 0.0, 1.0, {}, hz);
  EXPECT_TRUE(std::isinf(inf.normalised) && inf.normalised < 0);
  EXPECT_TRUE(inf.cusum_alarm);
}

// Terrain factor: th_c = c (1 + β_s S + β_q Q) at the sample's map features.
TEST(ThresholdBlock, TerrainFactorScalesTheConstant) {
  ThresholdParams p = Params(0.02, 0.0);
  p.terrain_slope_gain = 4.0;
  p.terrain_roughness_gain_per_m = 50.0;
  const ThresholdBlock b(p);
  Eigen::Vector2d x(0.0, 0.0);
  ThresholdHeld held;
  const ThresholdSample s = b.OnSample(x, 0.0, 0.0, 1.0, MapFeatures{0.1, 0.004}, held);
  EXPECT_NEAR(s.th_c, 0.02 * (1 + 4.0 * 0.1 + 50.0 * 0.004), kThresholdHandTol);  // 0.02 · 1.6
  EXPECT_NEAR(held.lpf_input, 0.032, kThresholdHandTol);
  // The steady-state start holds the terrain-scaled level.
  b.CalcInitialState(0.0, 0.0, 1.0, MapFeatures{0.1, 0.004}, FilterInit::kSteadyState, x);
  EXPECT_NEAR(b.OnSample(x, 0.0, 0.0, 1.0, MapFeatures{0.1, 0.004}, held).tolerance, 0.032, kThresholdHandTol);
}

}  // namespace
}  // namespace roverhm
