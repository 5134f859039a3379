// Sensors sampled at the controller period T_s (docs/model.md §3): IMU heading ψ_m, yaw rate,
// gravity-compensated forward acceleration, position and speed estimates, six wheel encoders,
// six motor-current sensors (one per drive motor, as real drive electronics have).
//
//   y_m,k = y(t_k) + b + σ n_k,   n_k ~ N(0, 1) from the counter-based stream
//           (seed, run, "sensor:<channel>") at draw k, so noise is reproducible per sample.
// Heading is wrapped to (−π, π]. Forward acceleration is the body-axis kinematic
// acceleration a_x = u̇ + q w − r v (i.e. specific force with gravity removed): on a 5° slope
// raw specific force would carry g sin θ ≈ 0.32 m/s² and swamp the σ = 0.4 vital.
// Sensor faults (gyro offset, drift) are applied on top by core/faults.
#pragma once

#include <array>
#include <cstdint>

#include "core/random/random_stream.h"

namespace roverhm {

// Noise-free signals of the rover at a sample instant (from the plant state).
struct TrueSignals {
  double heading_rad = 0.0;        // ψ
  double yaw_rate_rad_s = 0.0;     // ψ̇ (Euler rate)
  double forward_accel_m_s2 = 0.0; // a_x, gravity-compensated
  double x_m = 0.0, y_m = 0.0;     // position, NED
  double speed_m_s = 0.0;          // forward body speed u
  std::array<double, 6> wheel_speed_rad_s{};
  std::array<double, 6> motor_current_A{};
};

struct Measurement {
  double t_s = 0.0;
  double heading_rad = 0.0;
  double yaw_rate_rad_s = 0.0;
  double forward_accel_m_s2 = 0.0;
  double x_m = 0.0, y_m = 0.0;
  double speed_m_s = 0.0;
  std::array<double, 6> wheel_speed_rad_s{};
  std::array<double, 6> motor_current_A{};
};

struct SensorParams {
  // Standard deviations of white measurement noise (≥ 0; 0 = ideal channel).
  double heading_noise_rad = 0.0035;         // 0.2°: a good MEMS/visual heading
  double yaw_rate_noise_rad_s = 0.005;
  double forward_accel_noise_m_s2 = 0.02;
  double position_noise_m = 0.01;            // visual-odometry-grade position estimate
  double speed_noise_m_s = 0.005;
  double wheel_speed_noise_rad_s = 0.01;
  // 10 mA: 0.5 % of a 2 A current-sense range (a locked motor draws ≈ 1 A at cruise voltage,
  // a cruising one ≈ 0.03–0.06 A on flat ground).
  double motor_current_noise_A = 0.01;
  // Constant biases.
  double heading_bias_rad = 0.0;
  double yaw_rate_bias_rad_s = 0.0;
  double forward_accel_bias_m_s2 = 0.0;
  void Validate() const;
  static SensorParams Ideal();  // all zero: the observer's measurements of itself
};

class SensorModel {
 public:
  SensorModel() = default;
  SensorModel(const SensorParams& p, uint64_t seed, uint64_t run_index);
  // Measurement at sample k (time t) of the true signals s.
  Measurement Sample(long k, double t, const TrueSignals& s) const;
  const SensorParams& params() const { return p_; }

 private:
  SensorParams p_;
  RandomStream heading_, yaw_rate_, accel_, position_, speed_, wheels_, currents_;
};

}  // namespace roverhm
