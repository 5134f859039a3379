// The rover right-hand side, templated on the scalar: double for CVODE, a forward-mode
// Jet (autodiff) for the analytic Jacobian; instantiated here for both.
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

namespace {
using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, RoverState::kSize, 1>>;
}  // namespace

using plant_internal::AllFinite;
using plant_internal::SolveSpd3;
using scalar::Chain;
using scalar::Chain2;
using scalar::Value;

template <class S>
void RoverModel::EvalKernel(const RoverInputs& inputs, const PlantFaultState& faults, const S* x,
                            S* xdot, RoverWorkspace& ws, KernelRecord* rec) const {
  const RoverParameters& P = parameters_;
  const double m = P.body.mass_kg;
  const double Ix = P.body.inertia_xx_kgm2, Iy = P.body.inertia_yy_kgm2,
               Iz = P.body.inertia_zz_kgm2;
  const double W = m * P.gravity_m_s2;
  const double k = P.contact.normal_stiffness_N_per_m;
  const SuspensionJointParameters& joints = P.joints;
  const double beta = P.contact.normal_damping_Ns_per_m / k;
  const double rw = P.geometry.wheel_radius_m;
  const TractionParameters& T = P.traction;
  const MotorParameters& M = P.motor;
  const BodyDampingParameters& D = P.damping;
  const auto& E = modes_;

  // ---- body kinematics ----
  const S& phi = x[RoverState::kRoll];
  const S& th = x[RoverState::kPitch];
  const S& psi = x[RoverState::kYaw];
  const S& u = x[RoverState::kU];
  const S& v = x[RoverState::kV];
  const S& w = x[RoverState::kW];
  const S& wx = x[RoverState::kP];
  const S& wy = x[RoverState::kQ];
  const S& wz = x[RoverState::kR];
  const S cphi = scalar::Cos(phi), sphi = scalar::Sin(phi);
  const S cth = scalar::Cos(th), sth = scalar::Sin(th);
  const S cpsi = scalar::Cos(psi), spsi = scalar::Sin(psi);
  // R = Rz(psi) Ry(th) Rx(phi): body -> NED.
  S R[3][3];
  R[0][0] = cpsi * cth;
  R[0][1] = cpsi * sth * sphi - spsi * cphi;
  R[0][2] = cpsi * sth * cphi + spsi * sphi;
  R[1][0] = spsi * cth;
  R[1][1] = spsi * sth * sphi + cpsi * cphi;
  R[1][2] = spsi * sth * cphi - cpsi * sphi;
  R[2][0] = -sth;
  R[2][1] = cth * sphi;
  R[2][2] = cth * cphi;

  // ---- per-wheel probe kinematics and rigid-body penetration ----
  S probe[kWheelCount][3], vel[kWheelCount][3], hx[kWheelCount], hy[kWheelCount];
  S delta0[kWheelCount], delta0_rate[kWheelCount];
  double delta0_value[kWheelCount];
  bool valid[kWheelCount];
  for (int i = 0; i < kWheelCount; ++i) {
    const Eigen::Vector3d& r = probes_B_[i];
    for (int a = 0; a < 3; ++a)
      probe[i][a] = x[a] + R[a][0] * r(0) + R[a][1] * r(1) + R[a][2] * r(2);
    const S vb0 = u + wy * r(2) - wz * r(1);
    const S vb1 = v + wz * r(0) - wx * r(2);
    const S vb2 = w + wx * r(1) - wy * r(0);
    for (int a = 0; a < 3; ++a) vel[i][a] = R[a][0] * vb0 + R[a][1] * vb1 + R[a][2] * vb2;
    const TerrainSample ts = terrain_->Sample(Value(probe[i][0]), Value(probe[i][1]));
    valid[i] = ts.valid;
    if (!ts.valid) ++ws.invalid_terrain_samples;
    if (AllFinite(ts)) {
      const S h = Chain2(probe[i][0], probe[i][1], ts.height_m, ts.gradient(0), ts.gradient(1));
      hx[i] = Chain2(probe[i][0], probe[i][1], ts.gradient(0), ts.hessian(0, 0), ts.hessian(0, 1));
      hy[i] = Chain2(probe[i][0], probe[i][1], ts.gradient(1), ts.hessian(1, 0), ts.hessian(1, 1));
      delta0[i] = probe[i][2] + h;
      delta0_rate[i] = hx[i] * vel[i][0] + hy[i] * vel[i][1] + vel[i][2];
    } else {  // no data: out of contact (1 m clear), flat normal
      valid[i] = false;
      hx[i] = S(0.0);
      hy[i] = S(0.0);
      delta0[i] = S(-1.0);
      delta0_rate[i] = S(0.0);
    }
    delta0_value[i] = Value(delta0[i]);
  }

  // ---- quasi-static rocker-bogie: q* in double, then one Newton step carried in S ----
  // The Newton step q = q* - H^-1 g(q*) has the value q* (g(q*) ~ 1e-11 relative) and, carried
  // in S, the exact implicit derivative dq/dx = -H^-1 dg/dx. Values of f, f' are taken at q*
  // in both the double and the autodiff path, so the RHS and its Jacobian agree exactly.
  Eigen::Vector3d qs;
  Eigen::Matrix3d H;
  double fs[kWheelCount], fps[kWheelCount], fpps[kWheelCount];
  SolveSuspension(delta0_value, &qs, &H, fs, fps, fpps, ws);
  const Eigen::Matrix3d Hinv = H.inverse();
  S g[3] = {S(joints.Torque_Nm(qs(0))), S(joints.Torque_Nm(qs(1))), S(joints.Torque_Nm(qs(2)))};
  for (int i = 0; i < kWheelCount; ++i) {
    const S fi = Chain(delta0[i], fs[i], fps[i]);
    for (int j = 0; j < 3; ++j)
      if (E(i, j) != 0.0) g[j] += E(i, j) * fi;
  }
  S q[3];
  for (int j = 0; j < 3; ++j)
    q[j] = qs(j) - (Hinv(j, 0) * g[0] + Hinv(j, 1) * g[1] + Hinv(j, 2) * g[2]);

  S delta[kWheelCount], f[kWheelCount], fp[kWheelCount];
  for (int i = 0; i < kWheelCount; ++i) {
    delta[i] = delta0[i];
    for (int j = 0; j < 3; ++j)
      if (E(i, j) != 0.0) delta[i] += E(i, j) * q[j];
    f[i] = Chain(delta[i], fs[i], fps[i]);
    fp[i] = Chain(delta[i], fps[i], fpps[i]);
  }
  // Quasi-static suspension rate q' = -H^-1 E^T F' delta0'.
  S Hs[3][3], b[3], qdot[3];
  for (int j = 0; j < 3; ++j) {
    b[j] = S(0.0);
    for (int l = 0; l < 3; ++l) Hs[j][l] = S(0.0);
    const double qv = Value(q[j]);
    Hs[j][j] = Chain(q[j], joints.Stiffness_Nm_per_rad(qv), joints.StiffnessSlope_Nm_per_rad2(qv));
  }
  for (int i = 0; i < kWheelCount; ++i) {
    const S fr = fp[i] * delta0_rate[i];
    for (int j = 0; j < 3; ++j) {
      if (E(i, j) == 0.0) continue;
      b[j] += E(i, j) * fr;
      for (int l = 0; l < 3; ++l)
        if (E(i, l) != 0.0) Hs[j][l] += (E(i, j) * E(i, l)) * fp[i];
    }
  }
  SolveSpd3(Hs, b, qdot);
  for (int j = 0; j < 3; ++j) qdot[j] = -qdot[j];

  // ---- contact forces, traction, wheels and motors ----
  S F[3] = {S(0.0), S(0.0), S(0.0)};
  S Mo[3] = {S(0.0), S(0.0), S(0.0)};
  const double veps2 = T.slip_regularisation_m_s * T.slip_regularisation_m_s;
  const double ie = M.efficiency_current_smoothing_A;
  const double eta_span = M.gear_efficiency - M.efficiency_floor;
  for (int i = 0; i < kWheelCount; ++i) {
    const Eigen::Vector3d& r = probes_B_[i];
    S delta_rate = delta0_rate[i];
    for (int j = 0; j < 3; ++j)
      if (E(i, j) != 0.0) delta_rate += E(i, j) * qdot[j];
    const S d = beta * fp[i] * delta_rate;
    const S push = f[i] + d;  // along -(h_x, h_y, 1)

    // Tangent frame: n = (h_x, h_y, 1)/|.| (into the ground), t = heading projected, l = n x t.
    const S s2 = 1.0 + hx[i] * hx[i] + hy[i] * hy[i];
    const double s2v = Value(s2);
    const S sn = Chain(s2, std::sqrt(s2v), 0.5 / std::sqrt(s2v));
    const S invs = Chain(s2, 1.0 / std::sqrt(s2v), -0.5 / (s2v * std::sqrt(s2v)));
    const S n0 = hx[i] * invs, n1 = hy[i] * invs, n2 = invs;
    const S xn = R[0][0] * n0 + R[1][0] * n1 + R[2][0] * n2;
    S t0 = R[0][0] - xn * n0, t1 = R[1][0] - xn * n1, t2 = R[2][0] - xn * n2;
    const S tt = t0 * t0 + t1 * t1 + t2 * t2;
    const double ttv = Value(tt);
    const S tinv = Chain(tt, 1.0 / std::sqrt(ttv), -0.5 / (ttv * std::sqrt(ttv)));
    t0 *= tinv;
    t1 *= tinv;
    t2 *= tinv;
    const S l0 = n1 * t2 - n2 * t1, l1 = n2 * t0 - n0 * t2, l2 = n0 * t1 - n1 * t0;
    const S vt = vel[i][0] * t0 + vel[i][1] * t1 + vel[i][2] * t2;
    const S vl = vel[i][0] * l0 + vel[i][1] * l1 + vel[i][2] * l2;

    const S normal = f[i] * sn;
    const bool locked = faults.wheel_locked[i];
    const S omega = locked ? S(0.0) : x[RoverState::WheelSpeed(i)];
    const S rim = rw * omega;
    const S slip_den = scalar::Sqrt(S(0.5 * (rim * rim + vt * vt) + veps2));
    const S slip = (rim - vt) / slip_den;
    const S Ft = T.peak_friction_coefficient * normal * scalar::Tanh(S(slip / T.slip_scale));
    const S Fl =
        -T.lateral_friction_coefficient * normal * scalar::Tanh(S(vl / T.lateral_smoothing_m_s));

    const S Fw0 = Ft * t0 + Fl * l0 - push * hx[i];
    const S Fw1 = Ft * t1 + Fl * l1 - push * hy[i];
    const S Fw2 = Ft * t2 + Fl * l2 - push;
    const S FB0 = R[0][0] * Fw0 + R[1][0] * Fw1 + R[2][0] * Fw2;
    const S FB1 = R[0][1] * Fw0 + R[1][1] * Fw1 + R[2][1] * Fw2;
    const S FB2 = R[0][2] * Fw0 + R[1][2] * Fw1 + R[2][2] * Fw2;
    F[0] += FB0;
    F[1] += FB1;
    F[2] += FB2;
    Mo[0] += r(1) * FB2 - r(2) * FB1;
    Mo[1] += r(2) * FB0 - r(0) * FB2;
    Mo[2] += r(0) * FB1 - r(1) * FB0;

    // Wheel spin and motor.
    const double fric = faults.friction_scale[i];
    const double sm = faults.motor_torque_scale[i];
    const S tau_rr = (fric * T.rolling_resistance_coefficient * rw) * normal *
                     scalar::Tanh(S(rim / T.rolling_resistance_smoothing_m_s));
    const S viscous = (fric * M.viscous_friction_Nms_per_rad) * omega;
    const S& cur = x[RoverState::MotorCurrent(i)];
    const double kt = sm * M.torque_constant_Nm_per_A;
    const double ke = sm * M.back_emf_constant_Vs_per_rad;
    const double cv = Value(cur), root = std::sqrt(cv * cv + ie * ie);
    // |i|_e = i^2 / sqrt(i^2 + i_e^2), d/di = i (i^2 + 2 i_e^2) / (i^2 + i_e^2)^(3/2)
    const S abs_i =
        Chain(cur, cv * cv / root, cv * (cv * cv + 2.0 * ie * ie) / (root * root * root));
    const S eta = M.efficiency_floor +
                  M.efficiency_smoothing *
                      scalar::Softplus(S((eta_span - M.efficiency_current_slope_per_A * abs_i) /
                                         M.efficiency_smoothing));
    const S gate = scalar::Tanh(S((kt / M.efficiency_power_smoothing_W) * cur * omega));
    const S tau = kt * cur * (1.0 - (1.0 - eta) * gate);
    xdot[RoverState::WheelSpeed(i)] =
        locked ? S(0.0) : S((tau - rw * Ft - viscous - tau_rr) / M.wheel_inertia_kgm2);
    xdot[RoverState::MotorCurrent(i)] =
        (inputs.motor_voltage_V[i] - M.resistance_ohm * cur - ke * omega) / M.inductance_H;

    if constexpr (std::is_same_v<S, double>) {
      if (rec) {
        KernelRecord::Wheel& o = rec->wheel[i];
        o.probe_NED = {probe[i][0], probe[i][1], probe[i][2]};
        o.delta0 = delta0[i];
        o.delta0_rate = delta0_rate[i];
        o.delta = delta[i];
        o.delta_rate = delta_rate;
        o.f = f[i];
        o.d = d;
        o.normal = normal;
        o.normal_scale = sn;
        o.slip = slip;
        o.vt = vt;
        o.vl = vl;
        o.rim = rim;
        o.Ft = Ft;
        o.Fl = Fl;
        o.tau_rr = tau_rr;
        o.tau = tau;
        o.eta = eta;
        o.omega_eff = omega;
        o.viscous_torque = viscous;
        o.current = cur;
        o.back_emf_constant = ke;
        o.valid = valid[i];
      }
    }
  }

  // ---- rigid body: M nu' = tau - C(nu) nu - D(nu) nu - g(eta) ----
  const S Du = D.surge_Ns_per_m * u + D.quadratic_surge_Ns2_per_m2 * scalar::AbsTimes(u);
  const S Dv = D.sway_Ns_per_m * v;
  const S Dw = D.heave_Ns_per_m * w;
  const S Dp = D.roll_Nms_per_rad * wx;
  const S Dq = D.pitch_Nms_per_rad * wy;
  const S Dr = D.yaw_Nms_per_rad * wz;
  xdot[RoverState::kU] = (F[0] - Du - W * sth) / m - (wy * w - wz * v);
  xdot[RoverState::kV] = (F[1] - Dv + W * cth * sphi) / m - (wz * u - wx * w);
  xdot[RoverState::kW] = (F[2] - Dw + W * cth * cphi) / m - (wx * v - wy * u);
  xdot[RoverState::kP] = (Mo[0] - Dp - (Iz - Iy) * wy * wz) / Ix;
  xdot[RoverState::kQ] = (Mo[1] - Dq - (Ix - Iz) * wz * wx) / Iy;
  xdot[RoverState::kR] = (Mo[2] - Dr - (Iy - Ix) * wx * wy) / Iz;

  // ---- eta' = J(eta) nu ----
  for (int a = 0; a < 3; ++a) xdot[a] = R[a][0] * u + R[a][1] * v + R[a][2] * w;
  const S inv_cth = Chain(cth, 1.0 / Value(cth), -1.0 / (Value(cth) * Value(cth)));
  const S yaw_term = wy * sphi + wz * cphi;
  xdot[RoverState::kRoll] = wx + yaw_term * sth * inv_cth;
  xdot[RoverState::kPitch] = wy * cphi - wz * sphi;
  xdot[RoverState::kYaw] = yaw_term * inv_cth;

  if constexpr (std::is_same_v<S, double>) {
    if (rec) {
      rec->q = {q[0], q[1], q[2]};
      rec->contact_force_B = {F[0], F[1], F[2]};
      rec->damping_force_B = {Du, Dv, Dw};
      rec->body_damping_power = u * Du + v * Dv + w * Dw + wx * Dp + wy * Dq + wz * Dr;
      rec->velocity_NED = {xdot[0], xdot[1], xdot[2]};
    }
  }
}

