// Vital formulas against hand-computed values (paper §III), the clip of the paper form below
// σ = 1/√(2π), and the discrete signals of VitalSignalDifferentiator (target switch, voltage
// readings, wrapped heading differences, smoothing).
#include "core/monitor/vitals.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

// Hand values below are quoted to 12 significant digits, so compare to 1e-12.
constexpr double kVitalHandTol = 1e-12;
// Differences of exactly representable sample values: rounding only.
constexpr double kVitalRoundTol = 1e-9;

// The differentiator tests below check the raw discrete signals of the paper preset (kRaw
// reference, gyro heading rate): smoothing off.
VitalParams Raw() {
  VitalParams p = VitalParams::Paper();
  p.accel_smoothing_s = p.distance_rate_smoothing_s = 0.0;
  p.heading_rate_smoothing_s = p.voltage_rate_smoothing_s = 0.0;
  return p;
}

TEST(GaussianVital, PaperAndNormalisedFormsAtHandValues) {
  // σ = 0.4, x = 0.3: exp(−0.09/0.32) = exp(−0.28125) = 0.754839601989,
  // 1/(σ√(2π)) = 0.997355701004.
  EXPECT_NEAR(GaussianVital(0.3, 0.4, GaussianForm::kPaper), 0.247156419613, kVitalHandTol);
  EXPECT_NEAR(GaussianVital(0.3, 0.4, GaussianForm::kNormalised), 0.245160398011, kVitalHandTol);
  // The paper form's floor for σ = 0.4: 1 − 0.997355701004 at x = 0.
  EXPECT_NEAR(GaussianVital(0.0, 0.4, GaussianForm::kPaper), 0.002644298996, kVitalHandTol);
  EXPECT_EQ(GaussianVital(0.0, 0.4, GaussianForm::kNormalised), 0.0);
  // Even in x.
  EXPECT_EQ(GaussianVital(-0.3, 0.4, GaussianForm::kPaper), GaussianVital(0.3, 0.4, GaussianForm::kPaper));
  // Saturates at 1 far out.
  EXPECT_NEAR(GaussianVital(10.0, 0.4, GaussianForm::kPaper), 1.0, kVitalHandTol);
}

TEST(GaussianVital, PaperFormIsClippedBelowCriticalSigma) {
  // σ = 0.2: 1/(σ√(2π)) = 1.99471140201; unclipped V(0) = −0.994711, V(0.1) = −0.760327.
  EXPECT_EQ(GaussianVital(0.0, 0.2, GaussianForm::kPaper), 0.0);
  EXPECT_EQ(GaussianVital(0.1, 0.2, GaussianForm::kPaper), 0.0);
  // Above the crossing the value is the formula's own: 1 − 1.99471140201·exp(−1.125).
  EXPECT_NEAR(GaussianVital(0.3, 0.2, GaussianForm::kPaper), 0.352412021671, kVitalHandTol);
  // The clip boundary is σ = 1/√(2π) = 0.398942: just below it V(0) would be negative.
  EXPECT_EQ(GaussianVital(0.0, 0.398, GaussianForm::kPaper), 0.0);
  EXPECT_GT(GaussianVital(0.0, 0.3995, GaussianForm::kPaper), 0.0);
  // The normalised form never needs the clip.
  EXPECT_EQ(GaussianVital(0.0, 0.2, GaussianForm::kNormalised), 0.0);
}

TEST(LogisticVital, HandValuesAndNoOverflow) {
  EXPECT_EQ(LogisticVital(0.1, 20.0, 0.1), 0.5);
  // Nominal ḋ = −0.25 m/s: 1/(1 + e⁷) = 9.11051194401e−4.
  EXPECT_NEAR(LogisticVital(-0.25, 20.0, 0.1), 9.11051194401e-4, kVitalHandTol);
  EXPECT_EQ(LogisticVital(-1e6, 20.0, 0.1), 0.0);
  EXPECT_EQ(LogisticVital(1e6, 20.0, 0.1), 1.0);
}

TEST(CalcVitals, EachInputUsesItsOwnParameters) {
  VitalParams p;
  p.sigma_accel = 0.5;
  p.sigma_heading_rate = 0.25;
  p.sigma_voltage_rate = 2.0;
  p.k_distance_rate = 10.0;
  p.x0_distance_rate_m_s = 0.0;
  p.gaussian_form = GaussianForm::kNormalised;
  VitalInputs in{0.5, 0.0, 0.25, 2.0};  // each input equal to its own σ: 1 − e^{−1/2}
  const VitalValues v = CalcVitals(p, in);
  const double one_sigma = 1.0 - std::exp(-0.5);
  EXPECT_NEAR(v.forward_accel, one_sigma, kVitalHandTol);
  EXPECT_NEAR(v.heading_rate, one_sigma, kVitalHandTol);
  EXPECT_NEAR(v.voltage_rate, one_sigma, kVitalHandTol);
  EXPECT_EQ(v.distance_rate, 0.5);
  EXPECT_NEAR(v.Sum(), 3 * one_sigma + 0.5, kVitalHandTol);
}

TEST(VitalParams, ValidateNamesTheField) {
  VitalParams p;
  p.sigma_heading_rate = 0.0;
  try {
    p.Validate("monitor.vitals");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monitor.vitals.sigma_heading_rate = 0"), std::string::npos)
        << e.what();
  }
  p = VitalParams{};
  p.voltage_rate_smoothing_s = -1.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  EXPECT_NO_THROW(VitalParams{}.Validate());
}

