// RoverModel: construction, inputs, plant faults, root functions and the Jacobian sparsity.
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

RoverInputs RoverInputs::Uniform(double voltage_V) {
  RoverInputs in;
  in.motor_voltage_V.fill(voltage_V);
  return in;
}

RoverInputs RoverInputs::Sides(double left_V, double right_V) {
  RoverInputs in;
  for (int i = 0; i < kWheelCount; ++i) in.motor_voltage_V[i] = IsLeft(i) ? left_V : right_V;
  return in;
}

PlantFaultState PlantFaultState::FailedMotor(Wheel wheel) {
  PlantFaultState f;
  f.motor_torque_scale[static_cast<std::size_t>(Index(wheel))] = 0.0;
  f.wheel_locked[static_cast<std::size_t>(Index(wheel))] = true;
  return f;
}

bool PlantFaultState::IsNominal() const {
  for (int i = 0; i < kWheelCount; ++i)
    if (motor_torque_scale[i] != 1.0 || wheel_locked[i] || friction_scale[i] != 1.0) return false;
  return true;
}

void PlantFaultState::Validate(const std::string& context) const {
  for (int i = 0; i < kWheelCount; ++i) {
    const double s = motor_torque_scale[i], f = friction_scale[i];
    if (!std::isfinite(s) || s < 0.0 || s > 1.0) {
      std::ostringstream os;
      os << context << ".motor_torque_scale[" << i << "] (" << WheelName(i) << ") = " << s
         << ": must lie in [0, 1]";
      throw std::invalid_argument(os.str());
    }
    if (!std::isfinite(f) || f < 0.0) {
      std::ostringstream os;
      os << context << ".friction_scale[" << i << "] (" << WheelName(i) << ") = " << f
         << ": must be finite and >= 0";
      throw std::invalid_argument(os.str());
    }
  }
}

RoverModel::RoverModel(RoverParameters parameters, std::shared_ptr<const Terrain> terrain)
    : parameters_(std::move(parameters)), terrain_(std::move(terrain)) {
  parameters_.Validate();
  if (!terrain_) throw std::invalid_argument("RoverModel: terrain must not be null");
  const SuspensionGeometry& g = parameters_.geometry;
  modes_.setZero();
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;  // left rocker +beta, right rocker -beta
    const int front = 3 * side, middle = front + 1, rear = front + 2;
    const double xp = g.rocker_pivot_x_m[side], xb = g.bogie_pivot_x_m[side];
    // Rotation by angle a about a pivot at x_p moves a point at x DOWN by -(x - x_p) a.
    modes_(front, 0) = -sign * (g.wheel_x_m[front] - xp);
    modes_(middle, 0) = -sign * (xb - xp);
    modes_(rear, 0) = -sign * (xb - xp);
    modes_(middle, 1 + side) = -(g.wheel_x_m[middle] - xb);
    modes_(rear, 1 + side) = -(g.wheel_x_m[rear] - xb);
  }
  mode_scale_m_ = modes_.cwiseAbs().maxCoeff();
  const double k = parameters_.contact.normal_stiffness_N_per_m;
  const double kj = parameters_.joints.stiffness_Nm_per_rad;
  const Eigen::Matrix3d A = k * modes_.transpose() * modes_ + kj * Eigen::Matrix3d::Identity();
  linear_guess_ = -A.inverse() * (k * modes_.transpose());
  for (int i = 0; i < kWheelCount; ++i) probes_B_[i] = parameters_.ContactProbe_B(i);
}


void RoverModel::CalcRoots(const Eigen::Ref<const Eigen::VectorXd>& x,
                           Eigen::Ref<Eigen::VectorXd> g) const {
  const double lim = parameters_.tip_over_limit_rad;
  g(0) = lim - std::abs(x(RoverState::kRoll));
  g(1) = lim - std::abs(x(RoverState::kPitch));
  const double phi = x(RoverState::kRoll), th = x(RoverState::kPitch), psi = x(RoverState::kYaw);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const TerrainBounds b = terrain_->Bounds();
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kWheelCount; ++i) {
    const Eigen::Vector3d p = x.segment<3>(RoverState::kX) + R * probes_B_[i];
    margin =
        std::min({margin, p(0) - b.x_min_m, b.x_max_m - p(0), p(1) - b.y_min_m, b.y_max_m - p(1)});
  }
  g(2) = margin;
}

std::string RoverModel::RootName(int i) {
  switch (i) {
    case 0:
      return "tip-over (roll)";
    case 1:
      return "tip-over (pitch)";
    case 2:
      return "left terrain";
    default:
      return "root " + std::to_string(i);
  }
}

std::vector<Eigen::Triplet<double>> RoverModel::JacobianPattern(int offset) {
  std::vector<Eigen::Triplet<double>> t;
  auto add = [&](int r, int c) { t.emplace_back(offset + r, offset + c, 1.0); };
  for (int r = RoverState::kX; r <= RoverState::kZ; ++r)
    for (int c = RoverState::kRoll; c <= RoverState::kW; ++c) add(r, c);
  for (int r = RoverState::kRoll; r <= RoverState::kYaw; ++r) {
    add(r, RoverState::kRoll);
    add(r, RoverState::kPitch);
    for (int c = RoverState::kP; c <= RoverState::kR; ++c) add(r, c);
  }
  for (int r = RoverState::kU; r <= RoverState::kR; ++r)
    for (int c = 0; c < RoverState::kMotorCurrentBegin; ++c) add(r, c);
  for (int i = 0; i < kWheelCount; ++i) {
    const int r = RoverState::WheelSpeed(i);
    for (int c = 0; c < RoverState::kWheelSpeedBegin; ++c) add(r, c);
    add(r, RoverState::WheelSpeed(i));
    add(r, RoverState::MotorCurrent(i));
  }
  for (int i = 0; i < kWheelCount; ++i) {
    add(RoverState::MotorCurrent(i), RoverState::WheelSpeed(i));
    add(RoverState::MotorCurrent(i), RoverState::MotorCurrent(i));
  }
  return t;
}

void RoverModel::ApplyFaultOnset(const PlantFaultState& faults,
                                 Eigen::Ref<Eigen::VectorXd> x) const {
  for (int i = 0; i < kWheelCount; ++i)
    if (faults.wheel_locked[i]) x(RoverState::WheelSpeed(i)) = 0.0;
}

}  // namespace roverhm