template void RoverModel::EvalKernel<double>(const RoverInputs&, const PlantFaultState&,
                                             const double*, double*, RoverWorkspace&,
                                             KernelRecord*) const;
template void RoverModel::EvalKernel<Jet>(const RoverInputs&, const PlantFaultState&,
                                          const Jet*, Jet*, RoverWorkspace&, KernelRecord*) const;

void RoverModel::CalcDerivatives(const RoverInputs& inputs, const PlantFaultState& faults,
                                 const Eigen::Ref<const Eigen::VectorXd>& x,
                                 Eigen::Ref<Eigen::VectorXd> xdot,
                                 RoverWorkspace& workspace) const {
  assert(x.size() == kStateSize && xdot.size() == kStateSize);
  double xs[kStateSize], xd[kStateSize];
  for (int k = 0; k < kStateSize; ++k) xs[k] = x(k);
  EvalKernel<double>(inputs, faults, xs, xd, workspace, nullptr);
  for (int k = 0; k < kStateSize; ++k) xdot(k) = xd[k];
  ++workspace.rhs_evaluations;
}

void RoverModel::CalcInputJump(const RoverInputs& from, const RoverInputs& to,
                               Eigen::Ref<Eigen::VectorXd> jump) const {
  assert(jump.size() == kStateSize);
  jump.setZero();
  const double inductance_H = parameters_.motor.inductance_H;  // the kernel's current row
  for (int i = 0; i < kWheelCount; ++i)
    jump(RoverState::MotorCurrent(i)) =
        (to.motor_voltage_V[i] - from.motor_voltage_V[i]) / inductance_H;
}

