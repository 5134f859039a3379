// The paper-figure preset reproduces the behaviour before issue 11 (label simulation):
// the run configuration's `preset: paper` (the paper's monitor with `navigation.mode: raw` and
// `observer.follow_waypoints: false`), read through the YAML, gives the old heading/velocity thresholds (HPF fed the
// residual, κ = 1, c = 2° / 0.02 m/s), no actuator channels, the old 6-state monitor layout;
// and the old runs' alarms: `roverhm run --scenario straight --fault motor-failure` (onset 5 s,
// front-left, the full mission) raised no heading or velocity alarm at all, while the paper's
// case B (10° gyro offset at 5 s) alarms on heading within 1 s.
#include <string>

#include <gtest/gtest.h>

#include "core/config/yaml_reader.h"
#include "core/guidance/angles.h"
#include "core/monitor/health_monitor.h"
#include "mission/mission_runner.h"
#include "mission/run_config.h"

namespace roverhm {
namespace {

constexpr const char* kPaperYaml = "preset: paper\n";

RunConfig PaperConfig() {
  YamlMap root = YamlMap::LoadString(kPaperYaml, "paper.yaml");
  RunConfig c;
  ReadRunConfig(root, c);
  return c;
}

TEST(PaperPreset, YamlSelectsTheOldMonitor) {
  const RunConfig c = PaperConfig();
  EXPECT_EQ(c.navigation.mode, NavigationMode::kRaw);
  EXPECT_FALSE(c.observer_follows_waypoints);
  const HealthMonitorParams& p = c.monitor;
  EXPECT_EQ(c.preset, "paper");
  EXPECT_TRUE(p == MonitorPreset("paper"));
  EXPECT_FALSE(p.actuator_residuals);
  EXPECT_EQ(p.ChannelsUsed(), kPaperChannelCount);
  const ThresholdParams& h = p.heading_threshold;
  EXPECT_EQ(h.input, ThresholdInput::kResidual);
  EXPECT_EQ(h.kappa, 1.0);
  EXPECT_NEAR(h.c, DegToRad(2.0), 1e-15);
  EXPECT_TRUE(h.unwrap_angle);
  const ThresholdParams& v = p.velocity_threshold;
  EXPECT_EQ(v.input, ThresholdInput::kResidual);
  EXPECT_EQ(v.kappa, 1.0);
  EXPECT_EQ(v.c, 0.02);
  for (const ThresholdParams* t : {&h, &v}) {
    EXPECT_EQ(t->demand_gain, 1.0);  // the paper's th_d = |HPF(U)|
    EXPECT_TRUE(t->hpf == FilterSpec::HighPass(1, 0.5));
    EXPECT_TRUE(t->lpf == FilterSpec::LowPass(1, 1.0));
  }
  EXPECT_EQ(p.heading_static.level, DegToRad(5.0));
  EXPECT_EQ(p.velocity_static.level, 0.05);
  EXPECT_TRUE(p.vitals == VitalParams::Paper());
  // The old layout: health filter 2 | heading HPF, LPF | velocity HPF, LPF.
  const HealthMonitor m(p);
  EXPECT_EQ(m.StateSize(), 2 + 2 * 2);
  EXPECT_EQ(m.StateNames(),
            (std::vector<std::string>{"health_filter.x1", "health_filter.x2", "heading_threshold.hpf.x1",
                                      "heading_threshold.lpf.x1", "velocity_threshold.hpf.x1",
                                      "velocity_threshold.lpf.x1"}));
  // And the default differs on every one of these points (so the checks above can fail).
  const RunConfig d;
  EXPECT_EQ(d.navigation.mode, NavigationMode::kFiltered);
  EXPECT_TRUE(d.observer_follows_waypoints);
  EXPECT_EQ(d.monitor.heading_threshold.input, ThresholdInput::kCommand);
  EXPECT_GT(HealthMonitor(d.monitor).StateSize(), m.StateSize());
}

// The actuator alarm columns of a paper-preset run stay 0, and no actuator channel is scored.
void ExpectNoActuatorAlarms(const RunResult& r) {
  for (int ch = kPaperChannelCount; ch < kResidualChannelCount; ++ch) {
    EXPECT_FALSE(r.detection.channel[ch].adaptive.any_alarm) << ChannelName(ch);
    EXPECT_FALSE(r.detection.channel[ch].fixed.any_alarm) << ChannelName(ch);
  }
}

TEST(PaperPreset, StraightMotorFailureRaisesNoHeadingOrVelocityAlarm) {
  RunConfig c = PaperConfig();
  FaultSpec f;  // `--fault motor-failure`: onset 5 s, front-left
  f.type = FaultType::kMotorFailure;
  f.onset_s = 5.0;
  f.wheel = Wheel::kFrontLeft;
  c.faults = {f};
  const RunResult r = RunMission(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  EXPECT_TRUE(r.outcome.completed) << r.BriefReport();  // five healthy drives finish the mission
  EXPECT_FALSE(r.heading().adaptive.any_alarm) << r.heading().adaptive.first_alarm_s;
  EXPECT_FALSE(r.velocity().adaptive.any_alarm) << r.velocity().adaptive.first_alarm_s;
  EXPECT_FALSE(r.heading().fixed.any_alarm) << r.heading().fixed.first_alarm_s;
  EXPECT_FALSE(r.velocity().fixed.any_alarm) << r.velocity().fixed.first_alarm_s;
  ExpectNoActuatorAlarms(r);
  EXPECT_EQ(r.isolation.Final().fault, "none");
  // The same run with the default monitor sees the failure at once (so this test is about the
  // preset, not about a fault that nothing could see).
  RunConfig d;
  d.faults = c.faults;
  d.mission.duration_s = 9.0;
  const RunResult rd = RunMission(d);
  ASSERT_TRUE(rd.ok()) << rd.BriefReport();
  EXPECT_TRUE(rd.detection.any.adaptive.detected);
  EXPECT_EQ(rd.isolation.Final().fault, "motor-failure");
}

TEST(PaperPreset, GyroOffsetAlarmsOnHeadingWithinOneSecond) {
  RunConfig c = PaperConfig();
  c.mission.duration_s = 12.0;
  FaultSpec f;  // the paper's case B
  f.type = FaultType::kGyroOffset;
  f.onset_s = 5.0;
  f.magnitude = DegToRad(10.0);
  c.faults = {f};
  const RunResult r = RunMission(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const DetectionResult& h = r.heading().adaptive;
  EXPECT_FALSE(h.false_alarm) << h.first_alarm_s;
  ASSERT_TRUE(h.detected);
  EXPECT_LE(h.detection_delay_s, 1.0);
  EXPECT_FALSE(r.velocity().adaptive.false_alarm);
  ExpectNoActuatorAlarms(r);
  EXPECT_EQ(r.isolation.Final().fault, "gyro-offset");
}

}  // namespace
}  // namespace roverhm
