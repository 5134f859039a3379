// Observer identification recovers a known model error: the observer's model is given wrong
// factors (mass × 0.8, motor R × 1.25), the real rover's telemetry is logged by a mission, and
// the fit must bring the observer's mismatch back to 1.
#include <cmath>

#include <gtest/gtest.h>

#include "calibration/observer_identification.h"
#include "mission/mission_runner.h"

namespace roverhm {
namespace {

RunConfig WrongObserver() {
  RunConfig c;
  c.mission.duration_s = 8.0;  // the start-up turn and acceleration, then cruise
  c.mismatch.mass_scale = 0.8;
  c.mismatch.motor_resistance_scale = 1.25;
  return c;
}

TEST(ObserverIdentification, RecoversAKnownModelErrorFromTelemetry) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "~60 mission simulations (16 s in Release): whole-mission tests are not run under ASan";
#endif
  const RunConfig c = WrongObserver();
  const RunResult run = RunMission(c);
  ASSERT_TRUE(run.ok()) << run.BriefReport();
  const DriveLog log = DriveLogFromSeries(run.series, c.sample_period_s);
  ObserverIdentificationOptions o;
  o.fit_torque = o.fit_friction = false;  // two factors: mass (acceleration) and R (cruise)
  o.speed_noise_m_s = c.sensors.speed_noise_m_s;
  o.yaw_rate_noise_rad_s = c.sensors.yaw_rate_noise_rad_s;
  const ObserverIdentification id = IdentifyObserver(log, c, o);
  EXPECT_TRUE(id.summary.usable) << id.summary.BriefReport();
  // True factors 1/0.8 = 1.25 and 1/1.25 = 0.8, i.e. a corrected mismatch of 1. Tolerance 5 %:
  // the sensor noise (0.005 m/s over 400 samples) alone allows ~1 %, the measured speed is a
  // noisy estimate of the surge speed u (lateral slip on the turn), and mass is seen only in
  // the first second of acceleration.
  EXPECT_NEAR(id.mismatch.mass_scale, 1.0, 0.05);
  EXPECT_NEAR(id.mismatch.motor_resistance_scale, 1.0, 0.05);
  EXPECT_DOUBLE_EQ(id.mismatch.motor_torque_scale, 1.0);  // not fitted
  EXPECT_LT(id.rms_speed_after_m_s, id.rms_speed_before_m_s);
  EXPECT_EQ(id.factors.size(), 4u);
  EXPECT_TRUE(id.factors[0].fitted);
  EXPECT_FALSE(id.factors[2].fitted);
}

TEST(ObserverIdentification, MalformedLogsAndOptionsAreRejected) {
  DriveLog log;
  EXPECT_THROW(log.Validate(), std::invalid_argument);
  log.t_s = {0, 0.02, 0.05};
  log.v_left_V = log.v_right_V = log.speed_m_s = log.yaw_rate_rad_s = {0, 0, 0};
  EXPECT_THROW(log.Validate(), std::invalid_argument);  // off the 20 ms grid
  log.t_s = {0, 0.02, 0.04};
  log.speed_m_s = {0, NAN, 0};
  EXPECT_THROW(log.Validate(), std::invalid_argument);
  ObserverIdentificationOptions o;
  o.fit_mass = o.fit_resistance = o.fit_torque = o.fit_friction = false;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o.fit_mass = true;
  o.scale_lower = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  TimeSeries s;
  s.AddColumn("t", "s");
  EXPECT_THROW(DriveLogFromSeries(s, 0.02), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
