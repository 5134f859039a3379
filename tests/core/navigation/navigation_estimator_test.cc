// NavigationEstimator: convergence, the stated noise attenuation, bias and offset responses,
// the raw pass-through and robust odometry.
#include "core/navigation/navigation_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/guidance/angles.h"

namespace roverhm {
namespace {

constexpr double kNavPeriod_s = 0.02;        // the default sample period
constexpr double kWheelR = 0.065;  // default wheel radius

NavigationParams Filtered() {
  NavigationParams p;
  p.mode = NavigationMode::kFiltered;
  return p;
}

Measurement Steady(double heading_rad, double speed_m_s) {
  Measurement m;
  m.heading_rad = heading_rad;
  m.speed_m_s = speed_m_s;
  m.wheel_speed_rad_s.fill(speed_m_s / kWheelR);
  return m;
}

TEST(NavigationEstimator, ConvergesFromAWrongStartAtTheCrossoverRate) {
  const NavigationParams p = Filtered();
  NavigationEstimator nav(p, kWheelR);
  nav.Reset(0.5, 0.0);
  const Measurement m = Steady(1.0, 0.25);
  // Noise-free, constant truth: the error decays as (1 − K)^k = exp(−ω_c t).
  const int n = static_cast<int>(5.0 / kNavPeriod_s);  // 5 s
  for (int k = 0; k < n; ++k) nav.Update(m, kNavPeriod_s);
  const double expected_heading_error = 0.5 * std::exp(-p.heading_bandwidth_rad_s * n * kNavPeriod_s);
  EXPECT_NEAR(1.0 - nav.estimate().heading_rad, expected_heading_error, 1e-12);
  EXPECT_NEAR(nav.estimate().speed_m_s, 0.25, 1e-9);  // ω_c = 5 rad/s: e^{−25} of 0.25
}

TEST(NavigationEstimator, AttenuatesWhiteNoiseByTheStatedFactor) {
  // Default sensors: heading 3.5e-3 rad, yaw rate 5e-3 rad/s, accel 0.02 m/s²,
  // encoders 0.01 rad/s. 200,000 samples; the error's correlation time is ~1/K ≈ 35 samples,
  // so ~5,700 independent samples: the std of a sample std is ~1 %, the bound 4 % is 4σ.
  const SensorParams s;
  const NavigationParams p = Filtered();
  NavigationEstimator nav(p, kWheelR);
  nav.Reset(0.3, 0.25);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  double sum2_psi = 0, sum2_v = 0, sum2_odo = 0;
  long count = 0;
  for (long k = 0; k < 200000; ++k) {
    Measurement m = Steady(0.3, 0.25);
    m.heading_rad += s.heading_noise_rad * n01(rng);
    m.yaw_rate_rad_s += s.yaw_rate_noise_rad_s * n01(rng);
    m.forward_accel_m_s2 += s.forward_accel_noise_m_s2 * n01(rng);
    for (double& w : m.wheel_speed_rad_s) w += s.wheel_speed_noise_rad_s * n01(rng);
    const NavigationEstimate& e = nav.Update(m, kNavPeriod_s);
    if (k < 1000) continue;  // start-up
    sum2_psi += std::pow(e.heading_rad - 0.3, 2);
    sum2_v += std::pow(e.speed_m_s - 0.25, 2);
    sum2_odo += std::pow(nav.OdometrySpeed(m) - 0.25, 2);
    ++count;
  }
  const double std_psi = std::sqrt(sum2_psi / count);
  const double predicted_psi = NavigationEstimator::StationaryErrorStd(
      NavigationEstimator::Gain(p.heading_bandwidth_rad_s, kNavPeriod_s), kNavPeriod_s, s.yaw_rate_noise_rad_s,
      s.heading_noise_rad);
  EXPECT_NEAR(std_psi / predicted_psi, 1.0, 0.04);
  // The stated attenuation of the default: heading noise 3.5e-3 rad → 5.9e-4 rad (≥ 5×).
  EXPECT_LT(predicted_psi, s.heading_noise_rad / 5.0);
  // Speed: the odometry median's own noise (not white-Gaussian: a median of six) is what the
  // filter smooths, so compare with the formula on the measured odometry std.
  const double std_odo = std::sqrt(sum2_odo / count);
  const double predicted_v = NavigationEstimator::StationaryErrorStd(
      NavigationEstimator::Gain(p.speed_bandwidth_rad_s, kNavPeriod_s), kNavPeriod_s, s.forward_accel_noise_m_s2,
      std_odo);
  EXPECT_NEAR(std::sqrt(sum2_v / count) / predicted_v, 1.0, 0.04);
  EXPECT_LT(predicted_v, s.speed_noise_m_s / 5.0);  // below the speed sensor's own 5e-3 m/s
}

TEST(NavigationEstimator, GyroBiasLeavesTheStatedHeadingError) {
  const NavigationParams p = Filtered();
  NavigationEstimator nav(p, kWheelR);
  nav.Reset(0.0, 0.0);
  const double bias = 0.01;  // rad/s
  Measurement m = Steady(0.0, 0.0);
  m.yaw_rate_rad_s = bias;
  for (int k = 0; k < 2000; ++k) nav.Update(m, kNavPeriod_s);
  const double K = NavigationEstimator::Gain(p.heading_bandwidth_rad_s, kNavPeriod_s);
  // Fixed point of e = (1 − K)(e + T b) (measured heading 0): e = b T (1 − K) / K.
  EXPECT_NEAR(nav.estimate().heading_rad, bias * kNavPeriod_s * (1 - K) / K, 1e-12);
}

TEST(NavigationEstimator, AHeadingOffsetPassesThroughAtSteadyState) {
  // A gyro-offset fault shifts the heading sensor: the estimate must follow it (the filter
  // does not hide the fault from the loop; the rover turns by the offset).
  NavigationEstimator nav(Filtered(), kWheelR);
  nav.Reset(0.2, 0.0);
  const double offset = DegToRad(10.0);
  for (int k = 0; k < 1000; ++k) nav.Update(Steady(0.2 + offset, 0.0), kNavPeriod_s);
  EXPECT_NEAR(nav.estimate().heading_rad, 0.2 + offset, 1e-9);
}

TEST(NavigationEstimator, HeadingWrapsAcrossPi) {
  NavigationEstimator nav(Filtered(), kWheelR);
  nav.Reset(M_PI - 0.01, 0.0);
  for (int k = 0; k < 2000; ++k) nav.Update(Steady(-M_PI + 0.01, 0.0), kNavPeriod_s);
  EXPECT_NEAR(WrapAngle(nav.estimate().heading_rad - (-M_PI + 0.01)), 0.0, 1e-9);
}

TEST(NavigationEstimator, RawModePassesTheSamplesThrough) {
  NavigationParams p;
  p.mode = NavigationMode::kRaw;
  NavigationEstimator nav(p, kWheelR);
  nav.Reset(0.0, 0.0);
  Measurement m = Steady(0.7, 0.3);
  m.yaw_rate_rad_s = 0.05;
  m.wheel_speed_rad_s.fill(1.0);  // odometry disagrees: raw mode must not use it
  const NavigationEstimate& e = nav.Update(m, kNavPeriod_s);
  EXPECT_EQ(e.heading_rad, 0.7);
  EXPECT_EQ(e.speed_m_s, 0.3);
  EXPECT_EQ(e.yaw_rate_rad_s, 0.05);
}

TEST(NavigationEstimator, OdometryIgnoresOneLockedWheel) {
  NavigationEstimator nav(Filtered(), kWheelR);
  Measurement m = Steady(0.0, 0.25);
  m.wheel_speed_rad_s[0] = 0.0;  // failed motor: its encoder reads zero
  EXPECT_NEAR(nav.OdometrySpeed(m), 0.25, 1e-12);
}

TEST(NavigationEstimator, InvalidParametersNameTheField) {
  NavigationParams p;
  p.heading_bandwidth_rad_s = 0.0;
  try {
    p.Validate();
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("navigation.heading_bandwidth_rad_s"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseNavigationMode("kalman", "navigation.mode"), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
