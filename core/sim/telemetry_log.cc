#include "core/sim/telemetry_log.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

namespace {

struct Used {
  int col = -1;          // column in the raw series
  double factor = 1.0;   // to SI
  std::string label;     // the log's name, for messages
};

std::string Where(const std::string& source, long row, const std::string& column) {
  std::ostringstream os;
  os << source << ": row " << row << ", column '" << column << "'";
  return os.str();
}

double UnitFactor(const std::string& source, const std::string& schema, const std::string& log_name,
                  const std::string& unit, const std::string& si) {
  if (unit.empty() || unit == si) return 1.0;
  if (si == "rad" && (unit == "deg" || unit == "degree" || unit == "degrees")) return DegToRad(1.0);
  if (si == "rad/s" && unit == "deg/s") return DegToRad(1.0);
  if (si == "m/s" && (unit == "km/h" || unit == "kph")) return 1.0 / 3.6;
  std::string allowed = si.empty() ? "no unit" : si;
  if (si == "rad") allowed += " or deg";
  if (si == "rad/s") allowed += " or deg/s";
  if (si == "m/s") allowed += " or km/h";
  throw std::invalid_argument(source + ": column '" + log_name + "' (" + schema + "): unit '" + unit +
                              "' is not supported (expected " + allowed + ")");
}

// Locates the contract column `schema` (unit `si`) in `raw`; col = -1 when absent and optional.
Used Locate(const TimeSeries& raw, const TelemetryColumnMap& map, const std::string& schema,
            const std::string& si, bool required, const std::string& source) {
  Used u;
  u.label = LogColumnName(map, schema);
  u.col = raw.Find(u.label);
  if (u.col < 0) {
    if (required)
      throw std::invalid_argument(source + ": no column '" + u.label + "'" +
                                  (u.label != schema ? " (mapped from " + schema + ")" : "") +
                                  ": the log needs " + schema + (si.empty() ? "" : " [" + si + "]") +
                                  " (README \"Monitoring recorded telemetry\")");
    return u;
  }
  const auto ut = map.units.find(schema);
  const std::string unit = ut != map.units.end() ? ut->second : raw.units()[static_cast<size_t>(u.col)];
  u.factor = UnitFactor(source, schema, u.label, unit, si);
  return u;
}

std::vector<double> Values(const TimeSeries& raw, const Used& u, const std::string& source) {
  std::vector<double> v(static_cast<size_t>(raw.RowCount()));
  for (long r = 0; r < raw.RowCount(); ++r) {
    const double x = raw.At(r, u.col);
    if (!std::isfinite(x))
      throw std::invalid_argument(Where(source, r + 1, u.label) + ": " + (std::isnan(x) ? "NaN" : "infinite value") +
                                  " (the monitor does not interpolate missing values; delete the "
                                  "row and it is bridged as a dropped sample)");
    v[static_cast<size_t>(r)] = u.factor * x;
  }
  return v;
}


// Instants of every row for the period `period_s` (global rounding from t_0); false when two
// rows land on one instant (the first such row in `clash`).
bool AssignInstants(const std::vector<double>& t, double period_s, std::vector<long>& k, size_t& clash) {
  for (size_t r = 0; r < t.size(); ++r) {
    k[r] = std::lround((t[r] - t[0]) / period_s);
    if (r > 0 && k[r] <= k[r - 1]) {
      clash = r;
      return false;
    }
  }
  return true;
}

// Least-squares slope of t over k, and its standard error (from the residual scatter: the
// timestamp jitter).
struct PeriodFit {
  double slope_s = 0.0, standard_error_s = 0.0;
};
PeriodFit FitPeriod(const std::vector<double>& t, const std::vector<long>& k) {
  const double n = static_cast<double>(t.size());
  double mk = 0, mt = 0;
  for (size_t r = 0; r < t.size(); ++r) {
    mk += static_cast<double>(k[r]);
    mt += t[r] - t[0];
  }
  mk /= n;
  mt /= n;
  double skk = 0, skt = 0;
  for (size_t r = 0; r < t.size(); ++r) {
    const double dk = static_cast<double>(k[r]) - mk;
    skk += dk * dk;
    skt += dk * (t[r] - t[0] - mt);
  }
  PeriodFit f;
  f.slope_s = skt / skk;
  double ss = 0;
  for (size_t r = 0; r < t.size(); ++r) {
    const double e = t[r] - t[0] - mt - f.slope_s * (static_cast<double>(k[r]) - mk);
    ss += e * e;
  }
  f.standard_error_s = t.size() > 2 ? std::sqrt(ss / (n - 2) / skk) : 0.0;
  return f;
}

}  // namespace