void RoverModel::CalcDerivativesAndJacobian(const RoverInputs& inputs,
                                            const PlantFaultState& faults,
                                            const Eigen::Ref<const Eigen::VectorXd>& x,
                                            Eigen::Ref<Eigen::VectorXd> xdot,
                                            Eigen::Ref<Eigen::MatrixXd> J,
                                            RoverWorkspace& workspace) const {
  assert(x.size() == kStateSize && J.rows() == kStateSize && J.cols() == kStateSize);
  Jet xs[kStateSize], xd[kStateSize];
  for (int k = 0; k < kStateSize; ++k) {
    xs[k].value() = x(k);
    xs[k].derivatives().setZero();
    xs[k].derivatives()(k) = 1.0;
  }
  EvalKernel<Jet>(inputs, faults, xs, xd, workspace, nullptr);
  for (int r = 0; r < kStateSize; ++r) {
    if (xdot.size() == kStateSize) xdot(r) = xd[r].value();
    J.row(r) = xd[r].derivatives().transpose();
  }
  ++workspace.jacobian_evaluations;
}

void RoverModel::CalcJacobian(const RoverInputs& inputs, const PlantFaultState& faults,
                              const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::MatrixXd> J, RoverWorkspace& workspace) const {
  Eigen::Matrix<double, kStateSize, 1> xdot;
  CalcDerivativesAndJacobian(inputs, faults, x, xdot, J, workspace);
}

}  // namespace roverhm
