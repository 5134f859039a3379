// RoverModel::CalcRestingState: the settled initial state on the terrain (suspension
// equilibrium under the rover weight, wheels and motors at rest).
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

using plant_internal::AllFinite;

Eigen::VectorXd RoverModel::CalcRestingState(double x_m, double y_m, double yaw_rad,
                                             RoverWorkspace& ws) const {
  const RoverParameters& P = parameters_;
  auto fail = [&](const std::string& why) {
    std::ostringstream os;
    os << "CalcRestingState: " << why << " at (" << x_m << ", " << y_m << ", yaw " << yaw_rad
       << ")";
    throw std::runtime_error(os.str());
  };
  // Initial guess: the suspension conforms kinematically to the terrain under a level rover.
  // Small-angle probe depth z + y_i phi - x_i theta + h_c plus the suspension offset (E q)_i
  // must put every probe at the static sinkage delta_s below the terrain height h_i: six
  // linear equations for (z, phi, theta, beta, gamma_L, gamma_R). Starting with every wheel in
  // contact keeps Newton away from spurious lifted-wheel equilibria.
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double hc = P.body.com_height_m;
  const double static_sinkage = P.Weight_N() / (kWheelCount * P.contact.normal_stiffness_N_per_m);
  Eigen::Matrix<double, kWheelCount, kWheelCount> A_fit;
  Eigen::Matrix<double, kWheelCount, 1> rhs_fit;
  for (int i = 0; i < kWheelCount; ++i) {
    const double X = probes_B_[i](0), Y = probes_B_[i](1);
    const TerrainSample ts = terrain_->Sample(x_m + cy * X - sy * Y, y_m + sy * X + cy * Y);
    if (!AllFinite(ts)) fail("no terrain data under the " + std::string(WheelName(i)) + " wheel");
    A_fit.row(i) << 1.0, Y, -X, modes_(i, 0), modes_(i, 1), modes_(i, 2);
    rhs_fit(i) = static_sinkage - hc - ts.height_m;
  }
  const Eigen::Matrix<double, kWheelCount, 1> conform = A_fit.partialPivLu().solve(rhs_fit);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kStateSize);
  x(RoverState::kX) = x_m;
  x(RoverState::kY) = y_m;
  x(RoverState::kYaw) = yaw_rad;
  x(RoverState::kPitch) = std::atan(conform(2));
  x(RoverState::kRoll) = std::atan(conform(1));
  x(RoverState::kZ) =
      conform(0) + hc * (1.0 - std::cos(x(RoverState::kPitch)) * std::cos(x(RoverState::kRoll)));

  const RoverInputs rest = RoverInputs::Uniform(0.0);
  const PlantFaultState nominal;
  constexpr int kRows[3] = {RoverState::kW, RoverState::kP, RoverState::kQ};
  constexpr int kCols[3] = {RoverState::kZ, RoverState::kRoll, RoverState::kPitch};
  Eigen::Matrix<double, kStateSize, 1> xdot;
  Eigen::Matrix<double, kStateSize, kStateSize> J;
  auto residual = [&](const Eigen::VectorXd& xx, Eigen::Vector3d* r, Eigen::Matrix3d* A) {
    CalcDerivativesAndJacobian(rest, nominal, xx, xdot, J, ws);
    for (int a = 0; a < 3; ++a) {
      (*r)(a) = xdot(kRows[a]);
      for (int b = 0; b < 3; ++b) (*A)(a, b) = J(kRows[a], kCols[b]);
    }
    return r->allFinite() && A->allFinite();
  };
  Eigen::Vector3d r, rn;
  Eigen::Matrix3d A, An;
  if (!residual(x, &r, &A)) fail("non-finite dynamics at the initial guess");
  // 1e-12 g in heave acceleration; the roll/pitch accelerations are of the same order.
  const double tol = 1e-12 * P.gravity_m_s2;
  // Trust region of one Newton step: 1 cm in height, 0.05 rad in roll/pitch, so the iteration
  // cannot wander to the +-90 deg orientations where gravity has no heave component.
  const Eigen::Vector3d max_step(0.01, 0.05, 0.05);
  for (int it = 0; it < 100; ++it) {
    if (r.lpNorm<Eigen::Infinity>() <= tol) return x;
    Eigen::Vector3d dx = -A.partialPivLu().solve(r);
    if (!dx.allFinite()) break;
    const double shrink = (dx.cwiseAbs().array() / max_step.array()).maxCoeff();
    if (shrink > 1.0) dx /= shrink;
    double alpha = 1.0;
    Eigen::VectorXd xn = x;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      xn = x;
      for (int b = 0; b < 3; ++b) xn(kCols[b]) += alpha * dx(b);
      if (residual(xn, &rn, &An) && rn.squaredNorm() < r.squaredNorm()) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) break;
    x = xn;
    r = rn;
    A = An;
  }
  if (r.lpNorm<Eigen::Infinity>() <= 1e3 * tol) return x;
  std::ostringstream os;
  os << "no static equilibrium found (residual w' p' q' = " << r.transpose() << ")";
  fail(os.str());
  return x;
}

}  // namespace roverhm
