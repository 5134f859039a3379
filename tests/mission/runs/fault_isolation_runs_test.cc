// Fault isolation on whole missions (issue 11, "Tests"): every wheel fault on every wheel
// produces its signature and is isolated, and both gyro faults are isolated as such, in short
// runs of the straight mission (onset 3 s, 6 s of fault) with the default monitor — the
// coupled rover + observer + monitor integrated by CVODE, scored by RunMission as summary.json
// is (RunResult::isolation, RunResult::detection).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "core/plant/rover_state.h"
#include "mission/mission_runner.h"
#include "tests/mission/runs/shared_terrain.h"

namespace roverhm {
namespace {

constexpr double kOnset_s = 3.0;
constexpr double kFaultDuration_s = 6.0;
// Detection requirement of the targets: a failed motor or a gyro offset within 1 s;
// a degraded motor within 5 s.
constexpr double kFastDelay_s = 1.0;
constexpr double kSlowDelay_s = 5.0;

using runs_test::SharedTerrain;
RunResult RunFault(const FaultSpec& f) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kStraight);
  c.mission.duration_s = kOnset_s + kFaultDuration_s;
  c.faults = {f};
  RunOptions o;
  o.terrain = SharedTerrain();
  return RunMission(c, o);
}

struct WheelCase {
  FaultType type;
  int wheel;
};

std::string CaseName(const ::testing::TestParamInfo<WheelCase>& p) {
  std::string s = std::string(ToString(p.param.type)) + "_" + WheelName(p.param.wheel);
  for (char& ch : s)
    if (ch == '-') ch = '_';
  return s;
}

class WheelFaultIsolation : public ::testing::TestWithParam<WheelCase> {};

TEST_P(WheelFaultIsolation, DetectedAndIsolatedOnItsWheel) {
  const WheelCase w = GetParam();
  FaultSpec f;
  f.type = w.type;
  f.onset_s = kOnset_s;
  f.wheel = static_cast<Wheel>(w.wheel);
  f.magnitude = w.type == FaultType::kMotorDegradation ? 0.7 : 0.0;  // 70 % of the torque lost
  const RunResult r = RunFault(f);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const DetectionResult& any = r.detection.any.adaptive;
  EXPECT_FALSE(any.false_alarm) << "alarm before the onset at " << any.first_alarm_s;
  ASSERT_TRUE(any.detected) << "no alarm after the onset";
  EXPECT_LE(any.detection_delay_s, w.type == FaultType::kMotorFailure ? kFastDelay_s : kSlowDelay_s);
  // The signature: the faulty wheel's own per-wheel channel alarms (wheel speed for a stopped
  // wheel, motor current for a weakened motor).
  const ResidualFamily own =
      w.type == FaultType::kMotorFailure ? ResidualFamily::kWheelSpeed : ResidualFamily::kMotorCurrent;
  EXPECT_TRUE(r.detection.channel[ChannelIndex(own, w.wheel)].adaptive.detected)
      << ChannelName(ChannelIndex(own, w.wheel)) << " did not alarm";
  EXPECT_EQ(r.isolation.Final().fault, ToString(w.type));
  EXPECT_EQ(r.isolation.Final().wheel, w.wheel) << "isolated on "
                                        << (r.isolation.Final().wheel >= 0 ? WheelName(r.isolation.Final().wheel) : "no wheel");
  EXPECT_EQ(r.isolation.Final().side, w.wheel / 3);
  EXPECT_GE(r.isolation.Final().time_s, kOnset_s);
  const IsolationScore s = ScoreIsolation(r.isolation.Final(), ToString(w.type), w.wheel, any.alarms);
  EXPECT_TRUE(s.fault && s.wheel && s.side);
}

std::vector<WheelCase> AllWheelCases() {
  std::vector<WheelCase> v;
  for (FaultType t : {FaultType::kMotorFailure, FaultType::kMotorDegradation})
    for (int w = 0; w < kWheelCount; ++w) v.push_back({t, w});
  return v;
}

INSTANTIATE_TEST_SUITE_P(EveryWheel, WheelFaultIsolation, ::testing::ValuesIn(AllWheelCases()), CaseName);

TEST(GyroFaultIsolation, OffsetAndDriftAreIsolatedWithoutAWheel) {
  FaultSpec offset;
  offset.type = FaultType::kGyroOffset;
  offset.onset_s = kOnset_s;
  offset.magnitude = DegToRad(10.0);
  FaultSpec drift = offset;
  drift.type = FaultType::kGyroDrift;
  // 2°/s: at the calibrated defaults (c_ψ = 1.45° times the map's terrain factor) a 1°/s drift
  // on this mission is not detected within the window; how often the range 0.5–1°/s is, is the
  // evaluation's measurement (results/montecarlo), not this test's. This test is about the class.
  drift.magnitude = DegToRad(2.0);
  for (const FaultSpec& f : {offset, drift}) {
    SCOPED_TRACE(ToString(f.type));
    const RunResult r = RunFault(f);
    ASSERT_TRUE(r.ok()) << r.BriefReport();
    const DetectionResult& h = r.heading().adaptive;
    EXPECT_FALSE(r.detection.any.adaptive.false_alarm) << r.detection.any.adaptive.first_alarm_s;
    ASSERT_TRUE(h.detected);
    if (f.type == FaultType::kGyroOffset) {
      EXPECT_LE(h.detection_delay_s, kFastDelay_s);
    }
    EXPECT_EQ(r.isolation.Final().fault, ToString(f.type));
    EXPECT_EQ(r.isolation.Final().wheel, -1);
    EXPECT_EQ(r.isolation.Final().side, -1);
    EXPECT_NEAR(r.isolation.Final().time_s, h.first_alarm_s, 1e-12);  // the heading residual decided
    EXPECT_TRUE(ScoreIsolation(r.isolation.Final(), ToString(f.type), -1, r.detection.any.adaptive.alarms).fault);
  }
}

}  // namespace
}  // namespace roverhm
