#include "core/monitor/vitals.h"

#include "core/config/validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

namespace {


[[noreturn]] void FailParse(const std::string& option, const std::string& s, const char* allowed) {
  throw std::invalid_argument(option + ": unknown value '" + s + "' (allowed: " + allowed + ")");
}

// Backward-Euler first-order low-pass s̃_k = (τ s̃_{k−1} + T s_k)/(τ + T); τ = 0 returns s_k.
double Smooth(double prev, double s, double tau, double T) {
  return tau > 0 ? (tau * prev + T * s) / (tau + T) : s;
}

}  // namespace

const char* ToString(GaussianForm f) { return f == GaussianForm::kPaper ? "paper" : "normalised"; }

const char* ToString(VoltageSignal s) {
  switch (s) {
    case VoltageSignal::kCommonMode: return "common-mode";
    case VoltageSignal::kMaxAbsSide: return "max-abs-side";
    case VoltageSignal::kLeft: return "left";
    case VoltageSignal::kRight: return "right";
  }
  return "?";
}

const char* ToString(HeadingRateSource s) {
  return s == HeadingRateSource::kGyro ? "gyro" : "differenced-heading";
}

GaussianForm ParseGaussianForm(const std::string& s, const std::string& option) {
  if (s == "paper") return GaussianForm::kPaper;
  if (s == "normalised") return GaussianForm::kNormalised;
  FailParse(option, s, "paper|normalised");
}

VoltageSignal ParseVoltageSignal(const std::string& s, const std::string& option) {
  if (s == "common-mode") return VoltageSignal::kCommonMode;
  if (s == "max-abs-side") return VoltageSignal::kMaxAbsSide;
  if (s == "left") return VoltageSignal::kLeft;
  if (s == "right") return VoltageSignal::kRight;
  FailParse(option, s, "common-mode|max-abs-side|left|right");
}

HeadingRateSource ParseHeadingRateSource(const std::string& s, const std::string& option) {
  if (s == "gyro") return HeadingRateSource::kGyro;
  if (s == "differenced-heading") return HeadingRateSource::kDifferencedHeading;
  FailParse(option, s, "gyro|differenced-heading");
}

void VitalParams::Validate(const std::string& name) const {
  const std::pair<const char*, double> positive[] = {{"sigma_accel", sigma_accel},
                                                     {"sigma_heading_rate", sigma_heading_rate},
                                                     {"sigma_voltage_rate", sigma_voltage_rate},
                                                     {"k_distance_rate", k_distance_rate}};
  for (auto [f, v] : positive)
    if (!std::isfinite(v) || !(v > 0)) ThrowInvalidField(name, f, v, "finite > 0");
  if (!std::isfinite(x0_distance_rate_m_s))
    ThrowInvalidField(name, "x0_distance_rate_m_s", x0_distance_rate_m_s, "finite");
  const std::pair<const char*, double> taus[] = {
      {"accel_smoothing_s", accel_smoothing_s},
      {"distance_rate_smoothing_s", distance_rate_smoothing_s},
      {"heading_rate_smoothing_s", heading_rate_smoothing_s},
      {"voltage_rate_smoothing_s", voltage_rate_smoothing_s}};
  for (auto [f, v] : taus)
    if (!std::isfinite(v) || !(v >= 0)) ThrowInvalidField(name, f, v, "finite >= 0");
}

bool VitalParams::operator==(const VitalParams& o) const {
  return sigma_accel == o.sigma_accel && sigma_heading_rate == o.sigma_heading_rate &&
         sigma_voltage_rate == o.sigma_voltage_rate && k_distance_rate == o.k_distance_rate &&
         x0_distance_rate_m_s == o.x0_distance_rate_m_s && gaussian_form == o.gaussian_form &&
         voltage_signal == o.voltage_signal && heading_rate_source == o.heading_rate_source &&
         accel_smoothing_s == o.accel_smoothing_s &&
         distance_rate_smoothing_s == o.distance_rate_smoothing_s &&
         heading_rate_smoothing_s == o.heading_rate_smoothing_s &&
         voltage_rate_smoothing_s == o.voltage_rate_smoothing_s;
}

