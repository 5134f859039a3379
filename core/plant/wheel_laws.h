// The per-wheel laws of the plant (core/plant/rover_parameters.h gives their constants), as
// scalar-templated functions: the right-hand side (rover_kernel.cc, double and autodiff) and
// the observer's soil estimator (core/estimation/soil_estimator.h, double, on measured wheel
// speeds and currents) evaluate the same expressions.
//
//   slip              s = (rω − v_t) / sqrt(((rω)² + v_t²)/2 + v_ε²)
//   traction          F_t = μ_max N · TractionShape(s),        TractionShape(s) = tanh(s/s₀)
//   rolling resist.   τ_rr = r C_rr N · RollingShape(rω),      RollingShape(rω) = tanh(rω/v_rr)
//   motor torque      τ_w = s_f K_t i [1 − (1 − η(i)) tanh(s_f K_t i ω / P_ε)]   (at the wheel)
//
// Both soil constants (μ_max, C_rr) enter linearly: the shapes carry everything else, which is
// what makes the soil identifiable by linear regression from measured slip and load.
#pragma once

#include <cmath>

#include "core/plant/rover_parameters.h"
#include "core/plant/scalar_math.h"

namespace roverhm {

// Regularised slip s (dimensionless) of a wheel with rim speed rω and contact velocity v_t
// along its heading [m/s].
template <class S>
S WheelSlip(const TractionParameters& T, const S& rim_m_s, const S& vt_m_s) {
  const double veps2 = T.slip_regularisation_m_s * T.slip_regularisation_m_s;
  const S slip_den = scalar::Sqrt(S(0.5 * (rim_m_s * rim_m_s + vt_m_s * vt_m_s) + veps2));
  return (rim_m_s - vt_m_s) / slip_den;
}

// tanh(s/s₀): the longitudinal force per unit μ_max N.
template <class S>
S TractionShape(const TractionParameters& T, const S& slip) {
  return scalar::Tanh(S(slip / T.slip_scale));
}

// tanh(rω/v_rr): the rolling-resistance torque per unit r C_rr N.
template <class S>
S RollingShape(const TractionParameters& T, const S& rim_m_s) {
  return scalar::Tanh(S(rim_m_s / T.rolling_resistance_smoothing_m_s));
}

// η(i), the smooth efficiency law of MotorParameters (dimensionless).
template <class S>
S MotorEfficiency(const MotorParameters& M, const S& current_A) {
  const double ie = M.efficiency_current_smoothing_A;
  const double eta_span = M.gear_efficiency - M.efficiency_floor;
  const double cv = scalar::Value(current_A), root = std::sqrt(cv * cv + ie * ie);
  // |i|_e = i^2 / sqrt(i^2 + i_e^2), d/di = i (i^2 + 2 i_e^2) / (i^2 + i_e^2)^(3/2)
  const S abs_i = scalar::Chain(current_A, cv * cv / root, cv * (cv * cv + 2.0 * ie * ie) / (root * root * root));
  return M.efficiency_floor +
         M.efficiency_smoothing *
             scalar::Softplus(S((eta_span - M.efficiency_current_slope_per_A * abs_i) / M.efficiency_smoothing));
}

// Motor torque at the wheel [N m] for current i [A] and wheel speed ω [rad/s], with the fault
// factor `flux_scale` s_f on K_t: the loss (1 − η) applies in the direction of power flow only.
// `efficiency` (may be null) receives η(i).
template <class S>
S MotorWheelTorque(const MotorParameters& M, double flux_scale, const S& current_A, const S& omega_rad_s,
                   S* efficiency = nullptr) {
  const double kt = flux_scale * M.torque_constant_Nm_per_A;
  const S eta = MotorEfficiency(M, current_A);
  if (efficiency) *efficiency = eta;
  const S gate = scalar::Tanh(S((kt / M.efficiency_power_smoothing_W) * current_A * omega_rad_s));
  return kt * current_A * (1.0 - (1.0 - eta) * gate);
}

}  // namespace roverhm