void CheckTelemetryFile(const std::string& path, const std::string& expected, uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw std::invalid_argument(path + ": no such file");
  if (fs::is_directory(st)) throw std::invalid_argument(path + ": is a directory, expected " + expected);
  if (!fs::is_regular_file(st))
    throw std::invalid_argument(path + ": is not a regular file (a device, FIFO or socket), expected " + expected);
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) throw std::invalid_argument(path + ": cannot read the file size: " + ec.message());
  if (size > max_bytes)
    throw std::invalid_argument(path + ": " + std::to_string(size) + " bytes is larger than the limit of " +
                                std::to_string(max_bytes) + " bytes for " + expected);
}

TimeSeries LoadTelemetryCsv(const std::string& path) {
  CheckTelemetryFile(path, "a CSV log", kMaxLogFileBytes);
  return TimeSeries::LoadCsv(path);
}

void TelemetryLogOptions::Validate() const {
  auto fail = [](const std::string& field, double v, const std::string& allowed) {
    std::ostringstream os;
    os << field << " = " << v << " is invalid (allowed: " << allowed << ")";
    throw std::invalid_argument(os.str());
  };
  if (!(nominal_period_s > 0) || !std::isfinite(nominal_period_s))
    fail("sensors.sample_period_s", nominal_period_s, "finite > 0");
  if (!(gap_s >= 0) || !std::isfinite(gap_s)) fail("log.gap_s", gap_s, "finite >= 0");
  if (!(max_gap_s >= gap_s) || !std::isfinite(max_gap_s)) fail("log.max_gap_s", max_gap_s, "finite >= log.gap_s");
  if (!(reconverge_s > 0 && reconverge_s <= 3600)) fail("log.reconverge_s", reconverge_s, "0 < value <= 3600");
}

long LogGrid::GapSamples() const {
  long n = 0;
  for (const LogGap& g : gaps) n += g.samples;
  return n;
}

long LogGrid::BlankedSamples() const {
  long n = 0;
  for (const LogBlank& b : blanks) n += b.Samples();
  return n;
}

std::string LogColumnName(const TelemetryColumnMap& map, const std::string& schema) {
  const auto it = map.columns.find(schema);
  return it != map.columns.end() ? it->second : schema;
}

std::vector<double> ReadLogColumn(const TimeSeries& raw, const TelemetryColumnMap& map,
                                  const std::string& schema, const std::string& si, bool required,
                                  const std::string& source) {
  const Used u = Locate(raw, map, schema, si, required, source);
  if (u.col < 0) return {};
  return Values(raw, u, source);
}

