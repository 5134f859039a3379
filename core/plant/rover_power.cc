// RoverModel::CalcOutputs: measured-quantity outputs (specific force, velocities, joint angles,
// per-wheel contact and motor quantities) and the power accounting of one evaluation.
#include "core/plant/rover_model.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/plant/rover_kernel.h"
#include "core/plant/scalar_math.h"

namespace roverhm {

void RoverModel::CalcOutputs(const RoverInputs& inputs, const PlantFaultState& faults, const SoilContact& soil,
                             const Eigen::Ref<const Eigen::VectorXd>& x, RoverWorkspace& workspace,
                             RoverOutputs* out) const {
  assert(out != nullptr && x.size() == kStateSize);
  const RoverParameters& P = parameters_;
  double xs[kStateSize], xd[kStateSize];
  for (int k = 0; k < kStateSize; ++k) xs[k] = x(k);
  KernelRecord rec;
  EvalKernel<double>(inputs, faults, soil, xs, xd, workspace, &rec);
  for (int k = 0; k < kStateSize; ++k) out->state_derivative(k) = xd[k];

  const double m = P.body.mass_kg, W = P.Weight_N();
  const double phi = x(RoverState::kRoll), th = x(RoverState::kPitch);
  const Eigen::Vector3d gravity_B(-W * std::sin(th), W * std::cos(th) * std::sin(phi),
                                  W * std::cos(th) * std::cos(phi));
  out->specific_force_B_m_s2 = (rec.contact_force_B - rec.damping_force_B) / m;
  out->acceleration_B_m_s2 = out->specific_force_B_m_s2 + gravity_B / m;
  out->velocity_NED_m_s = rec.velocity_NED;
  out->differential_angle_rad = rec.q(0);
  out->bogie_angle_rad = {rec.q(1), rec.q(2)};
  out->tip_over_margin_rad = P.tip_over_limit_rad - std::max(std::abs(phi), std::abs(th));

  const TerrainBounds bounds = terrain_->Bounds();
  double margin = std::numeric_limits<double>::infinity();
  out->invalid_contact_count = 0;
  RoverPowerTerms& pw = out->power;
  pw = RoverPowerTerms{};
  const MotorParameters& Mo = P.motor;
  const double k = P.contact.normal_stiffness_N_per_m, wpen = P.contact.penetration_smoothing_m;
  for (int i = 0; i < kWheelCount; ++i) {
    const KernelRecord::Wheel& r = rec.wheel[i];
    WheelOutputs& o = out->wheels[i];
    o.contact_point_NED_m = r.probe_NED;
    const double mx = std::min({r.probe_NED(0) - bounds.x_min_m, bounds.x_max_m - r.probe_NED(0),
                                r.probe_NED(1) - bounds.y_min_m, bounds.y_max_m - r.probe_NED(1)});
    margin = std::min(margin, mx);
    o.terrain_valid = r.valid && mx >= 0.0;
    if (!o.terrain_valid) ++out->invalid_contact_count;
    o.penetration_m = r.delta;
    o.penetration_rate_m_s = r.delta_rate;
    o.elastic_force_N = r.f;
    o.damping_force_N = r.d;
    o.normal_force_N = r.normal;
    o.total_normal_force_N = (r.f + r.d) * r.normal_scale;
    o.slip = r.slip;
    o.longitudinal_speed_m_s = r.vt;
    o.lateral_speed_m_s = r.vl;
    o.rim_speed_m_s = r.rim;
    o.longitudinal_force_N = r.Ft;
    o.lateral_force_N = r.Fl;
    o.rolling_resistance_torque_Nm = r.tau_rr;
    o.motor_torque_Nm = r.tau;
    o.efficiency = r.eta;
    o.motor_shaft_speed_rad_s = Mo.gear_ratio * r.omega_eff;

    const double V = inputs.motor_voltage_V[i], cur = r.current, om = r.omega_eff;
    pw.electrical_input_W += V * cur;
    pw.copper_loss_W += Mo.resistance_ohm * cur * cur;
    pw.gear_loss_W += r.back_emf_constant * om * cur - r.tau * om;
    pw.bearing_friction_W += r.viscous_torque * om;
    pw.rolling_resistance_W += r.tau_rr * om;
    pw.slip_W += r.Ft * (r.rim - r.vt);
    pw.lateral_friction_W += -r.Fl * r.vl;
    pw.contact_damping_W += r.d * r.delta0_rate;
    pw.elastic_energy_J += k * wpen * wpen * scalar::SoftplusIntegral(r.delta / wpen);
    pw.elastic_energy_rate_W += r.f * r.delta0_rate;
    pw.magnetic_energy_J += 0.5 * Mo.inductance_H * cur * cur;
    pw.magnetic_energy_rate_W += Mo.inductance_H * cur * xd[RoverState::MotorCurrent(i)];
    const double omega_state = x(RoverState::WheelSpeed(i));
    pw.kinetic_energy_J += 0.5 * Mo.wheel_inertia_kgm2 * omega_state * omega_state;
    pw.kinetic_energy_rate_W += Mo.wheel_inertia_kgm2 * omega_state * xd[RoverState::WheelSpeed(i)];
  }
  out->terrain_margin_m = margin;
  out->all_contacts_valid = out->invalid_contact_count == 0;
  for (int j = 0; j < 3; ++j) pw.elastic_energy_J += P.joints.Energy_J(rec.q(j));
  pw.body_damping_W = rec.body_damping_power;
  const Eigen::Vector3d v = x.segment<3>(RoverState::kU);
  const Eigen::Vector3d om = x.segment<3>(RoverState::kP);
  const Eigen::Vector3d I(P.body.inertia_xx_kgm2, P.body.inertia_yy_kgm2, P.body.inertia_zz_kgm2);
  const Eigen::Map<const Eigen::Vector3d> vdot(xd + RoverState::kU), omdot(xd + RoverState::kP);
  pw.kinetic_energy_J += 0.5 * m * v.squaredNorm() + 0.5 * om.dot(I.cwiseProduct(om));
  pw.kinetic_energy_rate_W += m * v.dot(vdot) + om.dot(I.cwiseProduct(omdot));
  pw.potential_energy_J = -W * x(RoverState::kZ);
  pw.potential_energy_rate_W = -W * xd[RoverState::kZ];
}

}  // namespace roverhm
