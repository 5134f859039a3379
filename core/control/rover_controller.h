// Rover heading and speed control (paper §II-B; Glasgow rover structure).
//
// Per sample (period T):
//   heading reference prefilter: critically damped 2nd order, ψ_f'' = ω_n²(ψ_ref − ψ_f) − 2ω_n ψ_f',
//     discretised exactly over T (zero-order hold on ψ_ref, unwrapped near ψ_f);
//   u_ψ = PID_ψ(wrap(ψ_f − ψ̂)),   u_V = V_ff·v_ref + PID_V(v_ref − v̂);
//   ψ̂, v̂ the navigation estimate (core/navigation) or the raw samples; with a yaw-rate
//   estimate r̂ the heading derivative acts on ψ̇_f − r̂ (the prefilter's rate minus the gyro),
//   otherwise on the differenced heading error;
//   V_left = sat(u_V + u_ψ),  V_right = sat(u_V − u_ψ),  |V| ≤ supply voltage,
// held between samples (ZOH). Positive u_ψ turns the rover clockwise (toward east from north).
#pragma once

#include "core/control/pid.h"
#include "core/guidance/los_guidance.h"

namespace roverhm {

struct RoverControllerParams {
  PidParams heading;                      // volts per radian of heading error
  PidParams speed;                        // volts per m/s of speed error
  double speed_feedforward_V_per_m_s = 0; // V_ff ≥ 0 (back-EMF-based; 0 disables)
  double heading_prefilter_wn_rad_s = 2.9;  // ω_n > 0; 0 disables the prefilter
  double supply_voltage_V = 12.0;         // > 0
  void Validate() const;
};

struct ControlOutput {
  double heading_cmd_filtered_rad = 0.0;  // ψ_f
  double u_heading_V = 0.0;
  double u_speed_V = 0.0;
  double v_left_V = 0.0;
  double v_right_V = 0.0;
};

class RoverController {
 public:
  RoverController() = default;
  explicit RoverController(const RoverControllerParams& p);
  // Initialises the prefilter at the current heading (no start-up transient in ψ_f).
  void Reset(double heading_rad);
  // `yaw_rate_rad_s`: the measured yaw rate for derivative action on the rate; nullptr: the
  // derivative acts on the differenced heading error (paper-literal raw wiring).
  ControlOutput Update(const GuidanceOutput& g, double heading_rad, double speed_m_s,
                       double period_s, const double* yaw_rate_rad_s = nullptr);
  const RoverControllerParams& params() const { return p_; }

 private:
  RoverControllerParams p_;
  Pid heading_pid_, speed_pid_;
  double psi_f_ = 0.0, psi_f_rate_ = 0.0;
};

}  // namespace roverhm
