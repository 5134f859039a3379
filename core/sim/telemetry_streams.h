// TelemetryStreams: telemetry recorded as separate timed streams — the topics of a ROS bag, each
// at its own rate — merged into the rows of one log: a TimeSeries in the column contract of
// core/sim/telemetry_log.h, which ReadTelemetryLog (`monitor`) and DriveLogFromSeries
// (`identify`) then read exactly as they read a CSV log (README "ROS bag telemetry").
//
// A stream s has messages m = 1 … n_s at times t_{s,m} (strictly increasing, the log's clock)
// and supplies some columns of the contract (the IMU: yaw_rate_meas, accel_meas; a wheel's
// joint state: omega_meas_<wheel>, current_meas_<wheel>; …).
//
// Rows: one stream is the clock (the command topic by default: the rover's controller holds its
// voltages at its own sample instants). Its messages are the rows, put on the sample grid by the
// CSV rule (MakeLogGrid: t_k = t_0 + k·T from the clock's own times, jitter snapped to the
// nearest instant, dropped rows bridged by hold, gaps, the period fit). Every other stream is
// snapped to the same instants with the grid's fitted period T_log,
//     k_{s,m} = round((t_{s,m} − t_0) / T_log),
// and its value at a row on instant k is that of its newest message with k_{s,m} ≤ k: the same
// nearest-instant snapping with zero-order hold as the CSV rule. A stream at the clock's rate
// gives the message of the row's instant, a slower one is held, a faster one (an IMU at 200 Hz
// on a 50 Hz grid) gives its newest message of the instant. Why not interpolate: as for CSV
// logs (telemetry_log.h), the hold keeps the samples the rover measured and stays causal.
//
// The first row (t_0): the first clock message at whose instant every stream has delivered a
// message (t_0 = the first message used; earlier clock messages are skipped and counted).
//
// Gaps of a stream: two consecutive messages on instants a < b with (b − a)·T > gap_s leave the
// stream unknown on the instants between, so the clock rows strictly between are removed — the
// log then has a gap there, reported, blanked and refused exactly as a CSV log with those rows
// missing; (b − a)·T > max_gap_s is an error naming the stream. A shorter interval is the
// stream's dropped samples, bridged by the hold. A stream whose last message is more than gap_s
// before the clock's last row ends the log there (the later rows are removed, with a warning).
//
// Errors (std::invalid_argument naming the source, the stream, the message counted from 1 and
// its time): a stream without messages, times not strictly increasing, a non-finite value, a
// stream that starts after the clock's last message, and the grid errors of MakeLogGrid.
#pragma once

#include <string>
#include <vector>

#include "core/sim/telemetry_log.h"
#include "core/sim/time_series.h"

namespace roverhm {

struct TelemetryStream {
  std::string label;                 // for messages and reports: "topic '/imu/data' (sensor_msgs/Imu)"
  std::vector<std::string> columns;  // contract columns it supplies (core/sim/telemetry_log.h)
  std::vector<std::string> units;    // their units, SI (same length as columns)
  std::vector<double> t_s;           // per message, the log's clock
  std::vector<double> values;        // per message, columns.size() values, row-major
  size_t Messages() const { return t_s.size(); }
  double Value(size_t message, size_t column) const { return values[message * columns.size() + column]; }
};

// Clock rows a stream's gap removed.
struct StreamGap {
  std::string stream;      // TelemetryStream::label
  double t_before_s = 0;   // the stream's messages around the gap
  double t_after_s = 0;
  long rows_removed = 0;   // clock rows strictly between
};

struct MergedTelemetry {
  TimeSeries series;                   // "t [s]" and every stream's columns, one row per clock row kept
  long skipped_leading_rows = 0;       // clock messages before the first row (some stream not yet started)
  long removed_trailing_rows = 0;      // clock rows after a stream ended
  std::vector<StreamGap> stream_gaps;  // the other streams' gaps (the clock's own are the grid's)
  std::vector<std::string> warnings;
  struct StreamCount {
    std::string label;
    long messages = 0;
  };
  std::vector<StreamCount> streams;    // per stream, in input order
};

// Merges `streams` on the rows of streams[clock] (header comment); `options` gives the grid
// (nominal period, gap_s, max_gap_s). Columns must be distinct over all streams and must not be
// "t". Throws std::invalid_argument "<source>: <stream label>: message m (t = … s): …".
MergedTelemetry MergeTelemetryStreams(const std::vector<TelemetryStream>& streams, size_t clock,
                                      const TelemetryLogOptions& options, const std::string& source);

}  // namespace roverhm