LogGrid MakeLogGrid(const std::vector<double>& t, const TelemetryLogOptions& o, const std::string& source,
                    const std::string& t_label) {
  o.Validate();
  const size_t n = t.size();
  if (n < 2)
    throw std::invalid_argument(source + ": the log has " + std::to_string(n) + " rows (at least 2 are needed)");
  std::vector<double> dt(n - 1);
  for (size_t r = 1; r < n; ++r) {
    if (!(t[r] > t[r - 1])) {
      std::ostringstream os;
      os << Where(source, static_cast<long>(r) + 1, t_label) << ": time " << LogSeconds(t[r])
         << " is not after the previous row's " << LogSeconds(t[r - 1]) << " (time must increase strictly)";
      throw std::invalid_argument(os.str());
    }
    dt[r - 1] = t[r] - t[r - 1];
    if (dt[r - 1] > o.max_gap_s) {
      std::ostringstream os;
      os << Where(source, static_cast<long>(r) + 1, t_label) << ": gap of " << LogSeconds(dt[r - 1])
         << " after the previous row (t = " << LogSeconds(t[r - 1]) << ") is longer than log.max_gap_s = "
         << o.max_gap_s << " s: the monitor cannot bridge it (split the log at the gap, or raise log.max_gap_s)";
      throw std::invalid_argument(os.str());
    }
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  // Bounded before any instant is computed or allocated: the span in periods of the median.
  const double span_samples = (t[n - 1] - t[0]) / median;
  if (!(span_samples < static_cast<double>(kMaxLogSamples))) {
    std::ostringstream os;
    os << source << ": column '" << t_label << "' spans " << LogSeconds(t[n - 1] - t[0]) << " at a period of "
       << LogSeconds(median) << ": " << span_samples << " sample instants, more than the limit of " << kMaxLogSamples;
    throw std::invalid_argument(os.str());
  }
  LogGrid g;
  g.t0_s = t[0];
  g.k.assign(n, 0);
  // 1. Local increments on the median (no drift).
  for (size_t r = 1; r < n; ++r) {
    const long m = std::lround(dt[r - 1] / median);
    if (m < 1) {
      std::ostringstream os;
      os << Where(source, static_cast<long>(r) + 1, t_label) << ": interval " << LogSeconds(dt[r - 1])
         << " after the previous row is less than half the log's period " << LogSeconds(median)
         << ": two rows on one sample instant (timestamp jitter above +-25 % of the period)";
      throw std::invalid_argument(os.str());
    }
    g.k[r] = g.k[r - 1] + m;
  }
  // 2. The log's own period, every row's clock, then global rounding until stable.
  PeriodFit fit = FitPeriod(t, g.k);
  g.log_period_s = fit.slope_s;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<long> k(n);
    size_t clash = 0;
    if (!AssignInstants(t, g.log_period_s, k, clash)) {
      std::ostringstream os;
      os << Where(source, static_cast<long>(clash) + 1, t_label) << ": rows " << clash << " and " << clash + 1
         << " (t = " << LogSeconds(t[clash - 1]) << ", " << LogSeconds(t[clash]) << ") fall on one sample instant of the "
         << "log's period " << LogSeconds(g.log_period_s) << " (timestamp jitter above +-25 % of the period)";
      throw std::invalid_argument(os.str());
    }
    const bool same = k == g.k;
    g.k = std::move(k);
    if (same) break;
    fit = FitPeriod(t, g.k);
    g.log_period_s = fit.slope_s;
  }
  // 3. The grid's period: the configured one unless the log's clock is distinguishably other
  // (beyond the clock tolerance and beyond 3 standard errors of the fit: a short jittered log
  // does not determine its period to 100 ppm).
  const double tolerance = std::max(kClockTolerance * o.nominal_period_s, 3.0 * fit.standard_error_s);
  if (std::abs(g.log_period_s - o.nominal_period_s) <= tolerance) {
    g.period_s = o.nominal_period_s;
  } else {
    g.period_s = g.log_period_s;
    std::ostringstream os;
    os << source << ": the log's sample period (least-squares fit of its clock) is " << g.log_period_s
       << " s, not the configured sample_period_s = " << o.nominal_period_s << " s; the monitor runs at "
       << g.log_period_s << " s";
    g.warnings.push_back(os.str());
  }
  for (size_t r = 0; r < n; ++r)
    g.max_offset_s = std::max(g.max_offset_s, std::abs(t[r] - (t[0] + static_cast<double>(g.k[r]) * g.log_period_s)));
  // Dropped samples and gaps.
  const long samples = g.Samples();
  g.instants.assign(static_cast<size_t>(samples), LogInstant::kMonitored);
  // N = ceil(reconverge_s / T) ≥ 1 (the 1e-9 keeps a whole number of periods from rounding up).
  const long reconverge = std::max(1L, static_cast<long>(std::ceil(o.reconverge_s / g.period_s - 1e-9)));
  for (size_t r = 1; r < n; ++r) {
    const long missing = g.k[r] - g.k[r - 1] - 1;
    if (missing <= 0) continue;
    if (static_cast<double>(missing + 1) * g.period_s <= o.gap_s * (1 + 1e-9)) {
      g.dropped_samples += missing;
      continue;
    }
    LogGap gap;
    gap.first_sample = g.k[r - 1] + 1;
    gap.samples = missing;
    gap.row_before = static_cast<long>(r);
    gap.t_before_s = t[r - 1];
    gap.t_after_s = t[r];
    g.gaps.push_back(gap);
    // In order of the gaps, so that a later gap overwrites the re-convergence of an earlier one.
    const auto at = [&](long k) { return g.instants.begin() + k; };
    std::fill(at(gap.first_sample), at(g.k[r]), LogInstant::kGap);
    g.instants[static_cast<size_t>(g.k[r])] = LogInstant::kRestart;
    std::fill(at(g.k[r] + 1), at(std::min(samples, g.k[r] + reconverge)), LogInstant::kReconverging);
  }
  for (long k = 0; k < samples;) {
    if (!g.Blanked(k)) {
      ++k;
      continue;
    }
    LogBlank b;
    b.first_sample = k;
    for (; k < samples && g.Blanked(k); ++k) b.gaps += g.instants[static_cast<size_t>(k)] == LogInstant::kRestart;
    b.resume_sample = k;
    b.resumed = k < samples;
    b.t_start_s = g.TimeOf(b.first_sample);
    b.t_resume_s = g.TimeOf(b.resume_sample);
    g.blanks.push_back(b);
  }
  return g;
}