VitalRawSample At(double x, double y, double tx, double ty, int index) {
  VitalRawSample s;
  s.x_m = x;
  s.y_m = y;
  s.target_x_m = tx;
  s.target_y_m = ty;
  s.target_index = index;
  return s;
}

TEST(VitalSignalDifferentiator, DistanceRateAndTargetSwitchWithoutSpike) {
  const VitalSignalDifferentiator d{Raw()};
  VitalSignalHistory h;
  const double T = 0.02;
  // Driving north at 0.25 m/s toward (10, 0): ḋ = −0.25.
  VitalInputs v = d.Update(h, 0.0, At(0.0, 0.0, 10.0, 0.0, 0));
  EXPECT_EQ(v.distance_rate_m_s, 0.0);  // first sample: no previous one
  v = d.Update(h, T, At(0.005, 0.0, 10.0, 0.0, 0));
  EXPECT_NEAR(v.distance_rate_m_s, -0.25, kVitalRoundTol);
  // Waypoint collected: the new target is (0.01, 5) to the east. The distance jumps from 9.99 m
  // to ~5 m; naive differencing would give −250 m/s. Against the new target from both positions:
  //   (|(0.01,0) − (0.01,5)| − |(0.005,0) − (0.01,5)|)/T.
  v = d.Update(h, 2 * T, At(0.01, 0.0, 0.01, 5.0, 1));
  const double expected = (5.0 - std::hypot(0.005, 5.0)) / T;
  EXPECT_NEAR(v.distance_rate_m_s, expected, kVitalRoundTol);
  EXPECT_LT(std::abs(v.distance_rate_m_s), 0.01);
}

TEST(VitalSignalDifferentiator, VoltageSignalReadings) {
  const double T = 0.02;
  auto rate = [&](VoltageSignal sig) {
    VitalParams p = Raw();
    p.voltage_signal = sig;
    const VitalSignalDifferentiator d(p);
    VitalSignalHistory h;
    VitalRawSample s;
    s.v_left_V = 6.0;
    s.v_right_V = 6.0;
    d.Update(h, 0.0, s);
    // Heading correction only: u_ψ goes 0 → 0.2 V (left +0.2, right −0.2), plus u_V +0.01 V.
    s.v_left_V = 6.21;
    s.v_right_V = 5.81;
    return d.Update(h, T, s).voltage_rate_V_s;
  };
  // Common mode = u_V: the differential heading part cancels exactly.
  EXPECT_NEAR(rate(VoltageSignal::kCommonMode), 0.01 / T, kVitalRoundTol);
  EXPECT_NEAR(rate(VoltageSignal::kLeft), 0.21 / T, kVitalRoundTol);
  EXPECT_NEAR(rate(VoltageSignal::kRight), -0.19 / T, kVitalRoundTol);
  EXPECT_NEAR(rate(VoltageSignal::kMaxAbsSide), 0.21 / T, kVitalRoundTol);
}

TEST(VitalSignalDifferentiator, HeadingRateFromGyroOrWrappedDifference) {
  const double T = 0.02;
  VitalRawSample a, b;
  a.heading_rad = M_PI - 0.001;
  b.heading_rad = -M_PI + 0.001;  // crossed ±π: a +0.002 rad change
  a.yaw_rate_rad_s = 0.3;
  b.yaw_rate_rad_s = 0.1;
  const VitalSignalDifferentiator gyro{Raw()};
  VitalSignalHistory hg, hd;
  EXPECT_EQ(gyro.Update(hg, 0.0, a).heading_rate_rad_s, 0.3);  // the gyro is used from sample 0
  EXPECT_EQ(gyro.Update(hg, T, b).heading_rate_rad_s, 0.1);
  VitalParams p = Raw();
  p.heading_rate_source = HeadingRateSource::kDifferencedHeading;
  const VitalSignalDifferentiator diff(p);
  EXPECT_EQ(diff.Update(hd, 0.0, a).heading_rate_rad_s, 0.0);
  EXPECT_NEAR(diff.Update(hd, T, b).heading_rate_rad_s, 0.002 / T, kVitalRoundTol);
}

TEST(VitalSignalDifferentiator, SmoothingIsBackwardEulerLowPass) {
  VitalParams p = Raw();
  p.accel_smoothing_s = 0.08;
  const double T = 0.02, tau = 0.08;
  const VitalSignalDifferentiator d(p);
  VitalSignalHistory h;
  VitalRawSample s;
  s.forward_accel_m_s2 = 0.0;
  d.Update(h, 0.0, s);
  s.forward_accel_m_s2 = 1.0;
  double y = 0.0;
  for (int k = 1; k <= 5; ++k) {
    y = (tau * y + T * 1.0) / (tau + T);  // s̃_k = (τ s̃_{k−1} + T s_k)/(τ + T)
    EXPECT_NEAR(d.Update(h, k * T, s).forward_accel_m_s2, y, kVitalRoundTol);
  }
  EXPECT_NEAR(y, 1.0 - std::pow(0.8, 5), kVitalRoundTol);  // τ/(τ+T) = 0.8 per step
}

TEST(VitalSignalDifferentiator, RejectsNonIncreasingTime) {
  const VitalSignalDifferentiator d{Raw()};
  VitalSignalHistory h;
  d.Update(h, 1.0, VitalRawSample{});
  EXPECT_THROW(d.Update(h, 1.0, VitalRawSample{}), std::invalid_argument);
  h = VitalSignalHistory{};
  EXPECT_NO_THROW(d.Update(h, 0.5, VitalRawSample{}));  // a fresh history has no previous sample
}

}  // namespace
}  // namespace roverhm
