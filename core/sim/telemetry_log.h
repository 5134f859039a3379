// TelemetryLog: recorded real-rover telemetry, checked and put on the monitor's sample grid —
// the input of `roverhm monitor` (README "Monitoring recorded telemetry").
//
// Column contract. A log is a TimeSeries (TimeSeries::FromCsv: header "name [unit]") with, by
// their schema names (core/sim/signals.h) or the names a TelemetryColumnMap gives them:
//   required  t [s], heading_meas [rad], speed_meas [m/s], yaw_rate_meas [rad/s],
//             accel_meas [m/s^2], x_meas [m], y_meas [m], v_left [V], v_right [V],
//             target_index, omega_meas_<wheel> [rad/s], current_meas_<wheel> [A]
//             (<wheel> = front-left … rear-right, WheelName order);
//   optional  heading_cmd [rad] and velocity_command [m/s], the inputs of the command-input
//             thresholds (absent: the observer's own commands stand in for them).
// A column's unit is the map's, else the header's, else SI; accepted are the SI unit and, for
// angles, deg (rad) and deg/s (rad/s): value_SI = factor · value. The timeseries.csv of `run`
// is a valid log as it stands. Other columns are ignored; schema rover-block columns present
// (true state, estimates, …) are carried into the monitored series.
//
// Untidy logs (row r counts data rows from 1, the header not included):
//   * time not strictly increasing          → error naming the row and column t;
//   * a NaN or infinite cell in a used column → error naming row and column (the monitor does
//     not interpolate: delete the row, and it is bridged as a dropped sample);
//   * sample period: T = the median of t_{r+1} − t_r; when it differs from the configured
//     T_s the monitor runs at T (a warning says so). Row r sits at grid instant
//     k_r = round((t_r − t_0)/T);
//   * gaps: an interval of (m+1)·T (m ≥ 1 rounded) is m dropped samples; at the missing
//     instants the monitor and the observer still update, on the last row's signals held
//     (zero-order hold, as the rover's own controller holds its voltages); the integrator
//     runs through;
//   * an interval shorter than T/2 (the period varies by more than 50 % outside gaps) → error
//     naming the row.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/sim/monitor_feed.h"
#include "core/sim/time_series.h"

namespace roverhm {

// User names and units of the contract's columns, keyed by the schema name ("heading_meas").
struct TelemetryColumnMap {
  std::map<std::string, std::string> columns;  // schema name → the log's column name
  std::map<std::string, std::string> units;    // schema name → the log's unit ("deg")
};

struct TelemetryLog {
  std::string source;             // file name, for messages
  double t0_s = 0.0;              // time of the first row
  double period_s = 0.0;          // T, median interval
  std::vector<double> t_s;        // per row
  std::vector<long> k;            // per row: grid index round((t − t0)/T), strictly increasing
  std::vector<MonitoredSignals> real;  // per row, SI (target and complete: set by the user)
  bool has_heading_command = false, has_velocity_command = false;
  long dropped_samples = 0;       // grid instants without a row
  int gaps = 0;                   // runs of dropped samples
  double longest_gap_s = 0.0;
  std::vector<std::string> warnings;
  // Schema rover-block columns the log carries (SignalColumn index → values per row, SI).
  std::map<int, std::vector<double>> rover_columns;
  long LastSample() const { return k.empty() ? 0 : k.back(); }
};

// Checks `raw` against the contract and maps it (header comment). `nominal_period_s`: the
// configured T_s (for the warning). Throws std::invalid_argument naming the source, the row
// and the column.
TelemetryLog ReadTelemetryLog(const TimeSeries& raw, const TelemetryColumnMap& map,
                              double nominal_period_s, const std::string& source);

}  // namespace roverhm
