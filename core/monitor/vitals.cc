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

const char* ToString(VitalReference r) { return r == VitalReference::kRaw ? "raw" : "observer"; }

VitalReference ParseVitalReference(const std::string& s, const std::string& option) {
  if (s == "raw") return VitalReference::kRaw;
  if (s == "observer") return VitalReference::kObserver;
  FailParse(option, s, "raw|observer");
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
         reference == o.reference &&
         accel_smoothing_s == o.accel_smoothing_s &&
         distance_rate_smoothing_s == o.distance_rate_smoothing_s &&
         heading_rate_smoothing_s == o.heading_rate_smoothing_s &&
         voltage_rate_smoothing_s == o.voltage_rate_smoothing_s;
}

VitalParams& VitalParams::SetReference(VitalReference r) {
  reference = r;
  heading_rate_source = r == VitalReference::kRaw ? HeadingRateSource::kGyro
                                                   : HeadingRateSource::kDifferencedHeading;
  if (r == VitalReference::kRaw) {
    sigma_accel = sigma_heading_rate = sigma_voltage_rate = 0.4;
    k_distance_rate = 20.0;
    x0_distance_rate_m_s = 0.1;
    gaussian_form = GaussianForm::kPaper;
  } else {
    sigma_accel = kObserverSigmaAccel;
    sigma_heading_rate = kObserverSigmaHeadingRate;
    sigma_voltage_rate = kObserverSigmaVoltageRate;
    k_distance_rate = kObserverKDistanceRate;
    x0_distance_rate_m_s = kObserverX0DistanceRate;
    gaussian_form = GaussianForm::kNormalised;
  }
  return *this;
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

namespace {

// One history's unsmoothed discrete signals at sample k from samples k−1 (prev) and k (s),
// T = t_k − t_{k−1} > 0 (formulas in the header comment). Voltage rates per side; the
// VoltageSignal combination is applied by the caller (after the deviation, for kObserver).
struct UnsmoothedSignals {
  double accel = 0.0, distance_rate = 0.0, heading_rate = 0.0, rate_left = 0.0, rate_right = 0.0;
};

UnsmoothedSignals Differences(const VitalRawSample& prev, const VitalRawSample& s, double T,
                              HeadingRateSource source) {
  UnsmoothedSignals u;
  u.accel = s.forward_accel_m_s2;
  // Distances of both samples to the CURRENT target (no spike at a waypoint switch).
  const double d_now = std::hypot(s.x_m - s.target_x_m, s.y_m - s.target_y_m);
  const double d_prev = std::hypot(prev.x_m - s.target_x_m, prev.y_m - s.target_y_m);
  u.distance_rate = (d_now - d_prev) / T;
  u.heading_rate = source == HeadingRateSource::kGyro ? s.yaw_rate_rad_s
                                                      : WrapAngle(s.heading_rad - prev.heading_rad) / T;
  u.rate_left = (s.v_left_V - prev.v_left_V) / T;
  u.rate_right = (s.v_right_V - prev.v_right_V) / T;
  return u;
}

double CombineVoltage(VoltageSignal v, double rate_l, double rate_r) {
  switch (v) {
    case VoltageSignal::kCommonMode: return 0.5 * (rate_l + rate_r);
    case VoltageSignal::kMaxAbsSide: return std::max(std::abs(rate_l), std::abs(rate_r));
    case VoltageSignal::kLeft: return rate_l;
    case VoltageSignal::kRight: return rate_r;
  }
  return 0.0;
}

}  // namespace

VitalInputs VitalSignalDifferentiator::Update(double t, const VitalRawSample& s) {
  return Step(t, s, nullptr);
}

VitalInputs VitalSignalDifferentiator::Update(double t, const VitalRawSample& s,
                                              const VitalRawSample& observer) {
  return Step(t, s, p_.reference == VitalReference::kObserver ? &observer : nullptr);
}

VitalInputs VitalSignalDifferentiator::Step(double t, const VitalRawSample& s,
                                            const VitalRawSample* observer_or_null) {
  const bool deviation = observer_or_null != nullptr;
  const VitalRawSample& observer = deviation ? *observer_or_null : s;
  if (!primed_) {
    // No previous sample: differenced rates 0; a_x and the gyro rate are read directly.
    primed_ = true;
    t_prev_ = t;
    prev_ = s;
    prev_observer_ = observer;
    out_ = VitalInputs{};
    if (!deviation) {
      out_.forward_accel_m_s2 = s.forward_accel_m_s2;
      if (p_.heading_rate_source == HeadingRateSource::kGyro) out_.heading_rate_rad_s = s.yaw_rate_rad_s;
      return out_;
    }
    // Deviations: every signal starts at its nominal value 0 (the smoothing states at rest
    // there), so a single noisy first a_x or gyro sample, compared with the observer's ideal
    // one, does not start the health filter far from its nominal state.
    return out_;
  }
  const double T = t - t_prev_;
  if (!(T > 0) || !std::isfinite(T)) {
    std::ostringstream os;
    os << "VitalSignalDifferentiator::Update: t = " << t << " is not after the previous sample "
       << t_prev_;
    throw std::invalid_argument(os.str());
  }
  UnsmoothedSignals u = Differences(prev_, s, T, p_.heading_rate_source);
  if (deviation) {
    const UnsmoothedSignals o = Differences(prev_observer_, observer, T, p_.heading_rate_source);
    u.accel -= o.accel;
    u.distance_rate -= o.distance_rate;
    u.heading_rate -= o.heading_rate;
    u.rate_left -= o.rate_left;
    u.rate_right -= o.rate_right;
  }
  const double v_rate = CombineVoltage(p_.voltage_signal, u.rate_left, u.rate_right);

  out_.forward_accel_m_s2 = Smooth(out_.forward_accel_m_s2, u.accel, p_.accel_smoothing_s, T);
  out_.distance_rate_m_s = Smooth(out_.distance_rate_m_s, u.distance_rate, p_.distance_rate_smoothing_s, T);
  out_.heading_rate_rad_s = Smooth(out_.heading_rate_rad_s, u.heading_rate, p_.heading_rate_smoothing_s, T);
  out_.voltage_rate_V_s = Smooth(out_.voltage_rate_V_s, v_rate, p_.voltage_rate_smoothing_s, T);
  t_prev_ = t;
  prev_ = s;
  prev_observer_ = observer;
  return out_;
}

}  // namespace roverhm
