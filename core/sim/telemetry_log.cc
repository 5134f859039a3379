#include "core/sim/telemetry_log.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

namespace {

struct Used {
  int col = -1;          // column in the raw series
  double factor = 1.0;   // to SI
  std::string label;     // "heading (deg)" for messages: the log's name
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
  std::string allowed = si.empty() ? "no unit" : si;
  if (si == "rad") allowed += " or deg";
  if (si == "rad/s") allowed += " or deg/s";
  throw std::invalid_argument(source + ": column '" + log_name + "' (" + schema + "): unit '" + unit +
                              "' is not supported (expected " + allowed + ")");
}

}  // namespace

TelemetryLog ReadTelemetryLog(const TimeSeries& raw, const TelemetryColumnMap& map,
                              double nominal_period_s, const std::string& source) {
  for (const auto& [schema, name] : map.columns) {
    bool known = false;
    for (const SignalColumn& c : SignalColumns(false, true)) known |= c.name == schema;
    if (!known)
      throw std::invalid_argument(source + ": log.columns." + schema + ": not a column of the "
                                  "time-series schema (README \"Time series columns\")");
  }
  auto locate = [&](const std::string& schema, const std::string& si, bool required) {
    Used u;
    const auto it = map.columns.find(schema);
    u.label = it != map.columns.end() ? it->second : schema;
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
  };
  auto spec = [](Signal s) { return std::string(Spec(s).unit); };
  const Used t = locate("t", "s", true);
  const Used heading = locate("heading_meas", spec(Signal::kHeadingMeasured), true);
  const Used speed = locate("speed_meas", spec(Signal::kSpeedMeasured), true);
  const Used yaw_rate = locate("yaw_rate_meas", spec(Signal::kYawRateMeasured), true);
  const Used accel = locate("accel_meas", spec(Signal::kAccelMeasured), true);
  const Used xm = locate("x_meas", "m", true), ym = locate("y_meas", "m", true);
  const Used vl = locate("v_left", "V", true), vr = locate("v_right", "V", true);
  const Used target = locate("target_index", "", true);
  const Used hcmd = locate("heading_cmd", "rad", false);
  const Used vcmd = locate("velocity_command", "m/s", false);
  std::array<Used, kWheelCount> omega, current;
  for (int w = 0; w < kWheelCount; ++w) {
    omega[w] = locate(ColumnName(Signal::kWheelSpeedMeasured, w), "rad/s", true);
    current[w] = locate(ColumnName(Signal::kMotorCurrentMeasured, w), "A", true);
  }

  const long n = raw.RowCount();
  if (n < 2) throw std::invalid_argument(source + ": the log has " + std::to_string(n) +
                                         " rows (at least 2 are needed)");
  TelemetryLog log;
  log.source = source;
  log.has_heading_command = hcmd.col >= 0;
  log.has_velocity_command = vcmd.col >= 0;
  std::vector<const Used*> used = {&t, &heading, &speed, &yaw_rate, &accel, &xm, &ym, &vl, &vr, &target};
  if (hcmd.col >= 0) used.push_back(&hcmd);
  if (vcmd.col >= 0) used.push_back(&vcmd);
  for (int w = 0; w < kWheelCount; ++w) {
    used.push_back(&omega[w]);
    used.push_back(&current[w]);
  }
  auto value = [&](long r, const Used& u) { return u.factor * raw.At(r, u.col); };
  for (long r = 0; r < n; ++r)
    for (const Used* u : used)
      if (!std::isfinite(raw.At(r, u->col)))
        throw std::invalid_argument(Where(source, r + 1, u->label) + ": " +
                                    (std::isnan(raw.At(r, u->col)) ? "NaN" : "infinite value") +
                                    " (the monitor does not interpolate missing values; delete the "
                                    "row and it is bridged as a dropped sample)");
  std::vector<double> dt;
  for (long r = 1; r < n; ++r) {
    const double a = value(r - 1, t), b = value(r, t);
    if (!(b > a)) {
      std::ostringstream os;
      os << Where(source, r + 1, t.label) << ": time " << b << " s is not after the previous row's "
         << a << " s (time must increase strictly)";
      throw std::invalid_argument(os.str());
    }
    dt.push_back(b - a);
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  log.period_s = sorted[sorted.size() / 2];
  log.t0_s = value(0, t);
  // Within 1 ppm (rounding of the logged times) the configured period is the log's.
  if (std::abs(log.period_s - nominal_period_s) <= 1e-6 * nominal_period_s) {
    log.period_s = nominal_period_s;
  } else {
    std::ostringstream os;
    os << source << ": the log's sample period (median interval) is " << log.period_s
       << " s, not the configured sample_period_s = " << nominal_period_s
       << " s; the monitor runs at " << log.period_s << " s";
    log.warnings.push_back(os.str());
  }
  for (long r = 0; r < n; ++r) {
    const double tr = value(r, t);
    const long k = std::lround((tr - log.t0_s) / log.period_s);
    if (r > 0) {
      const double d = dt[static_cast<size_t>(r - 1)];
      if (d < 0.5 * log.period_s || k <= log.k.back()) {
        std::ostringstream os;
        os << Where(source, r + 1, t.label) << ": interval " << d << " s after the previous row is "
           << "less than half the log's period " << log.period_s
           << " s (the sample period varies by more than 50 %)";
        throw std::invalid_argument(os.str());
      }
      const long missing = k - log.k.back() - 1;
      if (missing > 0) {
        log.dropped_samples += missing;
        ++log.gaps;
        log.longest_gap_s = std::max(log.longest_gap_s, missing * log.period_s);
      }
    }
    log.t_s.push_back(tr);
    log.k.push_back(k);
    MonitoredSignals s;
    Measurement& m = s.measurement;
    m.t_s = tr;
    m.heading_rad = value(r, heading);
    m.speed_m_s = value(r, speed);
    m.yaw_rate_rad_s = value(r, yaw_rate);
    m.forward_accel_m_s2 = value(r, accel);
    m.x_m = value(r, xm);
    m.y_m = value(r, ym);
    for (int w = 0; w < kWheelCount; ++w) {
      m.wheel_speed_rad_s[static_cast<size_t>(w)] = value(r, omega[w]);
      m.motor_current_A[static_cast<size_t>(w)] = value(r, current[w]);
    }
    s.v_left_V = value(r, vl);
    s.v_right_V = value(r, vr);
    const double ti = value(r, target);
    if (ti < 0 || ti != std::floor(ti))
      throw std::invalid_argument(Where(source, r + 1, target.label) + ": target_index must be a "
                                  "non-negative integer");
    s.target_index = static_cast<int>(ti);
    if (hcmd.col >= 0) s.heading_command_rad = value(r, hcmd);
    if (vcmd.col >= 0) s.velocity_command_m_s = value(r, vcmd);
    log.real.push_back(s);
  }
  // Rover-block schema columns carried through (those the log holds under their schema name or
  // a mapped one; angles converted like the contract's columns).
  const std::vector<SignalColumn> cols = SignalColumns(false, false);
  for (size_t i = 0; i < cols.size(); ++i) {
    const Used u = locate(cols[i].name, cols[i].unit, false);
    if (u.col < 0) continue;
    std::vector<double> v(static_cast<size_t>(n));
    for (long r = 0; r < n; ++r) v[static_cast<size_t>(r)] = value(r, u);
    log.rover_columns[static_cast<int>(i)] = std::move(v);
  }
  return log;
}

}  // namespace roverhm
