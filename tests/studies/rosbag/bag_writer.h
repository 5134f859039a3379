// Test helper: a ROS 1 bag written with rosbag::Bag from a log in the column contract
// (core/sim/telemetry_log.h) — the inverse of the bag reader's mapping (core/sim/bag_topics.h),
// written here from the ROS conventions (REP 103) and not from the reader's code, so that a
// convention both got wrong the same way would still fail the hand-valued tests.
#pragma once

#include <cmath>
#include <string>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/Int32.h>

#include "core/sim/bag_topics.h"
#include "core/sim/time_series.h"

namespace roverhm::testing {

struct BagWriteOptions {
  BagTopicMap map;                 // topics, joint names, indices, scales, frame to write by
  double time_offset_s = 0.0;      // added to the series' t (a bag's times are > 0)
  double latency_s = 0.0;          // receive time = header stamp + latency
  bool joint_message_per_wheel = false;  // one JointState per wheel instead of one for all
  bool write_imu = true, write_odometry = true, write_joint_states = true, write_command = true,
       write_target = true;
};

// Quaternion of a rotation `yaw` about the frame's vertical axis.
inline geometry_msgs::Quaternion YawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

// Writes `s` (contract columns, SI, NED) to a bag at `path`, one message per row and topic.
inline void WriteBagFromSeries(const TimeSeries& s, const std::string& path, const BagWriteOptions& o) {
  const BagTopicMap& m = o.map;
  const bool enu = m.frame == BagFrame::kEnu;
  // NED heading ψ (clockwise from north) → ENU yaw (counter-clockwise from east) = π/2 − ψ.
  auto yaw_out = [&](double psi) { return enu ? M_PI / 2 - psi : psi; };
  auto col = [&](const std::string& name) { return s.Column(name); };
  auto has = [&](const std::string& name) { return s.Find(name) >= 0; };
  const auto t = col("t");
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (long r = 0; r < s.RowCount(); ++r) {
    auto at = [&](const std::string& name) { return s.At(r, s.Find(name)); };
    const ros::Time stamp(t[static_cast<size_t>(r)] + o.time_offset_s);
    const ros::Time receive(t[static_cast<size_t>(r)] + o.time_offset_s + o.latency_s);
    if (o.write_command) {
      std_msgs::Float64MultiArray cmd;
      int size = std::max({m.v_left_index, m.v_right_index, m.heading_cmd_index, m.velocity_command_index}) + 1;
      cmd.data.assign(static_cast<size_t>(size), 0.0);
      cmd.data[static_cast<size_t>(m.v_left_index)] = at("v_left") / m.voltage_scale_V;
      cmd.data[static_cast<size_t>(m.v_right_index)] = at("v_right") / m.voltage_scale_V;
      if (m.heading_cmd_index >= 0) cmd.data[static_cast<size_t>(m.heading_cmd_index)] = yaw_out(at("heading_cmd"));
      if (m.velocity_command_index >= 0)
        cmd.data[static_cast<size_t>(m.velocity_command_index)] = at("velocity_command");
      bag.write(m.command_topic, receive, cmd);
    }
    if (!m.velocity_command_topic.empty() && has("velocity_command")) {
      geometry_msgs::Twist tw;
      tw.linear.x = at("velocity_command");
      bag.write(m.velocity_command_topic, receive, tw);
    }
    if (o.write_imu) {
      sensor_msgs::Imu imu;
      imu.header.stamp = stamp;
      imu.angular_velocity.z = enu ? -at("yaw_rate_meas") : at("yaw_rate_meas");  // z up vs z down
      imu.linear_acceleration.x = at("accel_meas");
      imu.orientation = YawQuaternion(yaw_out(at("heading_meas")));
      bag.write(m.imu_topic, receive, imu);
    }
    if (o.write_odometry) {
      nav_msgs::Odometry od;
      od.header.stamp = stamp;
      od.pose.pose.position.x = enu ? at("y_meas") : at("x_meas");  // ENU x = east
      od.pose.pose.position.y = enu ? at("x_meas") : at("y_meas");  // ENU y = north
      od.pose.pose.orientation = YawQuaternion(yaw_out(at("heading_meas")));
      od.twist.twist.linear.x = at("speed_meas");
      bag.write(m.odometry_topic, receive, od);
    }
    if (o.write_joint_states) {
      sensor_msgs::JointState js;
      js.header.stamp = stamp;
      for (int w = 0; w < kWheelCount; ++w) {
        const double sign = m.invert[static_cast<size_t>(w)] ? -1.0 : 1.0;
        js.name.push_back(m.wheel_joints[static_cast<size_t>(w)]);
        js.velocity.push_back(sign * at(std::string("omega_meas_") + WheelName(w)) / m.velocity_scale_rad_s);
        js.effort.push_back(sign * at(std::string("current_meas_") + WheelName(w)) / m.effort_scale_A);
        if (o.joint_message_per_wheel) {
          bag.write(m.joint_states_topic, receive, js);
          js = sensor_msgs::JointState();
          js.header.stamp = stamp;
        }
      }
      if (!o.joint_message_per_wheel) bag.write(m.joint_states_topic, receive, js);
    }
    if (o.write_target) {
      std_msgs::Int32 target;
      target.data = static_cast<int>(at("target_index"));
      bag.write(m.target_topic, receive, target);
    }
  }
}

}  // namespace roverhm::testing
