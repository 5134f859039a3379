// TelemetryLog: recorded real-rover telemetry, checked and put on the monitor's sample grid —
// the input of `roverhm monitor` and, through the same grid and column reader, of `roverhm
// identify` (README "Monitoring recorded telemetry"). A log is untrusted input: every value is
// range-checked before it is used or cast, and every size it drives is bounded before anything
// is allocated.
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
// angles, deg (rad) and deg/s (rad/s), for speeds km/h (m/s): value_SI = factor · value. The
// timeseries.csv of `run` is a valid log as it stands. Other columns are ignored; schema
// rover-block columns present (true state, estimates, …) are carried into the monitored series.
// target_index is an integer 0 … number of mission waypoints (= the mission is complete).
//
// The sample grid (MakeLogGrid), from the log's own clock. Rows r = 1 … n (data rows, the
// header not counted) carry times t_r, strictly increasing. The grid is t_k = t_0 + k·T with
// t_0 = t_1, the first row's time whatever its value (an epoch clock is fine: every time the
// monitor reports, a fault onset included, is in the log's clock). Row r is assigned the
// instant k_r nearest to it:
//   1. T_med = median of t_{r+1} − t_r; k'_r = k'_{r−1} + round((t_r − t_{r−1})/T_med) — local
//      increments, so that a biased T_med (dropped rows lengthen some intervals, jitter widens
//      them all) cannot drift over a long log;
//   2. the log's period T_log = the least-squares slope of t_r over k'_r (every row's clock,
//      not the median of some intervals), and k_r = round((t_r − t_0)/T_log), repeated until
//      the k_r no longer change;
//   3. T = the configured sample_period_s when |T_log − T_s| ≤ max(kClockTolerance·T_s,
//      3·SE(T_log)) (a clock within 100 ppm of the configured rate, or one the log's jitter
//      does not tell from it: SE is the fit's standard error; the monitor runs at T_s), else
//      T = T_log and a warning says so.
// A row then sits within T/2 of its instant: ±10 % timestamp jitter (and any up to ±25 %) is
// absorbed. Two rows on one instant (an interval below T/2 after the fit) are an error naming
// the row.
//
// Resampling rule: nearest-row snapping with zero-order hold. The value of every signal at
// instant k is that of the row snapped to k; an instant without a row holds the last row
// before it. Why hold, not interpolation: the rover samples its sensors and holds its voltages
// at its own clock's instants, and timestamp jitter is logging latency, not a different
// sampling time; interpolating would blend two samples into one the rover never measured,
// would smear a fault's step over two samples, would need the row after instant k (the monitor
// is causal), and cannot be applied to target_index, an integer.
//
// Dropped rows and gaps. An interval of (m+1)·T between two rows is m missing instants:
//   * (m+1)·T ≤ gap_s (log.gap_s, default 0.1 s): dropped samples, bridged by the hold (the
//     monitor and the observer still update on the held row; the integrator runs through);
//   * (m+1)·T > gap_s: a gap, listed in LogGrid::gaps (where, how long); the monitor is
//     blanked over it (below);
//   * (m+1)·T > max_gap_s (log.max_gap_s, default 60 s): an error naming the rows (a log that
//     stops for minutes is two logs);
// and the whole grid is at most kMaxLogSamples instants, checked before it is allocated.
//
// Blanking over a gap (LogGrid::instants, LogGrid::blanks). Held across a gap, the last row
// before it is a rover that stopped turning and accelerating while the observer drove on: a
// 0.2 s gap across a waypoint switch alone raised a false alarm (isolated as a gyro fault)
// when gaps were bridged by the hold. So for a gap of missing instants k_a … k_b − 1 (k_b the
// instant of the row after it) and N = ceil(reconverge_s / T) (log.reconverge_s, default 2 s):
//   kGap          k_a ≤ k < k_b: no row; the observer runs on (closed loop: its own guidance
//                 on the last logged target_index; open loop: the last voltages); the monitor
//                 is not updated (no held row enters it: no alarm, no health update);
//   kRestart      k = k_b: the monitor restarts on this row, as at k = 0 (its filters at rest
//                 for these inputs, the vital signals' history forgotten), so that nothing of
//                 the stale rows or of the jump from them to this row stays in its filters;
//   kReconverging k_b < k < k_b + N: the monitor runs on the log's rows but its outputs are
//                 not used yet (the observer, which followed the stale target_index, catches up
//                 with the logged waypoint; the restarted filters converge);
//   kMonitored    every other instant; the monitor resumes at k_b + N, t = t_{k_b} + N·T.
// Blanked instants (all but kMonitored) are inactive for scoring (monitor_active = 0: no alarm
// counts, no time at risk, no isolation), the recorded alarms are 0 and the recorded health
// (H, H_raw, P) holds its last monitored value. Overlapping blanks merge; LogGrid::blanks lists
// each merged interval [first_sample, resume_sample). Why 2 s: the slowest of the default
// monitor's filters is the health low-pass (critically damped, ω_n = π rad/s), whose step error
// (1 + ω_n t)·e^{−ω_n t} is 1.4 % at 2 s; the threshold filters (τ ≤ 0.32 s) and the vital-signal
// smoothing (τ ≤ 0.5 s) are within 2 %; the observer catches up with the logged waypoint too
// (tests/cli/hardening_cli_test.cc, a fault-free serpentine development log, in-sample: no
// false alarm after a 0.22 s gap across the waypoint switch, nor 1.5 s after a 3 s straight one).
//
// Other untidy logs (each an error naming the source, the row and the column):
//   * time not strictly increasing;
//   * a NaN or infinite cell in a used column (the monitor does not interpolate: delete the
//     row, and it is bridged as a dropped sample);
//   * target_index not an integer in 0 … waypoint count.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/sim/monitor_feed.h"
#include "core/sim/time_series.h"

