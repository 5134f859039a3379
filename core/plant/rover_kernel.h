// Internals of RoverModel shared by the files that implement it (not a public header):
// the record of one double kernel evaluation that CalcOutputs reads, the 3 x 3 SPD solve of
// the suspension equilibrium, and the finiteness check of a terrain sample. The model itself is
// split by concept: rover_model.cc (construction, inputs, faults, roots, sparsity),
// rover_kernel.cc (the scalar-templated right-hand side and its autodiff Jacobian),
// rover_suspension.cc (rocker-bogie equilibrium), rover_power.cc (outputs and power
// accounting), rover_resting_state.cc (the settled initial state).
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "core/plant/rover_model.h"
#include "core/plant/scalar_math.h"

namespace roverhm {

// Intermediate quantities of one double evaluation, for CalcOutputs.
struct RoverModel::KernelRecord {
  struct Wheel {
    Eigen::Vector3d probe_NED = Eigen::Vector3d::Zero();
    double delta0 = 0, delta0_rate = 0, delta = 0, delta_rate = 0;
    double f = 0, d = 0, normal = 0, normal_scale = 1;
    double slip = 0, vt = 0, vl = 0, rim = 0, Ft = 0, Fl = 0;
    double tau_rr = 0, tau = 0, eta = 1, omega_eff = 0, viscous_torque = 0, current = 0;
    double back_emf_constant = 0;
    bool valid = true;
  };
  std::array<Wheel, kWheelCount> wheel;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector3d contact_force_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d damping_force_B = Eigen::Vector3d::Zero();  // D(nu) nu, linear part
  double body_damping_power = 0;
  Eigen::Vector3d velocity_NED = Eigen::Vector3d::Zero();
};

namespace plant_internal {

// Solve H x = b for a symmetric positive definite 3 x 3 H (Cholesky), any scalar type.
template <class S>
void SolveSpd3(const S H[3][3], const S b[3], S x[3]) {
  const S l00 = scalar::Sqrt(H[0][0]);
  const S l10 = H[1][0] / l00;
  const S l20 = H[2][0] / l00;
  const S l11 = scalar::Sqrt(S(H[1][1] - l10 * l10));
  const S l21 = (H[2][1] - l20 * l10) / l11;
  const S l22 = scalar::Sqrt(S(H[2][2] - l20 * l20 - l21 * l21));
  const S y0 = b[0] / l00;
  const S y1 = (b[1] - l10 * y0) / l11;
  const S y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
  x[2] = y2 / l22;
  x[1] = (y1 - l21 * x[2]) / l11;
  x[0] = (y0 - l10 * x[1] - l20 * x[2]) / l00;
}

inline bool AllFinite(const TerrainSample& s) {
  return std::isfinite(s.height_m) && s.gradient.allFinite() && s.hessian.allFinite();
}

}  // namespace plant_internal
}  // namespace roverhm
