#include "core/sim/bag_topics.h"

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace roverhm {

namespace {

template <typename E>
struct Names {
  E value;
  const char* name;
};
constexpr Names<BagStamp> kStamps[] = {{BagStamp::kHeader, "header"}, {BagStamp::kReceive, "receive"}};
constexpr Names<BagFrame> kFrames[] = {{BagFrame::kEnu, "enu"}, {BagFrame::kNed, "ned"}};
constexpr Names<BagClock> kClocks[] = {{BagClock::kCommand, "command"},
                                       {BagClock::kImu, "imu"},
                                       {BagClock::kOdometry, "odometry"},
                                       {BagClock::kJointStates, "joint_states"}};
constexpr Names<BagHeadingSource> kHeadings[] = {{BagHeadingSource::kOdometry, "odometry"},
                                                 {BagHeadingSource::kImu, "imu"}};

template <typename E, size_t N>
const char* NameOf(const Names<E> (&table)[N], E v) {
  for (const auto& n : table)
    if (n.value == v) return n.name;
  throw std::logic_error("bag topics: enumerator without a name");
}

template <typename E, size_t N>
void ReadEnum(YamlMap& m, const std::string& key, const Names<E> (&table)[N], E& out) {
  std::vector<std::string> allowed;
  for (const auto& n : table) allowed.push_back(n.name);
  std::string text = NameOf(table, out);
  m.Read(key, text, allowed);
  for (const auto& n : table)
    if (text == n.name) out = n.value;
}

// An invalid value, with the key below log.topics (for the reader to give its file and line).
class InvalidTopicKey : public std::invalid_argument {
 public:
  InvalidTopicKey(const std::string& key, const std::string& what)
      : std::invalid_argument("log.topics." + key + ": " + what), key_(key) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

[[noreturn]] void Invalid(const std::string& key, const std::string& what) { throw InvalidTopicKey(key, what); }

void CheckTopic(const std::string& key, const std::string& topic, bool optional = false) {
  if (optional && topic.empty()) return;
  if (topic.empty() || topic[0] != '/')
    Invalid(key, "'" + topic + "' is not a topic name (expected an absolute name such as /imu/data)");
}

void CheckScale(const std::string& key, double v) {
  if (!std::isfinite(v) || v == 0) {
    std::ostringstream os;
    os << v << " is invalid (allowed: finite and not 0)";
    Invalid(key, os.str());
  }
}

// A section whose only key is `topic`.
void ReadTopicSection(YamlMap& topics, const std::string& section, std::string& topic) {
  YamlMap m = topics.Child(section);
  m.Read("topic", topic);
  m.Finish();
}

}  // namespace

const char* ToString(BagStamp s) { return NameOf(kStamps, s); }
const char* ToString(BagFrame f) { return NameOf(kFrames, f); }
const char* ToString(BagClock c) { return NameOf(kClocks, c); }
const char* ToString(BagHeadingSource h) { return NameOf(kHeadings, h); }

BagTopicMap::BagTopicMap() {
  for (int w = 0; w < kWheelCount; ++w) wheel_joints[static_cast<size_t>(w)] = WheelName(w);
}

void BagTopicMap::Validate() const {
  CheckTopic("imu.topic", imu_topic);
  CheckTopic("odometry.topic", odometry_topic);
  CheckTopic("joint_states.topic", joint_states_topic);
  CheckTopic("command.topic", command_topic);
  CheckTopic("velocity_command.topic", velocity_command_topic, /*optional=*/true);
  CheckTopic("target.topic", target_topic);
  std::map<std::string, int> joints;
  for (int w = 0; w < kWheelCount; ++w) {
    const std::string& j = wheel_joints[static_cast<size_t>(w)];
    const std::string key = std::string("joint_states.wheels.") + WheelName(w);
    if (j.empty()) Invalid(key, "empty joint name");
    const auto [it, fresh] = joints.emplace(j, w);
    if (!fresh) Invalid(key, "joint '" + j + "' is also the joint of " + WheelName(it->second));
  }
  CheckScale("joint_states.velocity_scale_rad_s", velocity_scale_rad_s);
  CheckScale("joint_states.effort_scale_A", effort_scale_A);
  CheckScale("command.voltage_scale_V", voltage_scale_V);
  const std::pair<const char*, int> indices[] = {{"v_left_index", v_left_index},
                                                 {"v_right_index", v_right_index},
                                                 {"heading_cmd_index", heading_cmd_index},
                                                 {"velocity_command_index", velocity_command_index}};
  for (size_t i = 0; i < 4; ++i) {
    const auto& [name, v] = indices[i];
    const bool optional = i >= 2;
    if (v < (optional ? -1 : 0))
      Invalid(std::string("command.") + name,
              std::to_string(v) + " is invalid (allowed: an index >= 0" + (optional ? ", or -1 for none)" : ")"));
    for (size_t j = 0; j < i; ++j)
      if (v >= 0 && v == indices[j].second)
        Invalid(std::string("command.") + name, "index " + std::to_string(v) + " is also command." + indices[j].first);
  }
  if (velocity_command_index >= 0 && !velocity_command_topic.empty())
    Invalid("velocity_command.topic", "the velocity command is given twice (also command.velocity_command_index = " +
                                          std::to_string(velocity_command_index) + "): keep one");
}

void ReadBagTopics(YamlMap& t, BagTopicMap& m) {
  ReadEnum(t, "stamp", kStamps, m.stamp);
  ReadEnum(t, "frame", kFrames, m.frame);
  ReadEnum(t, "clock", kClocks, m.clock);
  ReadEnum(t, "heading", kHeadings, m.heading);
  ReadTopicSection(t, "imu", m.imu_topic);
  ReadTopicSection(t, "odometry", m.odometry_topic);
  {
    YamlMap js = t.Child("joint_states");
    js.Read("topic", m.joint_states_topic);
    YamlMap wheels = js.Child("wheels");
    for (int w = 0; w < kWheelCount; ++w) wheels.Read(WheelName(w), m.wheel_joints[static_cast<size_t>(w)]);
    wheels.Finish();
    if (js.Has("invert")) {
      const YAML::Node list = js.Raw("invert");
      if (!list.IsSequence()) js.Fail("invert", "expected a list of wheel names");
      m.invert.fill(false);
      for (const YAML::Node& e : list) {
        if (!e.IsScalar()) throw ConfigError(js.Where(e) + ": log.topics.joint_states.invert: expected a wheel name");
        try {
          m.invert[static_cast<size_t>(Index(ParseWheel(e.Scalar())))] = true;
        } catch (const std::invalid_argument& error) {
          throw ConfigError(js.Where(e) + ": log.topics.joint_states.invert: " + error.what());
        }
      }
    }
    js.Read("velocity_scale_rad_s", m.velocity_scale_rad_s);
    js.Read("effort_scale_A", m.effort_scale_A);
    js.Finish();
  }
  {
    YamlMap cmd = t.Child("command");
    cmd.Read("topic", m.command_topic);
    cmd.Read("v_left_index", m.v_left_index, 0, 1 << 20);
    cmd.Read("v_right_index", m.v_right_index, 0, 1 << 20);
    cmd.Read("heading_cmd_index", m.heading_cmd_index, -1, 1 << 20);
    cmd.Read("velocity_command_index", m.velocity_command_index, -1, 1 << 20);
    cmd.Read("voltage_scale_V", m.voltage_scale_V);
    cmd.Finish();
  }
  ReadTopicSection(t, "velocity_command", m.velocity_command_topic);
  ReadTopicSection(t, "target", m.target_topic);
  t.Finish();
  try {
    m.Validate();
  } catch (const InvalidTopicKey& e) {
    throw ConfigError(t.WhereKey(e.key()) + ": " + e.what());
  }
}

}  // namespace roverhm
