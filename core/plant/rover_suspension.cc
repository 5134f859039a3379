// The rocker-bogie suspension equilibrium: Newton on the joint angles q for given wheel
// interferences (quasi-static links).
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

void RoverModel::SolveSuspension(const double* delta0_ptr, Eigen::Vector3d* q_out,
                                 Eigen::Matrix3d* H_out, double* f_out, double* fp_out,
                                 double* fpp_out, RoverWorkspace& ws) const {
  const double k = parameters_.contact.normal_stiffness_N_per_m;
  const double w = parameters_.contact.penetration_smoothing_m;
  const SuspensionJointParameters& joints = parameters_.joints;
  const Eigen::Map<const Eigen::Matrix<double, kWheelCount, 1>> delta0(delta0_ptr);

  double force_sum = 0.0;
  double lg[kWheelCount];
  auto eval = [&](const Eigen::Vector3d& q, Eigen::Vector3d* g, Eigen::Matrix3d* H) {
    H->setZero();
    for (int j = 0; j < 3; ++j) joints.TorqueAndStiffness(q(j), &(*g)(j), &(*H)(j, j));
    force_sum = 0.0;
    for (int i = 0; i < kWheelCount; ++i) {
      const double s = (delta0(i) + modes_.row(i).dot(q)) / w;
      double sp;
      scalar::SoftplusAndLogisticD(s, &sp, &lg[i]);
      f_out[i] = k * w * sp;
      fp_out[i] = k * lg[i];
      force_sum += f_out[i];
      *g += f_out[i] * modes_.row(i).transpose();
      *H += fp_out[i] * modes_.row(i).transpose() * modes_.row(i);
    }
  };

  Eigen::Vector3d q = linear_guess_ * delta0;
  Eigen::Vector3d g, gn, qn;
  Eigen::Matrix3d H, Hn;
  eval(q, &g, &H);
  int it = 0;
  bool converged = false;
  constexpr int kMaxIterations = 50;
  for (; it < kMaxIterations; ++it) {
    // Relative 1e-11 of the moments the wheel forces can exert; the autodiff Newton step that
    // follows squares the remaining error.
    const double tol = 1e-11 * (mode_scale_m_ * (k * w + force_sum) + joints.stiffness_Nm_per_rad);
    if (g.lpNorm<Eigen::Infinity>() <= tol) {
      converged = true;
      break;
    }
    const Eigen::Vector3d dq = -H.llt().solve(g);
    double alpha = 1.0;
    for (int ls = 0; ls < 40; ++ls) {
      qn = q + alpha * dq;
      eval(qn, &gn, &Hn);
      if (gn.squaredNorm() < g.squaredNorm()) break;
      alpha *= 0.5;
    }
    q = qn;
    g = gn;
    H = Hn;
  }
  ws.suspension_newton_iterations += it;
  ws.suspension_newton_max_iterations = std::max(ws.suspension_newton_max_iterations, it);
  if (!converged) ++ws.suspension_not_converged;
  ws.last_suspension_rad = q;
  *q_out = q;
  *H_out = H;
  // f, f' already hold the values at the final q (the last eval); f'' = k l (1 - l) / w.
  for (int i = 0; i < kWheelCount; ++i) fpp_out[i] = k * lg[i] * (1.0 - lg[i]) / w;
}

}  // namespace roverhm
