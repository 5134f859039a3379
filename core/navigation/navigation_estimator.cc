#include "core/navigation/navigation_estimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/config/validation.h"
#include "core/guidance/angles.h"

namespace roverhm {

NavigationMode ParseNavigationMode(const std::string& text, const std::string& context) {
  if (text == "raw") return NavigationMode::kRaw;
  if (text == "filtered") return NavigationMode::kFiltered;
  throw std::invalid_argument(context + ": unknown navigation mode '" + text +
                              "' (valid: raw, filtered)");
}

const char* ToString(NavigationMode mode) {
  return mode == NavigationMode::kRaw ? "raw" : "filtered";
}

void NavigationParams::Validate() const {
  if (!(heading_bandwidth_rad_s > 0) || !std::isfinite(heading_bandwidth_rad_s))
    ThrowInvalidField("navigation", "heading_bandwidth_rad_s", heading_bandwidth_rad_s, "finite > 0");
  if (!(speed_bandwidth_rad_s > 0) || !std::isfinite(speed_bandwidth_rad_s))
    ThrowInvalidField("navigation", "speed_bandwidth_rad_s", speed_bandwidth_rad_s, "finite > 0");
}

NavigationEstimator::NavigationEstimator(const NavigationParams& params, double wheel_radius_m)
    : p_(params), wheel_radius_m_(wheel_radius_m) {
  p_.Validate();
  if (!(wheel_radius_m > 0) || !std::isfinite(wheel_radius_m))
    throw std::invalid_argument("NavigationEstimator: wheel radius must be finite > 0");
}

void NavigationEstimator::Reset(double heading_rad, double speed_m_s) {
  estimate_ = NavigationEstimate{};
  estimate_.heading_rad = WrapAngle(heading_rad);
  estimate_.speed_m_s = speed_m_s;
  started_ = false;
}

double NavigationEstimator::Gain(double bandwidth_rad_s, double period_s) {
  return 1.0 - std::exp(-bandwidth_rad_s * period_s);
}

double NavigationEstimator::StationaryErrorStd(double K, double T, double sigma_fast,
                                               double sigma_slow) {
  const double a = (1.0 - K) * T * sigma_fast, b = K * sigma_slow;
  return std::sqrt((a * a + b * b) / (K * (2.0 - K)));
}

double NavigationEstimator::OdometrySpeed(const Measurement& m) const {
  std::array<double, 6> w = m.wheel_speed_rad_s;
  std::sort(w.begin(), w.end());
  return wheel_radius_m_ * 0.5 * (w[2] + w[3]);
}

const NavigationEstimate& NavigationEstimator::Update(const Measurement& m, double T) {
  if (p_.mode == NavigationMode::kRaw) {
    estimate_.heading_rad = m.heading_rad;
    estimate_.yaw_rate_rad_s = m.yaw_rate_rad_s;
    estimate_.speed_m_s = m.speed_m_s;
    return estimate_;
  }
  // The first sample has no previous rates to propagate with: correct from the reset state.
  const double dpsi = started_ ? T * estimate_.yaw_rate_rad_s : 0.0;
  const double dv = started_ ? T * last_accel_m_s2_ : 0.0;
  const double psi_pred = estimate_.heading_rad + dpsi;
  const double v_pred = estimate_.speed_m_s + dv;
  const double Kpsi = Gain(p_.heading_bandwidth_rad_s, T), Kv = Gain(p_.speed_bandwidth_rad_s, T);
  estimate_.heading_rad = WrapAngle(psi_pred + Kpsi * WrapAngle(m.heading_rad - psi_pred));
  estimate_.speed_m_s = v_pred + Kv * (OdometrySpeed(m) - v_pred);
  estimate_.yaw_rate_rad_s = m.yaw_rate_rad_s;
  last_accel_m_s2_ = m.forward_accel_m_s2;
  started_ = true;
  return estimate_;
}

}  // namespace roverhm
