// Observer identification recovers a known model error: the observer's model is given wrong
// factors (mass × 0.8, motor R × 1.25), the real rover's telemetry is logged by a mission, and
// the fit must bring the observer's mismatch back to 1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calibration/observer_identification.h"
#include "mission/mission_runner.h"

namespace roverhm {
namespace {

TelemetryLogOptions GridOf(const RunConfig& c) {
  TelemetryLogOptions o;
  o.nominal_period_s = c.sample_period_s;
  return o;
}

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
  const DriveLog log = DriveLogFromSeries(run.series, {}, GridOf(c), 0.0, "run");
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
  EXPECT_THROW(DriveLogFromSeries(s, {}, TelemetryLogOptions{}, 0.0, "log.csv"), std::invalid_argument);
}

// A drive log of n rows at 20 ms: t, v_left, v_right, speed_meas (unit `speed_unit`),
// yaw_rate_meas; rows listed in `drop` are left out, `jitter_s[r]` is added to row r's time.
TimeSeries DriveSeries(int n, const std::string& speed_unit = "m/s", std::vector<int> drop = {},
                       std::vector<double> jitter_s = {}) {
  TimeSeries s;
  for (Signal c : kDriveLogSignals) s.AddColumn(ColumnName(c), c == Signal::kSpeedMeasured ? speed_unit : Spec(c).unit);
  for (int r = 0; r < n; ++r) {
    if (std::find(drop.begin(), drop.end(), r) != drop.end()) continue;
    double* p = s.AppendRow();
    p[0] = 0.02 * r + (static_cast<size_t>(r) < jitter_s.size() ? jitter_s[static_cast<size_t>(r)] : 0.0);
    p[1] = p[2] = 3.0;
    p[3] = 0.01 * r;  // speed in speed_unit
    p[4] = 0.0;
  }
  return s;
}

TEST(ObserverIdentification, LogsArePutOnTheMonitorsGrid) {
  // ±10 % jitter and two dropped rows: 40 samples on the grid, the dropped ones held and not
  // measured (no residual), the values those of the row snapped to each instant.
  std::vector<double> jitter(40);
  for (size_t r = 1; r < jitter.size(); ++r) jitter[r] = (r % 2 ? 1 : -1) * 0.002;
  const DriveLog log = DriveLogFromSeries(DriveSeries(40, "m/s", {7, 20}, jitter), {}, TelemetryLogOptions{}, 0.0, "j.csv");
  ASSERT_EQ(log.t_s.size(), 40u);
  EXPECT_DOUBLE_EQ(log.sample_period_s, 0.02);
  EXPECT_DOUBLE_EQ(log.t_s[39], 39 * 0.02);
  EXPECT_FALSE(log.Measured(7));
  EXPECT_FALSE(log.Measured(20));
  EXPECT_TRUE(log.Measured(8));
  EXPECT_DOUBLE_EQ(log.speed_m_s[7], log.speed_m_s[6]);  // held
  EXPECT_DOUBLE_EQ(log.speed_m_s[8], 0.08);
  // A km/h column is read as km/h (value_SI = value / 3.6), as `monitor` reads it.
  const DriveLog kmh = DriveLogFromSeries(DriveSeries(10, "km/h"), {}, TelemetryLogOptions{}, 0.0, "k.csv");
  EXPECT_NEAR(kmh.speed_m_s[9], 0.09 / 3.6, 1e-15);
  // A gap (here 0.2 s, longer than log.gap_s = 0.1 s) is refused, naming where it is.
  std::vector<int> gap;
  for (int r = 10; r < 20; ++r) gap.push_back(r);
  try {
    DriveLogFromSeries(DriveSeries(40, "m/s", gap), {}, TelemetryLogOptions{}, 0.0, "g.csv");
    ADD_FAILURE() << "a gap was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("g.csv: row 11, column 't': a gap of 0.22 s"), std::string::npos) << e.what();
  }
}

// The length off-by-one of the hybrid driver's last sample: t_0 + (n − 1)·T computed in
// floating point (0.7000000000000001 for n = 36) lies above the last logged time read from a
// CSV (0.7), so a simulation that ended at the last logged time missed the last sample
// ("35 of 36 samples"). Logs of 40, 50, 59, 60 and 61 s met it the same way.
TEST(ObserverIdentification, EveryLogLengthIsSimulatedToItsLastSample) {
  const RunConfig c;
  DriveLog log;
  for (int k = 0; k < 36; ++k) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", 0.02 * k);  // as timeseries.csv writes it
    log.t_s.push_back(std::stod(text));
    log.v_left_V.push_back(3.0);
    log.v_right_V.push_back(3.0);
    log.speed_m_s.push_back(0.1);
    log.yaw_rate_rad_s.push_back(0.0);
  }
  ASSERT_GT(35 * 0.02, log.t_s.back());  // the case of the comment
  ObserverIdentificationOptions o;
  o.fit_resistance = o.fit_torque = o.fit_friction = false;
  o.max_iterations = 1;
  ObserverIdentification id;
  ASSERT_NO_THROW(id = IdentifyObserver(log, c, o));
  EXPECT_EQ(id.samples, 36);
  EXPECT_GT(id.simulations, 0);
}

TEST(ObserverIdentification, AStandstillLogIsNotIdentified) {
  const RunConfig c;
  DriveLog log = DriveLogFromSeries(DriveSeries(50), {}, TelemetryLogOptions{}, 0.0, "s.csv");
  for (double& v : log.speed_m_s) v = 0.001;  // below kStandstillSpeed_m_s
  const ObserverIdentification id = IdentifyObserver(log, c);
  EXPECT_FALSE(id.identified);
  EXPECT_NE(id.verdict.find("standstill"), std::string::npos) << id.verdict;
  EXPECT_EQ(id.simulations, 0);  // refused before any simulation
}

}  // namespace
}  // namespace roverhm
