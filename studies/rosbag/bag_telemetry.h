// ReadBagTelemetry: a ROS 1 bag (rosbag format 2.0, read through librosbag_storage) as a
// telemetry log — the topics and fields that `log.topics` (core/sim/bag_topics.h) maps, decoded
// into TelemetryStreams in roverhm's frames and SI units and merged onto the rows of the clock
// topic (core/sim/telemetry_streams.h), so that `monitor` and `identify` read the result as they
// read a CSV log (README "ROS bag telemetry").
//
// This header includes no ROS header: the reader is the library roverhm_rosbag, built only when
// the Debian packages are found at configure time (cmake/FindRosbagStorage.cmake), and nothing
// else in the build sees ROS.
//
// A bag is untrusted input: its path must be a regular file; each mapped topic must exist with
// the message type the map names and the message definition (MD5) this reader was built with,
// and holds at most kMaxBagTopicMessages messages (read from the bag's index before any message
// is); a field a message lacks (a joint without a velocity, a command array too short), a zero
// header stamp under stamp: header and a non-finite value are errors naming the topic, the
// message (counted from 1) and its time. Every error is a std::invalid_argument "<path>: ..."
// (exit code 1), librosbag's own (not a bag, unindexed, truncated) included.
#pragma once

#include <string>

#include "core/sim/bag_topics.h"
#include "core/sim/telemetry_streams.h"

namespace roverhm {

// Most messages read from one topic: ten per sample instant of the longest log (an IMU at 500 Hz
// on the 50 Hz grid of a log that spans kMaxLogSamples instants).
constexpr long kMaxBagTopicMessages = 10 * kMaxLogSamples;

// The telemetry of the bag at `path` (header comment); `options` gives the grid (the configured
// sample period, gap_s, max_gap_s). The series has the contract's schema names and SI units, so
// it is read with an empty TelemetryColumnMap.
MergedTelemetry ReadBagTelemetry(const std::string& path, const BagTopicMap& topics,
                                 const TelemetryLogOptions& options);

}  // namespace roverhm
