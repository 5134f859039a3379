// DC motor under a voltage step: armature current and shaft speed.
//
//   L di/dt = V - R i - Ke w          (armature circuit; i in A, V in V)
//   J dw/dt = Kt i - b w              (shaft; w in rad/s)
//
// i.e. x = [i, w], dx/dt = A x + bV with
//   A = [[-R/L, -Ke/L], [Kt/J, -b/J]],   bV = [V/L, 0]   (constant, so J = df/dx = A).
// From rest (x0 = 0) under a constant V applied at t = 0 the exact solution is
//   x(t) = x_ss + e^{A t} (x0 - x_ss),   x_ss = -A^{-1} bV = [b V, Kt V] / (R b + Kt Ke),
// with e^{A t} from the closed-form 2x2 exponential Expm2x2 (linear_exact.h).
//
// Defaults are the rover drive motor of docs/model.md §2.9 (L = 1.5 mH, R = 2.2 Ω): eigenvalues
// -12.4 1/s (mechanical) and -1455 1/s (electrical), a stiffness ratio of ~120 over
// t_end = 0.5 s. Reference points: 4 in the electrical transient (0.1, 0.3, 1, 3 ms) and
// 50 uniformly spaced up to t_end. Error floors 1e-6 A and 1e-4 rad/s (≈ 1e-6 of the peak
// current 5.5 A and of the final speed 221 rad/s).
#pragma once

#include <Eigen/Core>

#include "integrators/test_problems/accuracy_problem.h"

namespace roverhm {

struct DcMotorParams {
  double inductance_H = 1.5e-3;                  // L, > 0
  double resistance_ohm = 2.2;                   // R, > 0
  double back_emf_V_s_per_rad = 0.05;            // Ke, >= 0
  double torque_constant_N_m_per_A = 0.05;       // Kt, >= 0
  double inertia_kg_m2 = 1e-4;                   // J, > 0
  double viscous_friction_N_m_s_per_rad = 1e-4;  // b, >= 0 (R b + Kt Ke > 0 required)
  void Validate() const;                         // throws std::invalid_argument naming the field

  // A (2x2) of x = [i, w] and the input column B (2x1) for the voltage: dx/dt = A x + B V.
  Eigen::Matrix2d StateMatrix() const;
  Eigen::Vector2d InputMatrix() const;
};

struct DcMotorStepParams {
  DcMotorParams motor;
  double voltage_V = 12.0;          // step applied at t = 0, finite
  double end_time_s = 0.5;          // > 0
  double current_floor_A = 1e-6;    // error floor of i, > 0
  double speed_floor_rad_s = 1e-4;  // error floor of w, > 0
  void Validate() const;
};

class DcMotorProblem final : public AccuracyProblem {
 public:
  explicit DcMotorProblem(const DcMotorStepParams& params = {});
  std::string Name() const override { return "dc-motor"; }
  std::string Title() const override { return "DC motor (i, w) under a voltage step"; }
  std::string ReferenceSource() const override {
    return "closed form x_ss + expm(A t)(x0 - x_ss), 2x2 exponential by Cayley-Hamilton";
  }
  bool IsStiff() const override { return false; }  // ratio ~120: explicit methods still cope
  std::vector<std::string> StateNames() const override { return {"current_A", "speed_rad_s"}; }
  int StateSize() const override { return 2; }
  void CalcDerivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> xdot) const override;
  void CalcDenseJacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::MatrixXd> J) const override;
  std::vector<Eigen::Triplet<double>> JacobianPattern() const override;
  Eigen::VectorXd InitialState() const override { return Eigen::VectorXd::Zero(2); }
  double EndTime() const override { return params_.end_time_s; }
  std::vector<ReferencePoint> ReferencePoints() const override;
  Eigen::VectorXd ErrorFloor() const override;
  Eigen::Vector2d ExactSolution(double t_s) const;

 private:
  DcMotorStepParams params_;
  Eigen::Matrix2d A_;
  Eigen::Vector2d b_;  // B V
};

}  // namespace roverhm
