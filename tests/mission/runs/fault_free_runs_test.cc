// Fault-free missions raise no alarm (issue 11, "Tests"): the straight and the serpentine
// missions in full, default configuration and seed, no alarm on any residual channel —
// adaptive or static — over the whole mission, and isolation "none".
#include <string>

#include <gtest/gtest.h>

#include "mission/mission_runner.h"

namespace roverhm {
namespace {

class FaultFreeMission : public ::testing::TestWithParam<MissionKind> {};

TEST_P(FaultFreeMission, NoResidualAlarmsAndIsolationNone) {
  RunConfig c;  // defaults: seed 1, the kind's full mission, stop when complete
  c.mission = MakeMission(GetParam());
  const RunResult r = RunMission(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  EXPECT_TRUE(r.outcome.completed) << r.BriefReport();
  ASSERT_TRUE(r.monitored);
  EXPECT_EQ(c.monitor.ChannelsUsed(), kResidualChannelCount);  // every residual is watched
  for (int ch = 0; ch < kResidualChannelCount; ++ch) {
    const ResidualDetection& d = r.detection.channel[ch];
    EXPECT_FALSE(d.adaptive.any_alarm) << ChannelName(ch) << " adaptive at " << d.adaptive.first_alarm_s;
    EXPECT_FALSE(d.fixed.any_alarm) << ChannelName(ch) << " static at " << d.fixed.first_alarm_s;
  }
  EXPECT_FALSE(r.detection.any.adaptive.any_alarm);
  EXPECT_FALSE(r.detection.any.fixed.any_alarm);
  EXPECT_EQ(r.isolation.Final().fault, "none");
  // The scored samples cover the mission: the monitor was active on (nearly) all of it.
  const auto active = r.series.Column(Signal::kMonitorActive);
  double n = 0;
  for (double a : active) n += a > 0.5;
  EXPECT_GT(n, 0.9 * static_cast<double>(active.size()));
}

INSTANTIATE_TEST_SUITE_P(BothMissions, FaultFreeMission,
                         ::testing::Values(MissionKind::kStraight, MissionKind::kSerpentine),
                         [](const ::testing::TestParamInfo<MissionKind>& p) {
                           return std::string(ToString(p.param));
                         });

}  // namespace
}  // namespace roverhm
