// The telemetry input of `monitor` and `identify`: a CSV log (core/sim/telemetry_log.h) or a
// ROS 1 bag (studies/rosbag/bag_telemetry.h), and the `log:` section of their configs that says
// how to read it (README "Monitoring recorded telemetry", "ROS bag telemetry").
//
// Which reader: a file whose first bytes are a bag's magic ("#ROSBAG V") is a bag, whatever
// its name; so is a file named *.bag (a bag reader error then says what it is not). Every other
// file is read as CSV. A bag needs the ROS bag reader of the build (the library roverhm_rosbag,
// built when the Debian packages of scripts/install_deps.sh are found at configure time); a
// build without it refuses a bag with a message saying so (exit 1).
//
//   log:
//     gap_s: 0.1        a longer interval between two rows is a gap (s, default 0.1)
//     max_gap_s: 60     a longer interval is an error (s, default 60)
//     columns: {...}    CSV only: schema name → the log's column name
//     units: {...}      CSV only: schema name → the log's unit
//     topics: {...}     bags only: topics and fields (core/sim/bag_topics.h)
// A CSV log ignores `topics`, a bag `columns` and `units` (one config may serve both).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/config/yaml_reader.h"
#include "core/sim/bag_topics.h"
#include "core/sim/telemetry_log.h"
#include "core/sim/telemetry_streams.h"

namespace roverhm {

// The `log:` section of a config: column names and units (CSV), topics (bags), and the grid's
// gap limits (log.gap_s, log.max_gap_s; core/sim/telemetry_log.h).
struct LogSection {
  TelemetryColumnMap map;
  BagTopicMap topics;
  TelemetryLogOptions options;  // nominal_period_s and waypoint_count: set from the run config
};

// Reads root's `log:` section into `out` (keys present change, others keep their value) and
// accepts the key. Throws ConfigError with file:line.
void ReadLogSection(YamlMap& root, LogSection& out);

enum class LogFormat { kCsv, kRosBag };
const char* ToString(LogFormat f);  // "csv" | "rosbag"
// The reader for `path` (header comment). Reads at most the first 16 bytes, of a regular file
// only (anything else goes by its name, and its reader's file guard refuses it).
LogFormat DetectLogFormat(const std::string& path);
// Whether this build has the ROS bag reader.
bool RosBagReaderAvailable();

// A log read for the telemetry readers of core: the series in the contract's layout, the column
// map to read it with (the section's for CSV, none for a bag: its series has the schema names),
// and for a bag what the merge did.
struct TelemetryInput {
  LogFormat format = LogFormat::kCsv;
  TimeSeries series;
  TelemetryColumnMap map;
  MergedTelemetry bag;  // format == kRosBag: the merge report (bag.series is moved to `series`)
  std::vector<std::string> warnings;
};

// Reads `path` with the reader DetectLogFormat names. Throws std::invalid_argument "<path>: ..."
// (the readers' errors; a bag in a build without the reader).
TelemetryInput LoadTelemetryInput(const std::string& path, const LogSection& section);

// The bag's reading for summary.json: stamp, frame, clock and heading source, per topic its
// label and message count, skipped and removed rows, the other topics' gaps. Null for CSV.
nlohmann::json BagInputJson(const TelemetryInput& input, const LogSection& section);

}  // namespace roverhm