double GaussianVital(double x, double sigma, GaussianForm form) {
  const double g = std::exp(-x * x / (2.0 * sigma * sigma));
  if (form == GaussianForm::kNormalised) return 1.0 - g;
  const double peak = 1.0 / (sigma * std::sqrt(2.0 * M_PI));
  return std::clamp(1.0 - peak * g, 0.0, 1.0);
}

double LogisticVital(double x, double k, double x0) {
  // exp(−z) may overflow to +inf for very negative z: 1/(1 + inf) = 0, the right limit.
  return 1.0 / (1.0 + std::exp(-k * (x - x0)));
}

VitalValues CalcVitals(const VitalParams& p, const VitalInputs& in) {
  VitalValues v;
  v.forward_accel = GaussianVital(in.forward_accel_m_s2, p.sigma_accel, p.gaussian_form);
  v.distance_rate = LogisticVital(in.distance_rate_m_s, p.k_distance_rate, p.x0_distance_rate_m_s);
  v.heading_rate = GaussianVital(in.heading_rate_rad_s, p.sigma_heading_rate, p.gaussian_form);
  v.voltage_rate = GaussianVital(in.voltage_rate_V_s, p.sigma_voltage_rate, p.gaussian_form);
  return v;
}

VitalInputs VitalSignalDifferentiator::Update(double t, const VitalRawSample& s) {
  if (!primed_) {
    primed_ = true;
    t_prev_ = t;
    prev_ = s;
    out_ = VitalInputs{};
    out_.forward_accel_m_s2 = s.forward_accel_m_s2;
    out_.heading_rate_rad_s = p_.heading_rate_source == HeadingRateSource::kGyro ? s.yaw_rate_rad_s : 0.0;
    return out_;
  }
  const double T = t - t_prev_;
  if (!(T > 0) || !std::isfinite(T)) {
    std::ostringstream os;
    os << "VitalSignalDifferentiator::Update: t = " << t << " is not after the previous sample "
       << t_prev_;
    throw std::invalid_argument(os.str());
  }
  // Distances of both samples to the CURRENT target (no spike at a waypoint switch).
  const double d_now = std::hypot(s.x_m - s.target_x_m, s.y_m - s.target_y_m);
  const double d_prev = std::hypot(prev_.x_m - s.target_x_m, prev_.y_m - s.target_y_m);
  const double d_rate = (d_now - d_prev) / T;

  const double psi_rate = p_.heading_rate_source == HeadingRateSource::kGyro
                              ? s.yaw_rate_rad_s
                              : WrapAngle(s.heading_rad - prev_.heading_rad) / T;

  const double rate_l = (s.v_left_V - prev_.v_left_V) / T;
  const double rate_r = (s.v_right_V - prev_.v_right_V) / T;
  double v_rate = 0.0;
  switch (p_.voltage_signal) {
    case VoltageSignal::kCommonMode: v_rate = 0.5 * (rate_l + rate_r); break;
    case VoltageSignal::kMaxAbsSide: v_rate = std::max(std::abs(rate_l), std::abs(rate_r)); break;
    case VoltageSignal::kLeft: v_rate = rate_l; break;
    case VoltageSignal::kRight: v_rate = rate_r; break;
  }

  out_.forward_accel_m_s2 = Smooth(out_.forward_accel_m_s2, s.forward_accel_m_s2, p_.accel_smoothing_s, T);
  out_.distance_rate_m_s = Smooth(out_.distance_rate_m_s, d_rate, p_.distance_rate_smoothing_s, T);
  out_.heading_rate_rad_s = Smooth(out_.heading_rate_rad_s, psi_rate, p_.heading_rate_smoothing_s, T);
  out_.voltage_rate_V_s = Smooth(out_.voltage_rate_V_s, v_rate, p_.voltage_rate_smoothing_s, T);
  t_prev_ = t;
  prev_ = s;
  return out_;
}

VitalInputs VitalSignalDifferentiator::Update(double t, const VitalRawSample& s,
                                              const VitalRawSample& /*observer*/) {
  return Update(t, s);
}

}  // namespace roverhm
