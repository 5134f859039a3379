#include "studies/rosbag/bag_telemetry.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/Int32.h>
#include <std_msgs/UInt32.h>

#include "core/guidance/angles.h"
#include "core/sim/signals.h"

namespace roverhm {

namespace {

// yaw = atan2(2(w z + x y), 1 − 2(y² + z²)): the rotation about the frame's vertical axis.
double YawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}


std::string Unit(Signal s) { return Spec(s).unit; }

// One mapped topic: where it is in the bag, what it must be, and its messages in receive order.
class BagTopic {
 public:
  BagTopic(const rosbag::Bag& bag, const std::string& path, const std::string& key, const std::string& topic,
           const std::vector<std::string>& types)
      : path_(path), key_(key), topic_(topic) {
    rosbag::View all(bag);
    std::string listing;
    int listed = 0;
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      if (c->topic == topic) {
        bool ok = false;
        for (const std::string& t : types) ok |= c->datatype == t;
        if (!ok) {
          std::string wanted;
          for (const std::string& t : types) wanted += (wanted.empty() ? "" : " or ") + t;
          throw std::invalid_argument(path + ": topic '" + topic + "' (" + key + ") is " + c->datatype +
                                      ", expected " + wanted);
        }
        type_ = c->datatype;
      } else if (listed < 20) {
        listing += std::string(listed ? ", " : "") + c->topic + " (" + c->datatype + ")";
        ++listed;
      }
    }
    if (type_.empty()) {
      if (all.getConnections().empty())
        throw std::invalid_argument(path + ": the bag has no topics (an empty bag)");
      throw std::invalid_argument(path + ": no topic '" + topic + "' (" + key + "); the bag has " + listing +
                                  (all.getConnections().size() > 21 ? ", ..." : "") +
                                  " (README \"ROS bag telemetry\": log.topics maps the topics)");
    }
    view_ = std::make_unique<rosbag::View>(bag, rosbag::TopicQuery(topic));
    const uint32_t n = view_->size();
    if (n == 0) throw std::invalid_argument(path + ": topic '" + topic + "' (" + key + ") has no messages");
    if (static_cast<long>(n) > kMaxBagTopicMessages)
      throw std::invalid_argument(path + ": topic '" + topic + "' (" + key + ") has " + std::to_string(n) +
                                  " messages, more than the limit of " + std::to_string(kMaxBagTopicMessages));
  }

  std::string Label() const { return "topic '" + topic_ + "' (" + type_ + ", " + key_ + ")"; }
  const std::string& type() const { return type_; }
  size_t Size() const { return view_->size(); }

  // Calls f(message, receive time [s], index) for every message, decoded as M.
  template <typename M>
  void ForEach(const std::function<void(const M&, double, size_t)>& f) const {
    size_t index = 0;
    for (const rosbag::MessageInstance& mi : *view_) {
      boost::shared_ptr<M> msg;
      try {
        msg = mi.instantiate<M>();
      } catch (const std::exception& e) {
        throw std::invalid_argument(Where(index, mi.getTime().toSec()) + ": cannot be decoded: " + e.what());
      }
      if (!msg)
        throw std::invalid_argument(Where(index, mi.getTime().toSec()) + ": its definition (MD5 " + mi.getMD5Sum() +
                                    ") is not the " + type_ + " this roverhm reads (MD5 " +
                                    ros::message_traits::MD5Sum<M>::value() + ")");
      f(*msg, mi.getTime().toSec(), index);
      ++index;
    }
  }

  std::string Where(size_t index, double t) const {
    return path_ + ": " + Label() + ": message " + std::to_string(index + 1) + " (t = " + LogSeconds(t) + ")";
  }

 private:
  std::string path_, key_, topic_, type_;
  std::unique_ptr<rosbag::View> view_;
};

class Decoder {
 public:
  Decoder(const std::string& path, const BagTopicMap& map) : path_(path), map_(map) {}

  // The message's time under log.topics.stamp (header.stamp, or the receive time).
  double TimeOf(const BagTopic& topic, const std_msgs::Header& header, double receive, size_t index) const {
    if (map_.stamp == BagStamp::kReceive) return receive;
    if (header.stamp.isZero())
      throw std::invalid_argument(topic.Where(index, receive) + ": header.stamp is 0 (not set by its publisher): "
                                  "time the bag by log.topics.stamp: receive");
    return header.stamp.toSec();
  }
  double Heading(double yaw) const { return map_.frame == BagFrame::kEnu ? WrapAngle(M_PI / 2 - yaw) : yaw; }

  TelemetryStream Imu(const rosbag::Bag& bag) const {
    BagTopic topic(bag, path_, "log.topics.imu", map_.imu_topic, {"sensor_msgs/Imu"});
    TelemetryStream s = Stream(topic, {Signal::kYawRateMeasured, Signal::kAccelMeasured});
    const bool heading = map_.heading == BagHeadingSource::kImu;
    if (heading) AddColumn(s, Signal::kHeadingMeasured);
    topic.ForEach<sensor_msgs::Imu>([&](const sensor_msgs::Imu& m, double receive, size_t i) {
      s.t_s.push_back(TimeOf(topic, m.header, receive, i));
      // FLU → FRD: the yaw rate about z-down is minus the rate about z-up.
      s.values.push_back(map_.frame == BagFrame::kEnu ? -m.angular_velocity.z : m.angular_velocity.z);
      s.values.push_back(m.linear_acceleration.x);
      if (heading) s.values.push_back(Heading(YawOf(m.orientation)));
    });
    return s;
  }

