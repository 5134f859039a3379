// Guidance, control, sensors, faults and random streams: discrete components, tested in
// isolation with hand-computed values.
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "core/control/pid.h"
#include "core/control/rover_controller.h"
#include "core/faults/fault.h"
#include "core/guidance/angles.h"
#include "core/guidance/los_guidance.h"
#include "core/random/random_stream.h"
#include "core/sensors/sensor_model.h"

namespace roverhm {
namespace {

TEST(Angles, WrapIsHalfOpenAtMinusPi) {
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(WrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * M_PI, 1e-15);
}

TEST(LosGuidance, DirectModePointsAtTargetAndCollectsInsideRadius) {
  LosGuidanceParams p;
  p.acceptance_radius_m = 0.3;
  LosGuidance g(p, {{10, 0}, {10, 10}}, {0, 0});
  GuidanceOutput o = g.Update(0, 0);
  EXPECT_EQ(o.target_index, 0);
  EXPECT_NEAR(o.heading_ref_rad, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(o.distance_to_target_m, 10.0);
  o = g.Update(9.8, 0.0);  // 0.2 m from the first waypoint: collected
  EXPECT_EQ(o.target_index, 1);
  EXPECT_NEAR(o.heading_ref_rad, std::atan2(10.0, 0.2), 1e-12);  // NED: east is +pi/2
  o = g.Update(10.0, 9.75);
  EXPECT_TRUE(o.complete);
  EXPECT_EQ(o.speed_ref_m_s, 0.0);
}

TEST(LosGuidance, FollowerTakesTheLeadersWaypointAndCollectsNothingOnItsOwn) {
  LosGuidanceParams p;
  p.acceptance_radius_m = 0.3;
  LosGuidance g(p, {{10, 0}, {10, 10}}, {0, 0});
  GuidanceOutput o = g.Update(9.9, 0.0, 0);  // inside the radius, but the leader has not collected
  EXPECT_EQ(o.target_index, 0);
  EXPECT_NEAR(o.heading_ref_rad, 0.0, 1e-12);
  o = g.Update(9.0, 0.0, 1);  // the leader collected: so does the follower, wherever it is
  EXPECT_EQ(o.target_index, 1);
  o = g.Update(9.0, 0.0, 5);  // an index past the end completes the mission
  EXPECT_TRUE(o.complete);
}

TEST(LosGuidance, LookaheadSteersBackToTheLeg) {
  LosGuidanceParams p;
  p.mode = LosMode::kLookahead;
  p.lookahead_m = 2.0;
  LosGuidance g(p, {{10, 0}}, {0, 0});
  // 1 m east of a northbound leg: steer west, atan(1/2) below the path angle.
  EXPECT_NEAR(g.Update(5, 1).heading_ref_rad, -std::atan2(1.0, 2.0), 1e-12);
}

TEST(LosGuidance, RejectsBadParameters) {
  LosGuidanceParams p;
  p.acceptance_radius_m = 0;
  try {
    LosGuidance g(p, {{1, 1}}, {0, 0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("guidance.acceptance_radius_m"), std::string::npos);
  }
  EXPECT_THROW(LosGuidance(LosGuidanceParams{}, {}, {0, 0}), std::invalid_argument);
}

TEST(Pid, ProportionalIntegralDerivativeByHand) {
  PidParams p;
  p.kp = 2;
  p.ki = 0.5;
  p.kd = 0.1;
  Pid pid(p);
  const double T = 0.1;
  // k=0: I = 0.1*1 = 0.1, D = 0 (no kick) -> u = 2 + 0.05 = 2.05
  EXPECT_DOUBLE_EQ(pid.Update(1.0, T), 2.0 + 0.5 * 0.1);
  // k=1: e = 0.5, I = 0.15, D = (0.5 - 1)/0.1 = -5 -> u = 1 + 0.075 - 0.5
  EXPECT_NEAR(pid.Update(0.5, T), 1.0 + 0.075 - 0.5, 1e-14);
}

TEST(Pid, DerivativeOnAMeasuredRateEqualsTheDifferenceWhenTheRateIsExact) {
  // e_k = 0.3 k T: the exact rate 0.3 gives the same filtered derivative, hence the same
  // output, as differencing (after the first sample, where differencing has no history).
  PidParams p;
  p.kp = 2.0;
  p.ki = 0.5;
  p.kd = 0.7;
  p.derivative_filter_s = 0.1;
  Pid by_difference(p), by_rate(p);
  const double T = 0.02;
  by_difference.Update(0.0, T);
  by_rate.Update(0.0, 0.3, T);
  for (int k = 1; k < 50; ++k) {
    const double e = 0.3 * k * T;
    const double u_diff = by_difference.Update(e, T);
    const double u_rate = by_rate.Update(e, 0.3, T);
    if (k > 30) {
      EXPECT_NEAR(u_rate, u_diff, 1e-12 + 0.7 * 0.3 * std::exp(-k * T / 0.12));
    }
  }
  // A noisy error with a quiet rate: the rate form ignores the noise in the D term.
  Pid noisy(p);
  noisy.Update(0.0, 0.0, T);
  const double u = noisy.Update(0.01, 0.0, T);  // a 0.01 jump in e, rate 0
  EXPECT_NEAR(u, p.kp * 0.01 + p.ki * T * 0.01, 1e-15);
}

TEST(Pid, ConditionalIntegrationStopsWindup) {
  PidParams p;
  p.kp = 1;
  p.ki = 10;
  p.output_min = -1;
  p.output_max = 1;
  Pid pid(p);
  for (int k = 0; k < 1000; ++k) EXPECT_LE(pid.Update(5.0, 0.01), 1.0);
  // The integral stopped growing once saturated: ki * I stays near the limit, not ~500.
  EXPECT_LT(p.ki * pid.integral(), 1.0 + 1e-9);
  // And it unwinds at once when the error reverses.
  EXPECT_LT(pid.Update(-0.5, 0.01), 1.0);
}

TEST(RoverController, MixesAndSaturatesVoltages) {
  RoverControllerParams p;
  p.heading.kp = 10;
  p.speed.kp = 100;
  p.heading_prefilter_wn_rad_s = 0;  // raw reference
  p.supply_voltage_V = 12;
  RoverController c(p);
  c.Reset(0.0);
  GuidanceOutput g;
  g.heading_ref_rad = 0.1;  // target to the right (east of north)
  g.speed_ref_m_s = 0.25;
  ControlOutput o = c.Update(g, 0.0, 0.25, 0.02);
  EXPECT_DOUBLE_EQ(o.u_heading_V, 1.0);
  EXPECT_DOUBLE_EQ(o.v_left_V, 1.0);   // left faster turns clockwise (right)
  EXPECT_DOUBLE_EQ(o.v_right_V, -1.0);
  g.speed_ref_m_s = 1.0;               // 75 V demanded -> saturated
  o = c.Update(g, 0.0, 0.25, 0.02);
  EXPECT_DOUBLE_EQ(o.v_left_V, 12.0);
  EXPECT_DOUBLE_EQ(o.v_right_V, 12.0);
}

TEST(RoverController, PrefilterIsCriticallyDampedStepResponse) {
  RoverControllerParams p;
  p.heading_prefilter_wn_rad_s = 2.9;
  RoverController c(p);
  c.Reset(0.0);
  GuidanceOutput g;
  g.heading_ref_rad = 0.5;
  g.speed_ref_m_s = 0.25;
  const double T = 0.02, wn = 2.9;
  for (int k = 1; k <= 100; ++k) {
    const ControlOutput o = c.Update(g, 0.0, 0.25, T);
    const double t = k * T;
    // ψ_f(t) = r (1 − (1 + ω t) e^{−ω t}); exact discretisation -> round-off only.
    EXPECT_NEAR(o.heading_cmd_filtered_rad, 0.5 * (1 - (1 + wn * t) * std::exp(-wn * t)), 1e-12);
  }
}

TEST(RandomStream, DeterministicIndependentAndNormal) {
  RandomStream a(42, 7, "sensor:heading"), b(42, 7, "sensor:heading"), c(42, 8, "sensor:heading"),
      d(42, 7, "sensor:speed");
  EXPECT_EQ(a.Normal(123), b.Normal(123));
  EXPECT_NE(a.Normal(123), c.Normal(123));
  EXPECT_NE(a.Normal(123), d.Normal(123));
  // Moments over 200k draws: mean within 5 standard errors (5/sqrt(2e5) = 0.011).
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = a.Normal(k / 2, k % 2);
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.011);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);  // var of the sample variance ~ 2/n -> 5 sigma = 0.016
}

TEST(SensorModel, IdealSensorsAreExactAndNoiseIsSeeded) {
  TrueSignals s;
  s.heading_rad = 0.3;
  s.speed_m_s = 0.25;
  SensorModel ideal(SensorParams::Ideal(), 1, 0);
  EXPECT_EQ(ideal.Sample(5, 0.1, s).heading_rad, 0.3);
  SensorModel noisy(SensorParams{}, 1, 0), same(SensorParams{}, 1, 0), other(SensorParams{}, 2, 0);
  EXPECT_EQ(noisy.Sample(5, 0.1, s).heading_rad, same.Sample(5, 0.1, s).heading_rad);
  EXPECT_NE(noisy.Sample(5, 0.1, s).heading_rad, other.Sample(5, 0.1, s).heading_rad);
  SensorParams bad;
  bad.speed_noise_m_s = -1;
  EXPECT_THROW(SensorModel(bad, 1, 0), std::invalid_argument);
}

TEST(Faults, GyroOffsetIsAStepAndDriftARamp) {
  std::vector<FaultSpec> f(1);
  f[0].type = FaultType::kGyroOffset;
  f[0].onset_s = 5.0;
  f[0].magnitude = DegToRad(10);
  Measurement m;
  m.heading_rad = 0.1;
  ApplySensorFaults(f, 4.99, m);
  EXPECT_EQ(m.heading_rad, 0.1);
  ApplySensorFaults(f, 5.0, m);
  EXPECT_NEAR(m.heading_rad, 0.1 + DegToRad(10), 1e-15);
  f[0].type = FaultType::kGyroDrift;
  f[0].magnitude = 0.01;
  Measurement m2;
  ApplySensorFaults(f, 7.0, m2);
  EXPECT_NEAR(m2.heading_rad, 0.02, 1e-15);
}

TEST(Faults, ParseAndValidateNameTheField) {
  EXPECT_EQ(ParseFaultType("motor-failure", "--fault"), FaultType::kMotorFailure);
  try {
    ParseFaultType("gyro", "--fault");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro-offset|gyro-drift"), std::string::npos);
  }
  FaultSpec f;
  f.type = FaultType::kMotorDegradation;
  f.magnitude = 1.5;
  try {
    f.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fault.magnitude"), std::string::npos);
  }
}

}  // namespace
}  // namespace roverhm
