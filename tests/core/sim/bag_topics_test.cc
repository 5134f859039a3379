// The `log.topics` section (core/sim/bag_topics.h): defaults, every key read, and the errors
// naming file, line and key.
#include "core/sim/bag_topics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace roverhm {
namespace {

using ::testing::HasSubstr;

BagTopicMap Read(const std::string& yaml) {
  YamlMap root = YamlMap::LoadString(yaml, "c.yaml");
  YamlMap topics = root.Child("topics");
  BagTopicMap m;
  ReadBagTopics(topics, m);
  return m;
}

std::string Error(const std::string& yaml) {
  try {
    Read(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(BagTopics, DefaultsAreTheDocumentedOnes) {
  const BagTopicMap m;
  EXPECT_EQ(m.stamp, BagStamp::kHeader);
  EXPECT_EQ(m.frame, BagFrame::kEnu);
  EXPECT_EQ(m.clock, BagClock::kCommand);
  EXPECT_EQ(m.heading, BagHeadingSource::kOdometry);
  EXPECT_EQ(m.imu_topic, "/imu/data");
  EXPECT_EQ(m.odometry_topic, "/odom");
  EXPECT_EQ(m.joint_states_topic, "/joint_states");
  EXPECT_EQ(m.command_topic, "/roverhm/command");
  EXPECT_EQ(m.target_topic, "/roverhm/target_index");
  EXPECT_EQ(m.velocity_command_topic, "");
  EXPECT_EQ(m.wheel_joints[0], "front-left");
  EXPECT_EQ(m.wheel_joints[5], "rear-right");
  EXPECT_EQ(m.v_left_index, 0);
  EXPECT_EQ(m.v_right_index, 1);
  EXPECT_EQ(m.heading_cmd_index, -1);
  EXPECT_EQ(m.velocity_command_index, -1);
  EXPECT_NO_THROW(m.Validate());
}

TEST(BagTopics, EveryKeyIsRead) {
  const BagTopicMap m = Read(R"(topics:
  stamp: receive
  frame: ned
  clock: imu
  heading: imu
  imu: {topic: /rover/imu}
  odometry: {topic: /rover/odom}
  joint_states:
    topic: /rover/joints
    wheels: {front-left: fl, rear-right: rr}
    invert: [front-left, middle-left]
    velocity_scale_rad_s: 0.10472
    effort_scale_A: 2.5
  command: {topic: /rover/volts, v_left_index: 3, v_right_index: 2, heading_cmd_index: 0, velocity_command_index: 1, voltage_scale_V: 12}
  target: {topic: /rover/waypoint}
)");
  EXPECT_EQ(m.stamp, BagStamp::kReceive);
  EXPECT_EQ(m.frame, BagFrame::kNed);
  EXPECT_EQ(m.clock, BagClock::kImu);
  EXPECT_EQ(m.heading, BagHeadingSource::kImu);
  EXPECT_EQ(m.imu_topic, "/rover/imu");
  EXPECT_EQ(m.odometry_topic, "/rover/odom");
  EXPECT_EQ(m.joint_states_topic, "/rover/joints");
  EXPECT_EQ(m.wheel_joints[0], "fl");
  EXPECT_EQ(m.wheel_joints[1], "middle-left");
  EXPECT_EQ(m.wheel_joints[5], "rr");
  EXPECT_TRUE(m.invert[0] && m.invert[1] && !m.invert[2]);
  EXPECT_DOUBLE_EQ(m.velocity_scale_rad_s, 0.10472);
  EXPECT_DOUBLE_EQ(m.effort_scale_A, 2.5);
  EXPECT_EQ(m.command_topic, "/rover/volts");
  EXPECT_EQ(m.v_left_index, 3);
  EXPECT_EQ(m.v_right_index, 2);
  EXPECT_EQ(m.heading_cmd_index, 0);
  EXPECT_EQ(m.velocity_command_index, 1);
  EXPECT_DOUBLE_EQ(m.voltage_scale_V, 12.0);
  EXPECT_EQ(m.target_topic, "/rover/waypoint");
  EXPECT_EQ(Read("topics: {velocity_command: {topic: /cmd_vel}}").velocity_command_topic, "/cmd_vel");
}

TEST(BagTopics, ErrorsNameFileLineAndKey) {
  EXPECT_THAT(Error("topics:\n  imu: {topc: /imu}\n"), HasSubstr("c.yaml:2:9: unknown key 'topc' in topics.imu"));
  EXPECT_THAT(Error("topics:\n  frame: nwu\n"), HasSubstr("unknown value 'nwu' (allowed: enu|ned)"));
  EXPECT_THAT(Error("topics:\n  odometry: {topic: odom}\n"),
              HasSubstr("c.yaml:2:21: log.topics.odometry.topic: 'odom' is not a topic name"));
  EXPECT_THAT(Error("topics:\n  command: {v_right_index: 0}\n"),
              HasSubstr("log.topics.command.v_right_index: index 0 is also command.v_left_index"));
  EXPECT_THAT(Error("topics:\n  command: {voltage_scale_V: 0}\n"), HasSubstr("log.topics.command.voltage_scale_V: 0 is invalid"));
  EXPECT_THAT(Error("topics:\n  joint_states: {wheels: {front-left: j, rear-left: j}}\n"),
              HasSubstr("log.topics.joint_states.wheels.rear-left: joint 'j' is also the joint of front-left"));
  EXPECT_THAT(Error("topics:\n  joint_states: {invert: [front]}\n"),
              HasSubstr("c.yaml:2:27: log.topics.joint_states.invert: unknown wheel 'front'"));
  EXPECT_THAT(Error("topics:\n  command: {velocity_command_index: 2}\n  velocity_command: {topic: /cmd_vel}\n"),
              HasSubstr("log.topics.velocity_command.topic: the velocity command is given twice"));
  EXPECT_THAT(Error("topics:\n  command: {heading_cmd_index: -2}\n"), HasSubstr("heading_cmd_index"));
}

}  // namespace
}  // namespace roverhm