  TelemetryStream Odometry(const rosbag::Bag& bag) const {
    BagTopic topic(bag, path_, "log.topics.odometry", map_.odometry_topic, {"nav_msgs/Odometry"});
    TelemetryStream s = Stream(topic, {Signal::kXMeasured, Signal::kYMeasured, Signal::kSpeedMeasured});
    const bool heading = map_.heading == BagHeadingSource::kOdometry;
    if (heading) AddColumn(s, Signal::kHeadingMeasured);
    topic.ForEach<nav_msgs::Odometry>([&](const nav_msgs::Odometry& m, double receive, size_t i) {
      s.t_s.push_back(TimeOf(topic, m.header, receive, i));
      const auto& p = m.pose.pose.position;
      // ENU → NED: north = y, east = x.
      s.values.push_back(map_.frame == BagFrame::kEnu ? p.y : p.x);
      s.values.push_back(map_.frame == BagFrame::kEnu ? p.x : p.y);
      s.values.push_back(m.twist.twist.linear.x);
      if (heading) s.values.push_back(Heading(YawOf(m.pose.pose.orientation)));
    });
    return s;
  }

  // One stream per wheel: the messages that name its joint.
  std::vector<TelemetryStream> Wheels(const rosbag::Bag& bag) const {
    BagTopic topic(bag, path_, "log.topics.joint_states", map_.joint_states_topic, {"sensor_msgs/JointState"});
    std::vector<TelemetryStream> wheels;
    for (int w = 0; w < kWheelCount; ++w) {
      TelemetryStream s;
      s.label = topic.Label() + ", joint '" + map_.wheel_joints[static_cast<size_t>(w)] + "' (" + WheelName(w) + ")";
      s.columns = {ColumnName(Signal::kWheelSpeedMeasured, w), ColumnName(Signal::kMotorCurrentMeasured, w)};
      s.units = {Unit(Signal::kWheelSpeedMeasured), Unit(Signal::kMotorCurrentMeasured)};
      wheels.push_back(std::move(s));
    }
    std::map<std::string, int> wheel_of;
    for (int w = 0; w < kWheelCount; ++w) wheel_of[map_.wheel_joints[static_cast<size_t>(w)]] = w;
    std::map<std::string, long> other_names;  // joints that are no wheel's, for the message below
    topic.ForEach<sensor_msgs::JointState>([&](const sensor_msgs::JointState& m, double receive, size_t i) {
      const double t = TimeOf(topic, m.header, receive, i);
      for (size_t j = 0; j < m.name.size(); ++j) {
        const auto it = wheel_of.find(m.name[j]);
        if (it == wheel_of.end()) {
          if (other_names.size() < 20) ++other_names[m.name[j]];
          continue;
        }
        const int w = it->second;
        for (const auto& [field, values] : {std::pair<const char*, const std::vector<double>*>{"velocity", &m.velocity},
                                            {"effort", &m.effort}})
          if (values->size() <= j)
            throw std::invalid_argument(topic.Where(i, t) + ": joint '" + m.name[j] + "' has no " + field + " (" +
                                        std::to_string(values->size()) + " " + field + " values for " +
                                        std::to_string(m.name.size()) + " names)");
        const double sign = map_.invert[static_cast<size_t>(w)] ? -1.0 : 1.0;
        TelemetryStream& s = wheels[static_cast<size_t>(w)];
        s.t_s.push_back(t);
        s.values.push_back(sign * map_.velocity_scale_rad_s * m.velocity[j]);
        s.values.push_back(sign * map_.effort_scale_A * m.effort[j]);
      }
    });
    for (int w = 0; w < kWheelCount; ++w) {
      if (!wheels[static_cast<size_t>(w)].t_s.empty()) continue;
      std::string names;
      for (const auto& [name, count] : other_names) names += (names.empty() ? "" : ", ") + name;
      throw std::invalid_argument(path_ + ": " + topic.Label() + ": no message names the joint '" +
                                  map_.wheel_joints[static_cast<size_t>(w)] + "' of the " + WheelName(w) +
                                  " wheel (log.topics.joint_states.wheels." + WheelName(w) + "); the joints there are " +
                                  (names.empty() ? "only the other wheels'" : names));
    }
    return wheels;
  }

