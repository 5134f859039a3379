#include "core/control/rover_controller.h"

#include "core/config/validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

void RoverControllerParams::Validate() const {
  heading.Validate("control.heading");
  speed.Validate("control.speed");
  if (!(speed_feedforward_V_per_m_s >= 0) || !std::isfinite(speed_feedforward_V_per_m_s))
    ThrowInvalidField("control", "speed_feedforward_V_per_m_s", speed_feedforward_V_per_m_s, "finite >= 0");
  if (!(heading_prefilter_wn_rad_s >= 0) || !std::isfinite(heading_prefilter_wn_rad_s))
    ThrowInvalidField("control", "heading_prefilter_wn_rad_s", heading_prefilter_wn_rad_s, "finite >= 0 (0 = off)");
  if (!(supply_voltage_V > 0) || !std::isfinite(supply_voltage_V))
    ThrowInvalidField("control", "supply_voltage_V", supply_voltage_V, "finite > 0");
}

RoverController::RoverController(const RoverControllerParams& p)
    : p_(p), heading_pid_(p.heading), speed_pid_(p.speed) {
  p_.Validate();
}

void RoverController::Reset(double heading_rad) {
  heading_pid_.Reset();
  speed_pid_.Reset();
  psi_f_ = heading_rad;
  psi_f_rate_ = 0.0;
}

ControlOutput RoverController::Update(const GuidanceOutput& g, double heading_rad,
                                      double speed_m_s, double T, const double* yaw_rate_rad_s) {
  ControlOutput out;
  const double wn = p_.heading_prefilter_wn_rad_s;
  if (wn > 0) {
    // Exact ZOH step of the critically damped filter on e = ψ_f − r (r constant over T):
    // e(T) = (e0 + (ė0 + ωe0)T) e^{−ωT},  ė(T) = (ė0 − ω(ė0 + ω e0)T) e^{−ωT}.
    const double r = psi_f_ + WrapAngle(g.heading_ref_rad - psi_f_);
    const double e0 = psi_f_ - r, de0 = psi_f_rate_, ex = std::exp(-wn * T);
    const double e1 = (e0 + (de0 + wn * e0) * T) * ex;
    const double de1 = (de0 - wn * (de0 + wn * e0) * T) * ex;
    psi_f_ = WrapAngle(r + e1);
    psi_f_rate_ = de1;
  } else {
    psi_f_ = g.heading_ref_rad;
  }
  out.heading_cmd_filtered_rad = psi_f_;
  const double vs = p_.supply_voltage_V;
  if (g.complete) {
    // Mission complete: brake to zero voltage and hold the loops.
    heading_pid_.Reset();
    speed_pid_.Reset();
    return out;
  }
  const double heading_error = WrapAngle(psi_f_ - heading_rad);
  out.u_heading_V = yaw_rate_rad_s
                        ? heading_pid_.Update(heading_error, psi_f_rate_ - *yaw_rate_rad_s, T)
                        : heading_pid_.Update(heading_error, T);
  out.u_speed_V = p_.speed_feedforward_V_per_m_s * g.speed_ref_m_s +
                  speed_pid_.Update(g.speed_ref_m_s - speed_m_s, T);
  out.v_left_V = std::clamp(out.u_speed_V + out.u_heading_V, -vs, vs);
  out.v_right_V = std::clamp(out.u_speed_V - out.u_heading_V, -vs, vs);
  return out;
}

}  // namespace roverhm
