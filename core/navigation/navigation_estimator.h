// NavigationEstimator: the rover's navigation filter, between its sensors and its controllers,
// as flown rover GNC has one (docs/model.md §3). Two first-order complementary filters, one
// sample period T apart:
//
// At sample k (period T; the rates of sample k−1 carry the estimate across the interval):
//   heading:  ψ⁻ = ψ̂_k−1 + T·r_m,k−1                   (gyro yaw-rate integration)
//             ψ̂_k = wrap(ψ⁻ + K_ψ·wrap(ψ_m,k − ψ⁻))     (heading-sensor correction)
//   speed:    v⁻ = v̂_k−1 + T·a_m,k−1                   (forward accelerometer)
//             v̂_k = v⁻ + K_v·(v_odo,k − v⁻),  v_odo = r_w · median(ω_1..ω_6)   (odometry)
//   yaw rate: r̂_k = r_m,k (the gyro itself: the heading PID's derivative acts on it, not on a
//             difference of heading samples)
//
// with K = 1 − exp(−ω_c T) for a crossover (bandwidth) ω_c: below ω_c the slow sensor (heading,
// odometry) dominates, above it the integrated fast one (gyro, accelerometer). The median of the
// six encoder rim speeds ignores one locked or slipping wheel.
//
// Noise (white, per sample): the estimate error e_k = (1 − K)(e_k−1 + T n_fast) + K n_slow has
// stationary variance
//   Var e = [(1 − K)² T² σ_fast² + K² σ_slow²] / (K (2 − K)),
// so the slow sensor's noise is attenuated by √(K/(2 − K)) and the fast sensor's enters as
// T σ_fast (1 − K)/√(K(2 − K)) (StationaryErrorStd). A constant gyro bias b_r leaves a heading
// error b_r T (1 − K)/K ≈ b_r/ω_c, a heading-sensor offset passes through unattenuated at
// steady state (it is what the sensor reports: a gyro-offset fault steers the rover off by the
// offset, as it does without the filter).
//
// `mode: raw` passes the samples through unchanged (the paper-literal wiring: the controllers
// read the sensors directly, the derivative acts on the differenced heading error); the
// default is `filtered`.
#pragma once

#include <string>

#include "core/sensors/sensor_model.h"

namespace roverhm {

enum class NavigationMode { kRaw, kFiltered };
NavigationMode ParseNavigationMode(const std::string& text, const std::string& context);
const char* ToString(NavigationMode mode);

struct NavigationParams {
  // filtered (default): the estimator above (docs/model.md §3.1) — fewer CVODE steps than raw
  // (results/bench/README.md), and 8× less effort noise (the heading PID no longer amplifies raw heading noise); raw: the
  // controllers read the samples, as the paper wires them.
  NavigationMode mode = NavigationMode::kFiltered;
  // Crossover of the heading filter, rad/s, > 0. Default: the minimiser of the stationary
  // error for the default sensors, K* ≈ T σ_r/σ_ψ = 0.02 · 0.005 / 0.0035 → ω_c ≈ 1.45 rad/s;
  // heading error std 5.9e-4 rad (0.034°) against the sensor's 3.5e-3 rad.
  double heading_bandwidth_rad_s = 1.5;
  // Crossover of the speed filter, rad/s, > 0: odometry is the low-noise channel (its median
  // of six encoders at 0.01 rad/s, r = 0.065 m, is ~4e-4 m/s), the accelerometer bridges
  // wheel-slip transients faster than 1/ω_c = 0.2 s.
  double speed_bandwidth_rad_s = 5.0;
  void Validate() const;  // throws naming navigation.<field>
};

struct NavigationEstimate {
  double heading_rad = 0.0;     // ψ̂, wrapped to (−π, π]
  double yaw_rate_rad_s = 0.0;  // r̂
  double speed_m_s = 0.0;       // v̂
};

class NavigationEstimator {
 public:
  NavigationEstimator() = default;
  // `wheel_radius_m` turns encoder speeds into odometry speed (> 0).
  NavigationEstimator(const NavigationParams& params, double wheel_radius_m);

  // Starts the filter at a known state (the resting start pose: heading known, speed 0).
  void Reset(double heading_rad, double speed_m_s);
  // One sample of period T > 0: returns the estimate the controllers use at this sample.
  const NavigationEstimate& Update(const Measurement& m, double period_s);

  const NavigationEstimate& estimate() const { return estimate_; }
  const NavigationParams& params() const { return p_; }

  // Odometry speed r_w · median(ω_i) of one measurement.
  double OdometrySpeed(const Measurement& m) const;
  // Gain K = 1 − exp(−ω_c T) of a crossover ω_c at period T.
  static double Gain(double bandwidth_rad_s, double period_s);
  // Stationary standard deviation of the estimate error for white noise σ_fast on the
  // integrated channel and σ_slow on the correcting one (formula in the header comment).
  static double StationaryErrorStd(double gain, double period_s, double sigma_fast,
                                   double sigma_slow);

 private:
  NavigationParams p_;
  double wheel_radius_m_ = 0.0;
  NavigationEstimate estimate_;
  double last_accel_m_s2_ = 0.0;  // a_m of the previous sample
  bool started_ = false;
};

}  // namespace roverhm