  TelemetryStream Command(const rosbag::Bag& bag) const {
    BagTopic topic(bag, path_, "log.topics.command", map_.command_topic, {"std_msgs/Float64MultiArray"});
    TelemetryStream s = Stream(topic, {Signal::kLeftVoltage, Signal::kRightVoltage});
    // (index, scale, ENU heading) per column.
    struct Field {
      int index;
      const char* key;
      double scale;
      bool heading;
    };
    std::vector<Field> fields = {{map_.v_left_index, "v_left_index", map_.voltage_scale_V, false},
                                 {map_.v_right_index, "v_right_index", map_.voltage_scale_V, false}};
    if (map_.heading_cmd_index >= 0) {
      AddColumn(s, Signal::kHeadingCommandFiltered);
      fields.push_back({map_.heading_cmd_index, "heading_cmd_index", 1.0, true});
    }
    if (map_.velocity_command_index >= 0) {
      AddColumn(s, Signal::kVelocityCommand);
      fields.push_back({map_.velocity_command_index, "velocity_command_index", 1.0, false});
    }
    topic.ForEach<std_msgs::Float64MultiArray>([&](const std_msgs::Float64MultiArray& m, double receive, size_t i) {
      s.t_s.push_back(receive);  // no header: the receive time under either stamp
      for (const Field& f : fields) {
        if (static_cast<size_t>(f.index) >= m.data.size())
          throw std::invalid_argument(topic.Where(i, receive) + ": data has " + std::to_string(m.data.size()) +
                                      " values, log.topics.command." + f.key + " = " + std::to_string(f.index));
        const double v = m.data[static_cast<size_t>(f.index)];
        s.values.push_back(f.heading ? Heading(v) : f.scale * v);
      }
    });
    return s;
  }

  TelemetryStream VelocityCommand(const rosbag::Bag& bag) const {
    BagTopic topic(bag, path_, "log.topics.velocity_command", map_.velocity_command_topic, {"geometry_msgs/Twist"});
    TelemetryStream s = Stream(topic, {Signal::kVelocityCommand});
    topic.ForEach<geometry_msgs::Twist>([&](const geometry_msgs::Twist& m, double receive, size_t) {
      s.t_s.push_back(receive);
      s.values.push_back(m.linear.x);
    });
    return s;
  }

  TelemetryStream Target(const rosbag::Bag& bag) const {
    BagTopic topic(bag, path_, "log.topics.target", map_.target_topic, {"std_msgs/Int32", "std_msgs/UInt32"});
    TelemetryStream s = Stream(topic, {Signal::kTargetIndex});
    if (topic.type() == "std_msgs/Int32") {
      topic.ForEach<std_msgs::Int32>([&](const std_msgs::Int32& m, double receive, size_t) {
        s.t_s.push_back(receive);
        s.values.push_back(m.data);
      });
    } else {
      topic.ForEach<std_msgs::UInt32>([&](const std_msgs::UInt32& m, double receive, size_t) {
        s.t_s.push_back(receive);
        s.values.push_back(m.data);
      });
    }
    return s;
  }

 private:
  static TelemetryStream Stream(const BagTopic& topic, std::initializer_list<Signal> signals) {
    TelemetryStream s;
    s.label = topic.Label();
    for (Signal sig : signals) AddColumn(s, sig);
    s.t_s.reserve(topic.Size());
    s.values.reserve(topic.Size() * (signals.size() + 1));
    return s;
  }
  static void AddColumn(TelemetryStream& s, Signal sig) {
    s.columns.push_back(ColumnName(sig));
    s.units.push_back(Unit(sig));
  }

  std::string path_;
  const BagTopicMap& map_;
};

}  // namespace

MergedTelemetry ReadBagTelemetry(const std::string& path, const BagTopicMap& topics,
                                 const TelemetryLogOptions& options) {
  topics.Validate();
  CheckTelemetryFile(path, "a ROS bag", UINTMAX_MAX);
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    const Decoder decode(path, topics);
    // Streams in the order of the contract's columns; the clock's index is remembered.
    std::vector<TelemetryStream> streams;
    size_t clock = 0;
    streams.push_back(decode.Command(bag));
    if (topics.clock == BagClock::kCommand) clock = streams.size() - 1;
    streams.push_back(decode.Imu(bag));
    if (topics.clock == BagClock::kImu) clock = streams.size() - 1;
    streams.push_back(decode.Odometry(bag));
    if (topics.clock == BagClock::kOdometry) clock = streams.size() - 1;
    if (topics.clock == BagClock::kJointStates) clock = streams.size();  // the front-left wheel's
    for (TelemetryStream& w : decode.Wheels(bag)) streams.push_back(std::move(w));
    if (!topics.velocity_command_topic.empty()) streams.push_back(decode.VelocityCommand(bag));
    streams.push_back(decode.Target(bag));
    return MergeTelemetryStreams(streams, clock, options, path);
  } catch (const rosbag::BagUnindexedException& e) {
    throw std::invalid_argument(path + ": the bag is not indexed (a recording that was cut off): `rosbag reindex` "
                                "repairs it (" + std::string(e.what()) + ")");
  } catch (const rosbag::BagException& e) {
    throw std::invalid_argument(path + ": not a readable ROS 1 bag: " + e.what());
  } catch (const ros::Exception& e) {  // deserialisation of a corrupt record
    throw std::invalid_argument(path + ": a record of the bag cannot be read: " + std::string(e.what()));
  }
}

}  // namespace roverhm
