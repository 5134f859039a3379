// Discrete PID controller with output saturation and conditional-integration anti-windup.
//
// At sample k with error e_k and period T:
//   D_k = (τ_d D_{k−1} + (e_k − e_{k−1})) / (τ_d + T)          (first-order filtered derivative;
//                                                               τ_d = 0 gives (e_k − e_{k−1})/T)
//   or, given the error's rate ė_k from a sensor (derivative on measurement):
//   D_k = (τ_d D_{k−1} + T ė_k) / (τ_d + T)
//   u_k = sat(K_p e_k + K_i I_k + K_d D_k),  I_k = I_{k−1} + T e_k
// Anti-windup: the integral update is skipped when the unsaturated output is beyond a limit
// and the error would push it further (conditional integration, Åström & Hägglund §3.5).
// The first update after Reset uses D = 0 (no derivative kick).
#pragma once

namespace roverhm {

struct PidParams {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double derivative_filter_s = 0.0;  // τ_d ≥ 0
  double output_min = -1e300;        // < output_max
  double output_max = 1e300;
  void Validate(const char* name) const;  // throws naming "<name>.field"
};

class Pid {
 public:
  Pid() = default;
  explicit Pid(const PidParams& p);
  // One sample: error e_k, period T > 0. Returns the saturated output.
  double Update(double error, double period_s);
  // One sample with the error's rate measured (e.g. commanded minus gyro yaw rate): the
  // derivative term acts on it instead of on the differenced error (no kick on the first call:
  // the rate is known).
  double Update(double error, double error_rate, double period_s);
  void Reset();
  double integral() const { return integral_; }
  const PidParams& params() const { return p_; }

 private:
  double Output(double error, double period_s);  // integral with anti-windup, saturation
  PidParams p_;
  double integral_ = 0.0, prev_error_ = 0.0, derivative_ = 0.0;
  bool first_ = true;
};

}  // namespace roverhm