TelemetryLog ReadTelemetryLog(const TimeSeries& raw, const TelemetryColumnMap& map,
                              const TelemetryLogOptions& options, const std::string& source) {
  for (const auto& [schema, name] : map.columns) {
    bool known = false;
    for (const SignalColumn& c : SignalColumns(false, true)) known |= c.name == schema;
    if (!known)
      throw std::invalid_argument(source + ": log.columns." + schema + ": not a column of the "
                                  "time-series schema (README \"Time series columns\")");
  }
  auto column = [&](const std::string& schema, const std::string& si, bool required = true) {
    return ReadLogColumn(raw, map, schema, si, required, source);
  };
  auto spec = [](Signal s) { return std::string(Spec(s).unit); };
  const std::vector<double> t = column("t", "s");
  const std::vector<double> heading = column("heading_meas", spec(Signal::kHeadingMeasured));
  const std::vector<double> speed = column("speed_meas", spec(Signal::kSpeedMeasured));
  const std::vector<double> yaw_rate = column("yaw_rate_meas", spec(Signal::kYawRateMeasured));
  const std::vector<double> accel = column("accel_meas", spec(Signal::kAccelMeasured));
  const std::vector<double> xm = column("x_meas", "m"), ym = column("y_meas", "m");
  const std::vector<double> vl = column("v_left", "V"), vr = column("v_right", "V");
  const std::vector<double> target = column("target_index", "");
  const std::vector<double> hcmd = column("heading_cmd", "rad", false);
  const std::vector<double> vcmd = column("velocity_command", "m/s", false);
  std::array<std::vector<double>, kWheelCount> omega, current;
  for (int w = 0; w < kWheelCount; ++w) {
    omega[w] = column(ColumnName(Signal::kWheelSpeedMeasured, w), "rad/s");
    current[w] = column(ColumnName(Signal::kMotorCurrentMeasured, w), "A");
  }

  TelemetryLog log;
  log.source = source;
  log.grid = MakeLogGrid(t, options, source, LogColumnName(map, "t"));
  log.t0_s = log.grid.t0_s;
  log.period_s = log.grid.period_s;
  log.k = log.grid.k;
  log.t_s = t;
  log.warnings = log.grid.warnings;
  log.has_heading_command = !hcmd.empty();
  log.has_velocity_command = !vcmd.empty();
  // target_index: an integer, range-checked before the cast (the largest value the mission
  // allows is its waypoint count, "complete"; unchecked, at most INT_MAX).
  const double target_max = options.waypoint_count >= 0 ? options.waypoint_count : static_cast<double>(INT_MAX);
  const size_t n = t.size();
  log.real.reserve(n);
  for (size_t r = 0; r < n; ++r) {
    const double ti = target[r];
    if (ti < 0 || ti != std::floor(ti) || ti > target_max) {
      std::ostringstream os;
      os.precision(17);
      os << Where(source, static_cast<long>(r) + 1, LogColumnName(map, "target_index")) << ": target_index = " << ti
         << " is not an integer in 0 .. " << target_max
         << (options.waypoint_count >= 0 ? " (the mission's waypoint count; = " + std::to_string(options.waypoint_count) +
                                               " means the mission is complete)"
                                         : "");
      throw std::invalid_argument(os.str());
    }
    MonitoredSignals s;
    Measurement& m = s.measurement;
    m.t_s = t[r];
    m.heading_rad = heading[r];
    m.speed_m_s = speed[r];
    m.yaw_rate_rad_s = yaw_rate[r];
    m.forward_accel_m_s2 = accel[r];
    m.x_m = xm[r];
    m.y_m = ym[r];
    for (int w = 0; w < kWheelCount; ++w) {
      m.wheel_speed_rad_s[static_cast<size_t>(w)] = omega[w][r];
      m.motor_current_A[static_cast<size_t>(w)] = current[w][r];
    }
    s.v_left_V = vl[r];
    s.v_right_V = vr[r];
    s.target_index = static_cast<int>(ti);
    if (!hcmd.empty()) s.heading_command_rad = hcmd[r];
    if (!vcmd.empty()) s.velocity_command_m_s = vcmd[r];
    log.real.push_back(s);
  }
  // Rover-block schema columns carried through (those the log holds under their schema name or
  // a mapped one; angles converted like the contract's columns). NaN cells stay NaN: these
  // columns are not read by the monitor.
  const std::vector<SignalColumn> cols = SignalColumns(false, false);
  for (size_t i = 0; i < cols.size(); ++i) {
    const Used u = Locate(raw, map, cols[i].name, cols[i].unit, false, source);
    if (u.col < 0) continue;
    std::vector<double> v(n);
    for (size_t r = 0; r < n; ++r) v[r] = u.factor * raw.At(static_cast<long>(r), u.col);
    log.rover_columns[static_cast<int>(i)] = std::move(v);
  }
  return log;
}

std::string LogSeconds(double t_s) {
  std::ostringstream os;
  os.precision(12);
  os << t_s << " s";
  return os.str();
}

}  // namespace roverhm
