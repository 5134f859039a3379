// The controller derived from the rover (DefaultControllerParams): the tuned gains exactly at the
// rover they were tuned for, scaled by the loops' authority b_v, b_psi elsewhere, the speed
// feed-forward Ke / r and the voltage limits at the supply. Hand values in the comments.
#include "core/sim/rover_agent.h"

#include <gtest/gtest.h>

namespace roverhm {
namespace {

// Hand values below are computed in decimal with ~10 significant digits; 1e-9 relative covers
// that rounding and nothing else.
constexpr double kHandRelTol = 1e-9;

TEST(DefaultControllerParams, AtTheTunedRoverTheGainsAreTheTunedConstantsExactly) {
  // The scales are x / x of the same computation: exactly 1, so the default rover's controller
  // is the one the tuning chose, bit for bit (roverhm run output unchanged).
  const RoverControllerParams c = DefaultControllerParams(DefaultRoverParameters());
  EXPECT_EQ(c.speed.kp, 8.0);
  EXPECT_EQ(c.speed.ki, 16.0);
  EXPECT_EQ(c.speed.kd, 0.0);
  EXPECT_EQ(c.heading.kp, 6.0);
  EXPECT_EQ(c.heading.ki, 0.6);
  EXPECT_EQ(c.heading.kd, 0.8);
  EXPECT_EQ(c.speed_feedforward_V_per_m_s, 0.55 / 0.065);
  EXPECT_EQ(c.supply_voltage_V, 12.0);
  EXPECT_EQ(c.speed.output_max, 12.0);
  EXPECT_EQ(c.heading.output_min, -12.0);
  // The glasgow-motor preset tuned at itself: the same gains (its controller before scaling).
  RoverParameters g = DefaultRoverParameters();
  g.motor = GlasgowMotorPreset();
  const RoverControllerParams cg = DefaultControllerParams(g, g);
  EXPECT_EQ(cg.speed.kp, 8.0);
  EXPECT_EQ(cg.heading.kd, 0.8);
  EXPECT_EQ(cg.speed_feedforward_V_per_m_s, 0.35 / 0.065);
}

TEST(DefaultControllerParams, AuthoritiesAtTheDefaultRoverMatchTheHandComputation) {
  // b_v = n eta0 Kt / (R r m_eff), m_eff = m + n J / r^2:
  //   eta0 Kt = 0.673 x 0.55 = 0.37015; m_eff = 11.5 + 6 x 0.003 / 0.065^2 = 15.76035503;
  //   b_v = 6 x 0.37015 / (2.2 x 0.065 x 15.76035503) = 0.9854327013 m/s^2 per V.
  // b_psi = n eta0 Kt (T/2) / (R r Iz_eff), Iz_eff = Iz + n J (T/2)^2 / r^2:
  //   Iz_eff = 0.6 + 6 x 0.003 x 0.21^2 / 0.065^2 = 0.7878816568;
  //   b_psi = 6 x 0.37015 x 0.21 / (2.2 x 0.065 x 0.7878816568) = 4.139532264 rad/s^2 per V.
  const RoverParameters p = DefaultRoverParameters();
  EXPECT_NEAR(SpeedLoopAuthority_m_s2_per_V(p), 0.9854327013, 0.9854327013 * kHandRelTol);
  EXPECT_NEAR(HeadingLoopAuthority_rad_s2_per_V(p), 4.139532264, 4.139532264 * kHandRelTol);
}

TEST(DefaultControllerParams, EachParameterScalesTheGainsAsItsAuthority) {
  const RoverParameters tuned = DefaultRoverParameters();
  {
    // Twice the resistance halves both authorities (R is a plain factor of b_v and b_psi):
    // every gain doubles: speed 16, 32, heading 12, 1.2, 1.6; feed-forward unchanged.
    RoverParameters p = tuned;
    p.motor.resistance_ohm = 4.4;
    const RoverControllerParams c = DefaultControllerParams(p);
    EXPECT_NEAR(c.speed.kp, 16.0, 16.0 * kHandRelTol);
    EXPECT_NEAR(c.speed.ki, 32.0, 32.0 * kHandRelTol);
    EXPECT_NEAR(c.heading.kp, 12.0, 12.0 * kHandRelTol);
    EXPECT_NEAR(c.heading.ki, 1.2, 1.2 * kHandRelTol);
    EXPECT_NEAR(c.heading.kd, 1.6, 1.6 * kHandRelTol);
    EXPECT_EQ(c.speed_feedforward_V_per_m_s, 0.55 / 0.065);
  }
  {
    // Twice the mass with its derived inertia (Iz = 1.2): speed scale = m_eff(23) / m_eff(11.5)
    // = (23 + 4.260355030) / 15.76035503 = 1.729678994 -> kp = 13.83743195;
    // heading scale = Iz_eff(1.2) / Iz_eff(0.6) = 1.387881657 / 0.7878816568 = 1.761535689
    // -> kp = 10.56921413.
    RoverParameters p = tuned;
    p.body.mass_kg = 23.0;
    p.DeriveAll();
    const RoverControllerParams c = DefaultControllerParams(p);
    EXPECT_NEAR(c.speed.kp, 13.83743195, 13.83743195 * kHandRelTol);
    EXPECT_NEAR(c.heading.kp, 10.56921413, 10.56921413 * kHandRelTol);
  }
  {
    // A wider track: T = 0.5. heading scale = b_psi(0.42) / b_psi(0.5)
    //   b_psi(0.5) = 6 x 0.37015 x 0.25 / (2.2 x 0.065 x (0.6 + 6 x 0.003 x 0.0625 / 0.004225))
    //              = 0.555225 / (0.143 x 0.8662721893) = 4.482069672 -> scale 0.9235760634,
    //   heading kp = 5.541456381; the speed loop does not see the track.
    RoverParameters p = tuned;
    p.geometry.track_m = 0.5;
    p.DeriveAll();
    const RoverControllerParams c = DefaultControllerParams(p);
    EXPECT_NEAR(c.heading.kp, 5.541456381, 5.541456381 * kHandRelTol);
    EXPECT_EQ(c.speed.kp, 8.0);
  }
  {
    // The feed-forward is Ke / r: Ke = 50 x 0.012 = 0.6 V s/rad at r = 0.08 m -> 7.5 V/(m/s).
    // The supply sets the limits: 24 V -> +-24 V.
    RoverParameters p = tuned;
    p.motor.shaft_back_emf_constant_Vs_per_rad = 0.012;
    p.geometry.wheel_radius_m = 0.08;
    p.motor.supply_voltage_V = 24.0;
    p.DeriveAll();
    const RoverControllerParams c = DefaultControllerParams(p);
    EXPECT_NEAR(c.speed_feedforward_V_per_m_s, 7.5, 7.5 * kHandRelTol);
    EXPECT_EQ(c.supply_voltage_V, 24.0);
    EXPECT_EQ(c.speed.output_min, -24.0);
    EXPECT_EQ(c.heading.output_max, 24.0);
  }
}

}  // namespace
}  // namespace roverhm
