#include "core/monitor/monitor_yaml.h"

#include "core/config/number_text.h"

#include <charconv>
#include <sstream>
#include <stdexcept>

namespace roverhm {

namespace {

constexpr double kInf = 1e300;

void ReadFilter(YamlMap& parent, const char* key, FilterSpec& f) {
  YamlMap m = parent.Child(key);
  m.Read("order", f.order, 1, 2);
  m.Read("cutoff_hz", f.cutoff_hz, 0.0, kInf, true);
  m.Read("damping", f.damping, 0.0, kInf, true);
  m.Finish();
}

void ReadThreshold(YamlMap& parent, const char* key, ThresholdParams& t) {
  YamlMap m = parent.Child(key);
  m.Read("c", t.c, 0.0);
  m.Read("kappa", t.kappa, 0.0);
  m.Read("demand_gain", t.demand_gain, 0.0);
  std::string input = ToString(t.input);
  m.Read("input", input, {"residual", "command"});
  t.input = ParseThresholdInput(input, m.path() + ".input");
  m.Read("unwrap_angle", t.unwrap_angle);
  ReadFilter(m, "hpf", t.hpf);
  ReadFilter(m, "lpf", t.lpf);
  m.Finish();
}

// Key of a family's static level under static_thresholds: the family name and its unit.
std::string StaticKey(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return "heading_rad";
    case ResidualFamily::kVelocity: return "velocity_m_s";
    case ResidualFamily::kWheelSpeed: return "wheel_speed_rad_s";
    case ResidualFamily::kMotorCurrent: return "motor_current_A";
    case ResidualFamily::kEffort: return "effort_V";
  }
  return "?";
}

std::string ThresholdKey(ResidualFamily f) { return std::string(ToString(f)) + "_threshold"; }

}  // namespace

void ReadHealthMonitorParams(YamlMap& node, HealthMonitorParams& p) {
  if (node.Has("preset")) {
    std::string preset = p.preset;
    node.Read("preset", preset, {"default", "paper"});
    p = MonitorPreset(preset);
  }
  node.Read("actuator_residuals", p.actuator_residuals);
  {
    YamlMap m = node.Child("vitals");
    VitalParams& v = p.vitals;
    // First: a change of reference resets its constants (σ, k, x0, form) to that reference's
    // defaults (VitalParams::SetReference); the keys below then override them.
    std::string ref = ToString(v.reference);
    m.Read("reference", ref, {"raw", "observer"});
    const VitalReference r = ParseVitalReference(ref, m.path() + ".reference");
    if (r != v.reference) v.SetReference(r);
    m.Read("sigma_accel", v.sigma_accel, 0.0, kInf, true);
    m.Read("sigma_heading_rate", v.sigma_heading_rate, 0.0, kInf, true);
    m.Read("sigma_voltage_rate", v.sigma_voltage_rate, 0.0, kInf, true);
    m.Read("k_distance_rate", v.k_distance_rate, 0.0, kInf, true);
    m.Read("x0_distance_rate_m_s", v.x0_distance_rate_m_s);
    std::string form = ToString(v.gaussian_form), volt = ToString(v.voltage_signal),
                rate = ToString(v.heading_rate_source);
    m.Read("gaussian_form", form, {"paper", "normalised"});
    m.Read("voltage_signal", volt, {"common-mode", "max-abs-side", "left", "right"});
    m.Read("heading_rate_source", rate, {"gyro", "differenced-heading"});
    v.gaussian_form = ParseGaussianForm(form, m.path() + ".gaussian_form");
    v.voltage_signal = ParseVoltageSignal(volt, m.path() + ".voltage_signal");
    v.heading_rate_source = ParseHeadingRateSource(rate, m.path() + ".heading_rate_source");
    m.Read("accel_smoothing_s", v.accel_smoothing_s, 0.0);
    m.Read("distance_rate_smoothing_s", v.distance_rate_smoothing_s, 0.0);
    m.Read("heading_rate_smoothing_s", v.heading_rate_smoothing_s, 0.0);
    m.Read("voltage_rate_smoothing_s", v.voltage_rate_smoothing_s, 0.0);
    m.Finish();
  }
  {
    YamlMap m = node.Child("health");
    HealthParams& h = p.health;
    m.Read("eta", h.eta, 0.0, 1.0, true);
    std::string mode = ToString(h.mode);
    m.Read("mode", mode, {"paper", "monotone"});
    h.mode = ParseHealthMode(mode, m.path() + ".mode");
    m.Read("filter_natural_frequency_hz", h.filter_natural_frequency_hz, 0.0, kInf, true);
    m.Read("filter_damping", h.filter_damping, 0.0, kInf, true);
    m.Finish();
  }
  for (ResidualFamily f : kResidualFamilies) ReadThreshold(node, ThresholdKey(f).c_str(), p.Threshold(f));
  {
    YamlMap m = node.Child("static_thresholds");
    for (ResidualFamily f : kResidualFamilies) m.Read(StaticKey(f), p.Static(f).level, 0.0);
    m.Finish();
  }
  {
    std::string init = ToString(p.initial_state);
    node.Read("initial_state", init, {"steady-state", "zero"});
    p.initial_state = ParseFilterInit(init, "initial_state");
  }
  {
    YamlMap m = node.Child("detection");
    DetectionParams& d = p.detection;
    m.Read("window_s", d.window_s, 0.0, kInf, true);
    m.Read("recovery_epsilon", d.recovery_epsilon, 0.0);
    m.Read("prefault_window_s", d.prefault_window_s, 0.0, kInf, true);
    m.Read("recovery_hold_s", d.recovery_hold_s, 0.0);
    m.Finish();
  }
  {
    YamlMap m = node.Child("isolation");
    IsolationParams& q = p.isolation;
    m.Read("window_s", q.window_s, 0.0, kInf, true);
    m.Read("locked_fraction", q.locked_fraction, 0.0, 1.0, true);
    m.Read("step_fraction", q.step_fraction, 0.0, 1.0, true);
    m.Finish();
  }
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(node.Where(node.node()) + ": " + e.what());
  }
}

