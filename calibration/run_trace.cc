#include "calibration/run_trace.h"

#include <sstream>
#include <stdexcept>

#include "core/config/validation.h"
#include "core/monitor/monitor_replay.h"
#include "mission/mission_runner.h"

namespace roverhm {

namespace {

const std::vector<double>& Column(const RunTrace& r, VitalChannel c) {
  switch (c) {
    case VitalChannel::kAccel:
      return r.accel;
    case VitalChannel::kDistanceRate:
      return r.distance_rate;
    case VitalChannel::kHeadingRate:
      return r.heading_rate;
    case VitalChannel::kVoltageRate:
      return r.voltage_rate;
  }
  return r.accel;
}

}  // namespace

const char* ToString(VitalChannel c) {
  switch (c) {
    case VitalChannel::kAccel:
      return "accel";
    case VitalChannel::kDistanceRate:
      return "distance_rate";
    case VitalChannel::kHeadingRate:
      return "heading_rate";
    case VitalChannel::kVoltageRate:
      return "voltage_rate";
  }
  return "?";
}

void RunTrace::Append(double t, bool is_active, const MonitorInputs& in, const VitalInputs& sig) {
  t_s.push_back(t);
  active.push_back(is_active ? 1 : 0);
  accel.push_back(sig.forward_accel_m_s2);
  distance_rate.push_back(sig.distance_rate_m_s);
  heading_rate.push_back(sig.heading_rate_rad_s);
  voltage_rate.push_back(sig.voltage_rate_V_s);
  for (int c = 0; c < kResidualChannelCount; ++c) {
    residual[c].push_back(in.Residual(c));
    command[c].push_back(in.Command(c));
  }
  map_slope.push_back(in.map.slope);
  map_roughness_m.push_back(in.map.roughness_m);
}

void RunTrace::Validate(const std::string& name) const {
  if (!std::isfinite(sample_period_s) || !(sample_period_s > 0))
    ThrowInvalidField(name, "sample_period_s", sample_period_s, "finite > 0");
  if (!std::isnan(onset_s) && !std::isfinite(onset_s))
    ThrowInvalidField(name, "onset_s", onset_s, "finite, or NaN for a fault-free run");
  const size_t n = t_s.size();
  if (n == 0) throw std::invalid_argument(name + ": no samples (t_s is empty)");
  auto fail = [&](const char* column, size_t k, const std::string& what) {
    std::ostringstream os;
    os << name << "." << column << "[" << k << "]: " << what;
    throw std::invalid_argument(os.str());
  };
  std::vector<std::pair<std::string, const std::vector<double>*>> columns = {
      {"t_s", &t_s},
      {"accel", &accel},
      {"distance_rate", &distance_rate},
      {"heading_rate", &heading_rate},
      {"voltage_rate", &voltage_rate},
      {"map_slope", &map_slope},
      {"map_roughness_m", &map_roughness_m}};
  for (int c = 0; c < ChannelCount(); ++c) {
    columns.push_back({"residual[" + ChannelName(c) + "]", &residual[c]});
    columns.push_back({"command[" + ChannelName(c) + "]", &command[c]});
  }
  for (const auto& [column, v] : columns) {
    if (v->size() != n) {
      std::ostringstream os;
      os << name << "." << column << ": " << v->size() << " samples, t_s has " << n;
      throw std::invalid_argument(os.str());
    }
    for (size_t k = 0; k < n; ++k)
      if (!std::isfinite((*v)[k])) {
        std::ostringstream os;
        os << (*v)[k] << " is not finite";
        fail(column.c_str(), k, os.str());
      }
  }
  for (int c = ChannelCount(); c < kResidualChannelCount; ++c)
    if (!residual[c].empty() || !command[c].empty())
      throw std::invalid_argument(name + ".residual[" + ChannelName(c) + "]: the actuator channels are "
                                  "present only in part (all of them or none)");
  if (active.size() != n) {
    std::ostringstream os;
    os << name << ".active: " << active.size() << " samples, t_s has " << n;
    throw std::invalid_argument(os.str());
  }
  const double T = sample_period_s;
  for (size_t k = 1; k < n; ++k)
    if (!(std::abs(t_s[k] - (t_s[0] + static_cast<double>(k) * T)) <= 1e-6 * T)) {
      std::ostringstream os;
      os << "t = " << t_s[k] << " is not t_0 + k·T = " << t_s[0] + static_cast<double>(k) * T
         << " (uniform sampling with sample_period_s = " << T << " expected)";
      fail("t_s", k, os.str());
    }
}

std::vector<std::vector<double>> CollectSignal(const std::vector<RunTrace>& runs,
                                               VitalChannel channel, SampleSelection selection) {
  std::vector<std::vector<double>> out(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunTrace& r = runs[i];
    r.Validate("runs[" + std::to_string(i) + "]");
    const std::vector<double>& x = Column(r, channel);
    for (long k = 0; k < r.size(); ++k) {
      const bool take = selection == SampleSelection::kNominal
                            ? r.Nominal(k)
                            : r.active[k] != 0 && !IsBeforeOnset(r.t_s[k], r.onset_s);
      if (take) out[i].push_back(x[k]);
    }
  }
  return out;
}

RunTrace RunTraceFromSeries(const TimeSeries& series, double onset_s, double sample_period_s) {
  RunTrace r;
  r.onset_s = onset_s;
  r.sample_period_s = sample_period_s;
  r.t_s = series.Column(Signal::kTime);
  for (double a : series.Column(Signal::kMonitorActive)) r.active.push_back(a > 0.5 ? 1 : 0);
  r.accel = series.Column(Signal::kSignalAccel);
  r.distance_rate = series.Column(Signal::kSignalDistanceRate);
  r.heading_rate = series.Column(Signal::kSignalHeadingRate);
  r.voltage_rate = series.Column(Signal::kSignalVoltageRate);
  // The residual and command columns of every channel, as the isolation reads them; a series
  // of the paper's channels only (actuator residuals off) leaves the actuator channels empty.
  const ResidualSignals first_actuator = ResidualSignalsOf(kPaperChannelCount);
  if (series.Find(ColumnName(first_actuator.residual, first_actuator.wheel)) >= 0) {
    IsolationTraces channels = IsolationTracesOf(series);
    for (int c = 0; c < kResidualChannelCount; ++c) {
      r.residual[c] = std::move(channels.residual[c]);
      r.command[c] = std::move(channels.expected[c]);
    }
  } else {
    r.residual[0] = series.Column(Signal::kHeadingResidual);
    r.command[0] = series.Column(Signal::kHeadingCommand);
    r.residual[1] = series.Column(Signal::kVelocityResidual);
    r.command[1] = series.Column(Signal::kVelocityCommand);
  }
  r.map_slope = series.Column(Signal::kMapSlope);
  r.map_roughness_m = series.Column(Signal::kMapRoughness);
  r.Validate("RunTraceFromSeries");
  return r;
}

std::vector<double> ReplayTraceHealth(const RunTrace& run, const HealthMonitorParams& monitor) {
  run.Validate();
  const HealthReplay replay(monitor.vitals, monitor.health, run.sample_period_s,
                            monitor.initial_state);
  HealthReplayState state;
  std::vector<double> h(run.t_s.size());
  for (long k = 0; k < run.size(); ++k) h[k] = replay.Step(run.SignalsAt(k), state).health_filtered;
  return h;
}

}  // namespace roverhm