namespace roverhm {

// A log file is read only if it is a regular file of at most this size (a device such as
// /dev/zero or a FIFO would be read until memory runs out).
constexpr uintmax_t kMaxLogFileBytes = uintmax_t{1} << 30;
// The most grid instants a log may span: a run's limit (mission/run_config.h kMaxSampleCount).
constexpr long kMaxLogSamples = 1000000;
// Relative difference of the log's period and the configured one within which the monitor runs
// at the configured period (100 ppm, a crystal clock's tolerance).
constexpr double kClockTolerance = 1e-4;

// The file guard of a log: `path` names a regular file of at most `max_bytes` bytes. Throws
// std::invalid_argument "<path>: ..." naming what was found and `expected` ("a CSV log").
void CheckTelemetryFile(const std::string& path, const std::string& expected, uintmax_t max_bytes);

// The log at `path` as a TimeSeries, after the file guard above. Throws std::invalid_argument
// "<path>: ..." (not a regular file, too large, or the CSV errors of TimeSeries::LoadCsv).
TimeSeries LoadTelemetryCsv(const std::string& path);

// User names and units of the contract's columns, keyed by the schema name ("heading_meas").
struct TelemetryColumnMap {
  std::map<std::string, std::string> columns;  // schema name → the log's column name
  std::map<std::string, std::string> units;    // schema name → the log's unit ("deg")
};

struct TelemetryLogOptions {
  double nominal_period_s = 0.02;  // the configured T_s (sensors.sample_period_s), > 0
  double gap_s = 0.1;              // log.gap_s: longer intervals are gaps, ≥ 0
  double max_gap_s = 60.0;         // log.max_gap_s: longer intervals are an error, ≥ gap_s
  double reconverge_s = 2.0;       // log.reconverge_s: the monitor stays blanked this long
                                   // after the first row after a gap, in (0, 3600]
  int waypoint_count = -1;         // target_index ≤ this; < 0: not checked
  // Throws std::invalid_argument naming the field (log.gap_s, …).
  void Validate() const;
};

// A run of missing instants longer than gap_s (times in the log's clock).
struct LogGap {
  long first_sample = 0;   // first missing instant k
  long samples = 0;        // missing instants
  long row_before = 0;     // the rows around it (counted from 1)
  double t_before_s = 0;   // time of the row before and of the row after
  double t_after_s = 0;
  double DurationS() const { return t_after_s - t_before_s; }
};

// What the monitor does at a grid instant (header comment, "Blanking over a gap").
enum class LogInstant : uint8_t { kMonitored, kGap, kRestart, kReconverging };

// A merged interval of blanked instants [first_sample, resume_sample) (times in the log's clock).
struct LogBlank {
  long first_sample = 0;   // the first missing instant of its first gap
  long resume_sample = 0;  // the first monitored instant again (= Samples(): to the log's end)
  long gaps = 0;           // gaps it covers
  double t_start_s = 0;    // TimeOf(first_sample)
  double t_resume_s = 0;   // TimeOf(resume_sample)
  bool resumed = true;     // false: the log ends inside it
  long Samples() const { return resume_sample - first_sample; }
};

struct LogGrid {
  double t0_s = 0.0;              // the first row's time
  double period_s = 0.0;          // T of the grid
  double log_period_s = 0.0;      // T_log, the log's own period (least-squares fit)
  std::vector<long> k;            // per row: its instant, strictly increasing, k[0] = 0
  std::vector<LogInstant> instants;  // per instant (header comment)
  std::vector<LogGap> gaps;
  std::vector<LogBlank> blanks;   // the blanked intervals, merged, in order
  long dropped_samples = 0;       // instants without a row, bridged (outside gaps)
  double max_offset_s = 0.0;      // max |t_r − t_{k_r}|: the jitter the snapping absorbed
  std::vector<std::string> warnings;
  long Samples() const { return k.empty() ? 0 : k.back() + 1; }
  double TimeOf(long sample) const { return t0_s + static_cast<double>(sample) * period_s; }
  long GapSamples() const;        // instants inside gaps
  long BlankedSamples() const;    // instants inside blanks
  bool Blanked(long sample) const { return instants[static_cast<size_t>(sample)] != LogInstant::kMonitored; }
};

// The grid of the header comment for the times `t_s` (finite, per row). `t_label` names the
// time column in messages. Throws std::invalid_argument naming source, row and column.
LogGrid MakeLogGrid(const std::vector<double>& t_s, const TelemetryLogOptions& options,
                    const std::string& source, const std::string& t_label = "t");

// One column of the contract, in SI, every cell finite. `schema` is its schema name, `si` the
// SI unit ("" for none). Absent and !required: an empty vector. Throws std::invalid_argument
// naming the source, the column and (for a bad cell) the row.
std::vector<double> ReadLogColumn(const TimeSeries& raw, const TelemetryColumnMap& map,
                                  const std::string& schema, const std::string& si, bool required,
                                  const std::string& source);
// The log's name of the contract column `schema` (the map's, else the schema name).
std::string LogColumnName(const TelemetryColumnMap& map, const std::string& schema);

struct TelemetryLog {
  std::string source;             // file name, for messages
  LogGrid grid;                   // the sample grid, gaps and the per-instant valid flag
  double t0_s = 0.0;              // = grid.t0_s
  double period_s = 0.0;          // = grid.period_s
  std::vector<double> t_s;        // per row, the log's clock
  std::vector<long> k;            // = grid.k
  std::vector<MonitoredSignals> real;  // per row, SI (target and complete: set by the user)
  bool has_heading_command = false, has_velocity_command = false;
  std::vector<std::string> warnings;
  // Schema rover-block columns the log carries (SignalColumn index → values per row, SI).
  std::map<int, std::vector<double>> rover_columns;
  long LastSample() const { return k.empty() ? 0 : k.back(); }
};

// Checks `raw` against the contract and maps it (header comment). Throws
// std::invalid_argument naming the source, the row and the column.
TelemetryLog ReadTelemetryLog(const TimeSeries& raw, const TelemetryColumnMap& map,
                              const TelemetryLogOptions& options, const std::string& source);

// A time as the log's error messages give it: 12 significant digits and " s" (an epoch
// timestamp stays exact to the microsecond).
std::string LogSeconds(double t_s);

}  // namespace roverhm