std::string WriteHealthMonitorParams(const HealthMonitorParams& p, int indent) {
  std::ostringstream os;
  const std::string i0(static_cast<size_t>(indent), ' '), i1 = i0 + "  ", i2 = i1 + "  ";
  const VitalParams& v = p.vitals;
  os << i0 << "preset: " << p.preset << "\n"
     << i0 << "actuator_residuals: " << (p.actuator_residuals ? "true" : "false") << "\n";
  os << i0 << "vitals:\n"
     << i1 << "reference: " << ToString(v.reference) << "\n"
     << i1 << "sigma_accel: " << RoundTripText(v.sigma_accel) << "\n"
     << i1 << "sigma_heading_rate: " << RoundTripText(v.sigma_heading_rate) << "\n"
     << i1 << "sigma_voltage_rate: " << RoundTripText(v.sigma_voltage_rate) << "\n"
     << i1 << "k_distance_rate: " << RoundTripText(v.k_distance_rate) << "\n"
     << i1 << "x0_distance_rate_m_s: " << RoundTripText(v.x0_distance_rate_m_s) << "\n"
     << i1 << "gaussian_form: " << ToString(v.gaussian_form) << "\n"
     << i1 << "voltage_signal: " << ToString(v.voltage_signal) << "\n"
     << i1 << "heading_rate_source: " << ToString(v.heading_rate_source) << "\n"
     << i1 << "accel_smoothing_s: " << RoundTripText(v.accel_smoothing_s) << "\n"
     << i1 << "distance_rate_smoothing_s: " << RoundTripText(v.distance_rate_smoothing_s) << "\n"
     << i1 << "heading_rate_smoothing_s: " << RoundTripText(v.heading_rate_smoothing_s) << "\n"
     << i1 << "voltage_rate_smoothing_s: " << RoundTripText(v.voltage_rate_smoothing_s) << "\n";
  const HealthParams& h = p.health;
  os << i0 << "health:\n"
     << i1 << "eta: " << RoundTripText(h.eta) << "\n"
     << i1 << "mode: " << ToString(h.mode) << "\n"
     << i1 << "filter_natural_frequency_hz: " << RoundTripText(h.filter_natural_frequency_hz) << "\n"
     << i1 << "filter_damping: " << RoundTripText(h.filter_damping) << "\n";
  auto filter = [&](const char* key, const FilterSpec& f) {
    os << i1 << key << ":\n"
       << i2 << "order: " << f.order << "\n"
       << i2 << "cutoff_hz: " << RoundTripText(f.cutoff_hz) << "\n"
       << i2 << "damping: " << RoundTripText(f.damping) << "\n";
  };
  auto threshold = [&](const char* key, const ThresholdParams& t) {
    os << i0 << key << ":\n"
       << i1 << "c: " << RoundTripText(t.c) << "\n"
       << i1 << "kappa: " << RoundTripText(t.kappa) << "\n"
       << i1 << "demand_gain: " << RoundTripText(t.demand_gain) << "\n"
       << i1 << "input: " << ToString(t.input) << "\n"
       << i1 << "unwrap_angle: " << (t.unwrap_angle ? "true" : "false") << "\n";
    filter("hpf", t.hpf);
    filter("lpf", t.lpf);
  };
  for (ResidualFamily f : kResidualFamilies) threshold(ThresholdKey(f).c_str(), p.Threshold(f));
  os << i0 << "static_thresholds:\n";
  for (ResidualFamily f : kResidualFamilies)
    os << i1 << StaticKey(f) << ": " << RoundTripText(p.Static(f).level) << "\n";
  os << i0 << "initial_state: " << ToString(p.initial_state) << "\n";
  const DetectionParams& d = p.detection;
  os << i0 << "detection:\n"
     << i1 << "window_s: " << RoundTripText(d.window_s) << "\n"
     << i1 << "recovery_epsilon: " << RoundTripText(d.recovery_epsilon) << "\n"
     << i1 << "prefault_window_s: " << RoundTripText(d.prefault_window_s) << "\n"
     << i1 << "recovery_hold_s: " << RoundTripText(d.recovery_hold_s) << "\n";
  os << i0 << "isolation:\n"
     << i1 << "window_s: " << RoundTripText(p.isolation.window_s) << "\n"
     << i1 << "locked_fraction: " << RoundTripText(p.isolation.locked_fraction) << "\n"
     << i1 << "step_fraction: " << RoundTripText(p.isolation.step_fraction) << "\n";
  return os.str();
}

}  // namespace roverhm
