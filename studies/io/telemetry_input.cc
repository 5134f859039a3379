#include "studies/io/telemetry_input.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#ifdef ROVERHM_WITH_ROSBAG
#include "studies/rosbag/bag_telemetry.h"
#endif

namespace roverhm {

namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void ReadLogSection(YamlMap& root, LogSection& out) {
  if (!root.Has("log")) return;
  TelemetryColumnMap& map = out.map;
  YamlMap log = root.Child("log");
  log.Read("gap_s", out.options.gap_s, 0.0, 3600.0);
  log.Read("max_gap_s", out.options.max_gap_s, 0.0, 86400.0);
  log.Read("reconverge_s", out.options.reconverge_s, 0.0, 3600.0);
  for (const char* section : {"columns", "units"}) {
    if (!log.Has(section)) continue;
    const YAML::Node node = log.Raw(section);
    if (!node.IsMap()) log.Fail(section, "must be a mapping of schema column name to text");
    auto& target = std::string(section) == "columns" ? map.columns : map.units;
    for (const auto& kv : node) {
      if (!kv.second.IsScalar()) log.Fail(section, "values must be text");
      target[kv.first.as<std::string>()] = kv.second.as<std::string>();
    }
  }
  if (log.Has("topics")) {
    YamlMap topics = log.Child("topics");
    ReadBagTopics(topics, out.topics);
  }
  log.Finish();
  root.Accept("log");
}

const char* ToString(LogFormat f) { return f == LogFormat::kRosBag ? "rosbag" : "csv"; }

LogFormat DetectLogFormat(const std::string& path) {
  const LogFormat by_name = EndsWith(path, ".bag") ? LogFormat::kRosBag : LogFormat::kCsv;
  // Only a regular file is opened (a FIFO would block the open); the reader's file guard then
  // refuses anything else with its message.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return by_name;
  char head[16] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(head, sizeof head);
  static const char kMagic[] = "#ROSBAG V";  // "#ROSBAG V2.0\n" (rosbag format 2.0)
  if (in.gcount() >= static_cast<std::streamsize>(sizeof kMagic - 1) &&
      std::memcmp(head, kMagic, sizeof kMagic - 1) == 0)
    return LogFormat::kRosBag;
  return by_name;
}

bool RosBagReaderAvailable() {
#ifdef ROVERHM_WITH_ROSBAG
  return true;
#else
  return false;
#endif
}

TelemetryInput LoadTelemetryInput(const std::string& path, const LogSection& section) {
  TelemetryInput in;
  in.format = DetectLogFormat(path);
  if (in.format == LogFormat::kCsv) {
    in.series = LoadTelemetryCsv(path);
    in.map = section.map;
    return in;
  }
#ifdef ROVERHM_WITH_ROSBAG
  in.bag = ReadBagTelemetry(path, section.topics, section.options);
  in.series = std::move(in.bag.series);
  in.bag.series = TimeSeries();
  in.warnings = in.bag.warnings;
  return in;
#else
  throw std::invalid_argument(path + ": is a ROS 1 bag, but this roverhm was built without the ROS bag reader "
                              "(its Debian packages were not found when the build was configured, or "
                              "-DROVERHM_ROSBAG=OFF): run scripts/install_deps.sh and configure again, or "
                              "convert the bag to a CSV log (README \"ROS bag telemetry\")");
#endif
}

nlohmann::json BagInputJson(const TelemetryInput& input, const LogSection& section) {
  if (input.format != LogFormat::kRosBag) return nullptr;
  const BagTopicMap& t = section.topics;
  const MergedTelemetry& b = input.bag;
  nlohmann::json j;
  j["stamp"] = ToString(t.stamp);
  j["frame"] = ToString(t.frame);
  j["clock"] = ToString(t.clock);
  j["heading"] = ToString(t.heading);
  nlohmann::json streams = nlohmann::json::array();
  for (const MergedTelemetry::StreamCount& s : b.streams) streams.push_back({{"stream", s.label}, {"messages", s.messages}});
  j["streams"] = streams;
  j["skipped_leading_rows"] = b.skipped_leading_rows;
  j["removed_trailing_rows"] = b.removed_trailing_rows;
  nlohmann::json gaps = nlohmann::json::array();
  for (const StreamGap& g : b.stream_gaps)
    gaps.push_back({{"stream", g.stream}, {"t_before_s", g.t_before_s}, {"t_after_s", g.t_after_s},
                    {"rows_removed", g.rows_removed}});
  j["stream_gaps"] = gaps;
  return j;
}

}  // namespace roverhm
