// BagTopicMap: which topics and fields of a ROS 1 bag are the telemetry of the column contract
// (core/sim/telemetry_log.h), in which frame, and on which clock — the `log.topics:` section of
// a monitor or identify config (README "ROS bag telemetry"). The bag reader
// (studies/rosbag/bag_telemetry.h) decodes the topics into TelemetryStreams with it, and
// MergeTelemetryStreams (core/sim/telemetry_streams.h) puts them on the log's rows.
//
// Topics, message types and fields (SI after the scales; frame conversion below):
//   imu            sensor_msgs/Imu       yaw_rate_meas = angular_velocity.z, accel_meas =
//                                        linear_acceleration.x (taken as gravity-compensated:
//                                        a raw IMU's x includes g·sin(pitch) on slopes);
//                                        heading_meas from orientation when heading: imu
//   odometry       nav_msgs/Odometry     x_meas, y_meas = pose.pose.position, speed_meas =
//                                        twist.twist.linear.x (body frame), heading_meas from
//                                        pose.pose.orientation when heading: odometry
//   joint_states   sensor_msgs/JointState per wheel, the messages that name its joint:
//                                        omega_meas_<wheel> = ±velocity_scale_rad_s · velocity,
//                                        current_meas_<wheel> = ±effort_scale_A · effort
//                                        (− for the wheels listed in invert: a mirrored joint axis)
//   command        std_msgs/Float64MultiArray  v_left, v_right = voltage_scale_V ·
//                                        data[v_left_index], data[v_right_index]; optional
//                                        heading_cmd [rad] = data[heading_cmd_index] and
//                                        velocity_command [m/s] = data[velocity_command_index]
//   velocity_command geometry_msgs/Twist  velocity_command = linear.x (optional, "" = none;
//                                        not with velocity_command_index)
//   target         std_msgs/Int32 or std_msgs/UInt32  target_index = data
//
// Frame (`frame`): enu — REP 103: world x east, y north, z up, yaw counter-clockwise from east;
// body x forward, y left, z up — converted to roverhm's NED/forward-right-down:
//   x_meas (north) = y_enu, y_meas (east) = x_enu, ψ = wrap(π/2 − yaw_enu) (also heading_cmd),
//   yaw_rate_meas = −angular_velocity.z; forward speed, acceleration and wheel speeds unchanged;
// ned — the bag is in roverhm's frames already: every field as it is. The pose is the one the
// mission's waypoints are given in (same origin and axes). yaw from a quaternion (x, y, z, w):
//   yaw = atan2(2(w z + x y), 1 − 2(y² + z²)).
//
// Time (`stamp`): header — a message's header.stamp (the time the sensor sampled, on the rover's
// clock; a zero stamp is an error); receive — the time the recorder received it (the bag's
// own time, including transport latency). Types without a header (Float64MultiArray, Twist,
// Int32, UInt32) use their receive time under either. The log's clock is the bag's: t_0 is the
// first message used, and every time the monitor reports is in that clock.
//
// Rows (`clock`): the topic whose messages are the log's rows (telemetry_streams.h): command
// (default: the controller's sample instants), imu, odometry, or joint_states (the messages
// naming the front-left wheel's joint).
#pragma once

#include <array>
#include <string>

#include "core/config/yaml_reader.h"
#include "core/plant/rover_state.h"

namespace roverhm {

enum class BagStamp { kHeader, kReceive };
enum class BagFrame { kEnu, kNed };
enum class BagClock { kCommand, kImu, kOdometry, kJointStates };
enum class BagHeadingSource { kOdometry, kImu };
const char* ToString(BagStamp s);          // "header" | "receive"
const char* ToString(BagFrame f);          // "enu" | "ned"
const char* ToString(BagClock c);          // "command" | "imu" | "odometry" | "joint_states"
const char* ToString(BagHeadingSource h);  // "odometry" | "imu"

struct BagTopicMap {
  BagStamp stamp = BagStamp::kHeader;                   // log.topics.stamp
  BagFrame frame = BagFrame::kEnu;                      // log.topics.frame
  BagClock clock = BagClock::kCommand;                  // log.topics.clock
  BagHeadingSource heading = BagHeadingSource::kOdometry;  // log.topics.heading
  std::string imu_topic = "/imu/data";                  // log.topics.imu.topic
  std::string odometry_topic = "/odom";                 // log.topics.odometry.topic
  std::string joint_states_topic = "/joint_states";     // log.topics.joint_states.topic
  std::array<std::string, kWheelCount> wheel_joints;    // log.topics.joint_states.wheels.<wheel>; default the wheel name
  std::array<bool, kWheelCount> invert{};               // log.topics.joint_states.invert: [wheel, ...]
  double velocity_scale_rad_s = 1.0;                    // rad/s per unit of JointState.velocity, ≠ 0
  double effort_scale_A = 1.0;                          // A per unit of JointState.effort, ≠ 0
  std::string command_topic = "/roverhm/command";       // log.topics.command.topic
  int v_left_index = 0, v_right_index = 1;              // data[] indices, ≥ 0
  int heading_cmd_index = -1;                           // −1: not logged
  int velocity_command_index = -1;                      // −1: not logged
  double voltage_scale_V = 1.0;                         // V per unit of the command array, ≠ 0
  std::string velocity_command_topic;                   // log.topics.velocity_command.topic; "" = none
  std::string target_topic = "/roverhm/target_index";   // log.topics.target.topic

  BagTopicMap();
  // Throws std::invalid_argument naming the key (log.topics.command.v_left_index = ...): a
  // topic name empty or not starting with '/', indices repeated, a zero or non-finite scale,
  // a joint named twice, the velocity command given twice.
  void Validate() const;
};

// Reads the `log.topics` mapping `topics` into `map` (only the keys present change; every key
// is checked and unknown ones are rejected with the list). Throws ConfigError with file:line.
void ReadBagTopics(YamlMap& topics, BagTopicMap& map);

}  // namespace roverhm
