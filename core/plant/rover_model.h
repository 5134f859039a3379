// RoverModel: the six-wheel rocker-bogie rover plant (the "real system" of the paper's Fig. 1).
//
// Immutable model (parameters + terrain, shareable across threads) and a separate RoverWorkspace
// per simulation (counters, diagnostics), Pinocchio style: model.CalcX(inputs, faults, x, ...,
// workspace). State layout: core/plant/rover_state.h (24 states). Parameters and every default:
// core/plant/rover_parameters.h.
//
// ---------------------------------------------------------------------------------------------
// Rigid body (Fossen):   M nu' + C(nu) nu + D(nu) nu + g(eta) = tau,   eta' = J(eta) nu
//   M = diag(m, m, m, Ix, Iy, Iz);  C(nu) nu = [m w x v ; w x (I w)]  (w = [p q r], v = [u v w])
//   g(eta) = [W s(th), -W c(th) s(phi), -W c(th) c(phi), 0, 0, 0]  (surge gravity force on the
//   right-hand side is -W sin(theta): uphill pitch slows the rover)
//   J = blockdiag(R_zyx(phi, th, psi), T(phi, th)), T singular at th = +-pi/2 (tip-over root).
//   tau = sum over wheels of the contact force F_i acting at the wheel's body-fixed contact
//   probe r_i (wheel bottom, RoverParameters::ContactProbe_B), and its moment r_i x F_i.
//
// Rocker-bogie suspension, quasi-static (massless links):
//   Each wheel's vertical penetration is  delta_i = delta0_i + (E q)_i  where
//   delta0_i = z_i + h(x_i, y_i) is the penetration of the rigid-body probe (NED z_i of the
//   probe, terrain height h up) and q = [beta, gamma_L, gamma_R] are the suspension's three
//   internal coordinates: beta the differential mode (left rocker +beta, right rocker -beta
//   relative to the body), gamma_s the bogie angles. For small link angles a rotation by angle
//   a about a pivot at x_p moves a point at x down by -(x - x_p) a, which gives the 6 x 3 matrix
//   E (rover_model.cc). The links are massless and frictionless, so q is where their
//   potential is stationary:
//       E^T f(delta0 + E q) + tau_j(q) = 0
//   (3 equations; tau_j = weak joint spring + smooth end stops, SuspensionJointParameters;
//   a safeguarded Newton iteration on a strictly convex potential, so the root is unique).
//   This IS rocker-bogie load sharing: each bogie splits its load between middle and rear
//   wheel by the lever arms, each rocker splits between front wheel and bogie pivot by the
//   lever arms, and the differential makes the two rockers' moments about their pivots equal;
//   the body feels a series stiffness in heave, roll and pitch, and the wheels follow the
//   terrain through q. Derivatives of q come from the implicit-function theorem (one Newton
//   step carried in autodiff). The suspension displacement is applied vertically and the
//   probes keep their body-fixed horizontal positions (small link angles); traction forces
//   act on the body at the probes and do not enter the link equilibrium.
//
// Normal contact (ContactParameters): elastic f(delta) = k w softplus(delta / w) and damping
//   d_i = (c/k) f'(delta_i) delta_i', with delta_i' = (Pi delta0')_i the penetration rate
//   including the quasi-static suspension motion q' = -H^-1 E^T F' delta0'
//   (H = E^T F' E + d tau_j/dq, F' = diag f'). Stiffness-proportional damping satisfies the
//   link equilibrium up to the weak joint stiffness, and its dissipation
//   delta0'^T (c/k) F' Pi delta0' is never negative (F' Pi is a Schur complement).
//   The force on the body is -(f_i + d_i) grad(z + h) = -(f_i + d_i) (h_x, h_y, 1) in NED: the
//   exact gradient of the contact potential, so contact is conservative + dissipative (the
//   power balance is exact); it is normal to the terrain, magnitude (f + d) sqrt(1 + |grad h|^2).
//
// Traction (TractionParameters): slip law and lateral friction in the tangent plane, see
//   rover_parameters.h; the rim velocity r omega_i is measured relative to the body, the probe
//   velocity v + w x r_i carries the body's rotation, so the rim slip velocity is exact
//   kinematics. Motor reaction torques on the body are not applied (the traction force applied
//   at the contact point carries the equivalent pitch moment at steady state).
//
// Motors (MotorParameters): L i' = V - R i - s Ke omega;  J omega' = tau_w - r F_t - b omega -
//   tau_rr, with the smooth, always-dissipative efficiency law of rover_parameters.h.
//
// Faults (PlantFaultState): motor_torque_scale s in [0, 1] scales Kt and Ke (flux); a locked
//   wheel has omega' = 0 and omega_eff = 0 in every law (back-EMF, slip, friction), so it drags
//   with sliding friction mu_max N opposing its contact velocity; friction_scale multiplies b
//   and C_rr of that wheel.
//
// Every law is C-infinity in the state (softplus, tanh, logistic, sqrt of positive arguments;
// only the optional quadratic surge damping |u| u is C^1), so CVODE's error control never meets
// a kink. Terrain enters through TerrainSample's height,
// gradient and Hessian (the Hessian only for the Jacobian).
//
// Outside the terrain (Sample().valid == false) the sample's values are still used if finite
// (PlaneTerrain extends analytically), otherwise the wheel is treated as out of contact; the
// workspace counts such samples and CalcOutputs flags the wheel, and root "left terrain"
// fires when a probe crosses the terrain bounds, so a caller can report "rover left the
// terrain at t = ...".
// ---------------------------------------------------------------------------------------------
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/plant/rover_parameters.h"
#include "core/plant/rover_state.h"
#include "core/sim/run_status.h"
#include "core/system/ode_system.h"
#include "terrain/terrain.h"

namespace roverhm {

// Motor terminal voltages, held by the caller between samples (ZOH). The plant does not
// saturate: the caller clips to +-MotorParameters::supply_voltage_V.
struct RoverInputs {
  std::array<double, kWheelCount> motor_voltage_V{};
  static RoverInputs Uniform(double voltage_V);
  static RoverInputs Sides(double left_V, double right_V);
  // The drive voltage of the left / right side: skid steering drives every wheel of a side
  // with the same voltage (Sides), read at the side's front wheel.
  double LeftVoltage_V() const { return motor_voltage_V[Index(Wheel::kFrontLeft)]; }
  double RightVoltage_V() const { return motor_voltage_V[Index(Wheel::kFrontRight)]; }
};

// Actuator-side faults of the plant, per wheel (Wheel order).
struct PlantFaultState {
  // Flux factor: 1 nominal, 0 failed (no torque, no back-EMF), in between partial degradation.
  std::array<double, kWheelCount> motor_torque_scale{1, 1, 1, 1, 1, 1};
  // Wheel cannot rotate (failed motor / jammed gearbox): omega' = 0 and the wheel is treated as
  // stationary (omega_eff = 0) whatever the stored omega; call RoverModel::ApplyFaultOnset at the
  // onset to zero the stored speed so encoders read 0.
  std::array<bool, kWheelCount> wheel_locked{};
  // Increased wheel friction: multiplies the bearing viscous b and rolling resistance C_rr.
  std::array<double, kWheelCount> friction_scale{1, 1, 1, 1, 1, 1};

  static PlantFaultState Nominal() { return PlantFaultState{}; }
  // The paper's test case C: `wheel` produces no torque and is locked.
  static PlantFaultState FailedMotor(Wheel wheel);
  bool IsNominal() const;
  // motor_torque_scale in [0, 1], friction_scale >= 0, all finite; throws std::invalid_argument.
  void Validate(const std::string& context = "faults") const;
};

// Per-simulation scratch and counters (MuJoCo's mjData in spirit: numerical trouble is counted
// here, not thrown). Nothing in the right-hand side or Jacobian allocates.
struct RoverWorkspace {
  long rhs_evaluations = 0;
  long jacobian_evaluations = 0;
  long suspension_newton_iterations = 0;  // summed over evaluations
  int suspension_newton_max_iterations = 0;
  long suspension_not_converged = 0;  // evaluations whose link equilibrium missed tolerance
  long invalid_terrain_samples = 0;   // wheel samples with valid == false
  Eigen::Vector3d last_suspension_rad = Eigen::Vector3d::Zero();  // [beta, gamma_L, gamma_R]
  void ResetCounters() { *this = RoverWorkspace{}; }
};

struct WheelOutputs {
  Eigen::Vector3d contact_point_NED_m = Eigen::Vector3d::Zero();  // body-fixed probe
  double penetration_m = 0.0;                                     // delta_i incl. suspension offset
  double penetration_rate_m_s = 0.0;    // delta_i' incl. quasi-static suspension motion
  double elastic_force_N = 0.0;         // f(delta_i) (vertical-penetration law)
  double damping_force_N = 0.0;         // d_i
  double normal_force_N = 0.0;          // elastic normal load N_i = f sqrt(1 + |grad h|^2)
  double total_normal_force_N = 0.0;    // (f + d) sqrt(1 + |grad h|^2)
  double slip = 0.0;                    // s (dimensionless)
  double longitudinal_speed_m_s = 0.0;  // contact velocity along the wheel heading
  double lateral_speed_m_s = 0.0;       // contact velocity along t x n (to the right)
  double rim_speed_m_s = 0.0;           // r omega_eff
  double longitudinal_force_N = 0.0;    // F_t (along heading, on the body)
  double lateral_force_N = 0.0;         // F_l
  double rolling_resistance_torque_Nm = 0.0;
  double motor_torque_Nm = 0.0;          // at the wheel, after the gear
  double efficiency = 1.0;               // eta(i)
  double motor_shaft_speed_rad_s = 0.0;  // gear_ratio x omega_eff
  bool terrain_valid = true;             // sample valid and probe inside terrain bounds
};

// Energy accounting. Balance (exact for the model, up to rounding):
//   electrical_input = copper_loss + Dissipation() + StoredEnergyRate()
struct RoverPowerTerms {
  double electrical_input_W = 0.0;    // sum V_i i_i
  double copper_loss_W = 0.0;         // sum R i_i^2
  double gear_loss_W = 0.0;           // sum (s Ke omega i - tau omega)
  double bearing_friction_W = 0.0;    // sum b omega^2
  double rolling_resistance_W = 0.0;  // sum tau_rr omega
  double slip_W = 0.0;                // sum F_t (r omega - v_t)
  double lateral_friction_W = 0.0;    // -sum F_l v_l
  double contact_damping_W = 0.0;     // sum d_i delta0_i'
  double body_damping_W = 0.0;        // nu . D(nu) nu
  double kinetic_energy_J = 0.0;      // body translation + rotation + wheel spin
  double potential_energy_J = 0.0;    // -W z (z down)
  double elastic_energy_J = 0.0;   // sum k w^2 F(delta/w) + joint energies (F: softplus integral)
  double magnetic_energy_J = 0.0;  // sum L i^2 / 2
  double kinetic_energy_rate_W = 0.0;
  double potential_energy_rate_W = 0.0;
  double elastic_energy_rate_W = 0.0;
  double magnetic_energy_rate_W = 0.0;

  double Dissipation_W() const {
    return gear_loss_W + bearing_friction_W + rolling_resistance_W + slip_W + lateral_friction_W +
           contact_damping_W + body_damping_W;
  }
  double StoredEnergy_J() const {
    return kinetic_energy_J + potential_energy_J + elastic_energy_J + magnetic_energy_J;
  }
  double StoredEnergyRate_W() const {
    return kinetic_energy_rate_W + potential_energy_rate_W + elastic_energy_rate_W +
           magnetic_energy_rate_W;
  }
  // electrical_input - copper_loss - Dissipation - StoredEnergyRate (should be ~0).
  double BalanceResidual_W() const {
    return electrical_input_W - copper_loss_W - Dissipation_W() - StoredEnergyRate_W();
  }
};

struct RoverOutputs {
  // Specific force at the CoM in B (what an accelerometer measures): non-gravitational force / m.
  Eigen::Vector3d specific_force_B_m_s2 = Eigen::Vector3d::Zero();
  // Gravity-compensated acceleration in B: specific force + gravity = v' + w x v.
  Eigen::Vector3d acceleration_B_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_NED_m_s = Eigen::Vector3d::Zero();
  std::array<WheelOutputs, kWheelCount> wheels{};
  bool all_contacts_valid = true;
  int invalid_contact_count = 0;
  double tip_over_margin_rad = 0.0;     // limit - max(|roll|, |pitch|) (> 0 upright)
  double terrain_margin_m = 0.0;        // smallest distance of a probe inside the terrain bounds
  double differential_angle_rad = 0.0;  // beta
  std::array<double, 2> bogie_angle_rad{0.0, 0.0};  // gamma_L, gamma_R
  RoverPowerTerms power;
  Eigen::Matrix<double, RoverState::kSize, 1> state_derivative =
      Eigen::Matrix<double, RoverState::kSize, 1>::Zero();
};

class RoverModel {
 public:
  static constexpr int kStateSize = RoverState::kSize;
  // Root functions (witnesses) of one rover, all kFalling:
  //   0: tip_over_limit - |roll|, 1: tip_over_limit - |pitch|, 2: terrain margin (m).
  static constexpr int kRootCount = 3;

  // Validates parameters (throws std::invalid_argument); terrain must be non-null.
  RoverModel(RoverParameters parameters, std::shared_ptr<const Terrain> terrain);

  const RoverParameters& parameters() const { return parameters_; }
  const Terrain& terrain() const { return *terrain_; }
  const std::shared_ptr<const Terrain>& terrain_ptr() const { return terrain_; }

  // xdot = f(x; inputs, faults).  x, xdot: (dim 24) — may be segments of a larger vector.
  void CalcDerivatives(const RoverInputs& inputs, const PlantFaultState& faults,
                       const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> xdot,
                       RoverWorkspace& workspace) const;

  // Dense analytic Jacobian J = d xdot / d x (24 x 24; may be a block of a larger matrix,
  // every entry of the block is written). Forward-mode autodiff through the same kernel.
  void CalcJacobian(const RoverInputs& inputs, const PlantFaultState& faults,
                    const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::MatrixXd> J,
                    RoverWorkspace& workspace) const;
  // Both at once (xdot from the same evaluation).
  void CalcDerivativesAndJacobian(const RoverInputs& inputs, const PlantFaultState& faults,
                                  const Eigen::Ref<const Eigen::VectorXd>& x,
                                  Eigen::Ref<Eigen::VectorXd> xdot, Eigen::Ref<Eigen::MatrixXd> J,
                                  RoverWorkspace& workspace) const;

  // f(x; to) − f(x; from) (dim 24) for a change of the held voltages alone. ẋ is affine in
  // them: only the currents' rows see V, L di/dt = V − R i − s K_e ω, so the jump is
  // (V_to − V_from)/L there and 0 elsewhere, whatever x and the faults are.
  void CalcInputJump(const RoverInputs& from, const RoverInputs& to,
                     Eigen::Ref<Eigen::VectorXd> jump) const;

  // Sensor and diagnostic outputs at x (dim 24).
  void CalcOutputs(const RoverInputs& inputs, const PlantFaultState& faults,
                   const Eigen::Ref<const Eigen::VectorXd>& x, RoverWorkspace& workspace,
                   RoverOutputs* outputs) const;

  // Root functions g (dim kRootCount) at x; see kRootCount.
  void CalcRoots(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) const;
  static std::string RootName(int i);  // "tip-over (roll)", "tip-over (pitch)", "left terrain"
  // How a run ends when root i fires (the one mapping of witnesses to run statuses):
  // tip-over-roll, tip-over-pitch, left-terrain; std::out_of_range outside 0..kRootCount-1.
  static constexpr RunStatus RootStatus(int i) {
    return i == 0   ? RunStatus::kTipOverRoll
           : i == 1 ? RunStatus::kTipOverPitch
           : i == 2 ? RunStatus::kLeftTerrain
                    : throw std::out_of_range("RoverModel::RootStatus: root index " +
                                              std::to_string(i) + " outside 0..2");
  }

  // Structural nonzeros (row, col) of the 24 x 24 Jacobian, shifted by `offset` on both axes.
  static std::vector<Eigen::Triplet<double>> JacobianPattern(int offset = 0);

  // The rover at rest at horizontal position (x_m, y_m) with heading yaw_rad: zero velocities,
  // wheel speeds and currents, and (z, roll, pitch) where heave, roll and pitch accelerations
  // vanish (static sinkage and suspension equilibrium). On a slope the rover is not in full
  // equilibrium (the regularised friction cannot hold it): it will creep. Throws
  // std::runtime_error if the Newton iteration does not converge (e.g. off the terrain).
  Eigen::VectorXd CalcRestingState(double x_m, double y_m, double yaw_rad,
                                   RoverWorkspace& workspace) const;

  // Discrete update at a fault onset: zeroes the stored speed of every locked wheel (x dim 24).
  void ApplyFaultOnset(const PlantFaultState& faults, Eigen::Ref<Eigen::VectorXd> x) const;

  // Suspension mode matrix E (6 x 3): wheel downward displacement per unit [beta, gamma_L,
  // gamma_R] (rad).
  const Eigen::Matrix<double, kWheelCount, 3>& SuspensionModes() const { return modes_; }

 private:
  struct KernelRecord;
  // The scalar-templated right-hand side (S = double or forward-mode autodiff); fills
  // `record` (double only, may be null) with the intermediate quantities for CalcOutputs.
  template <class S>
  void EvalKernel(const RoverInputs& inputs, const PlantFaultState& faults, const S* x, S* xdot,
                  RoverWorkspace& workspace, KernelRecord* record) const;
  // Link equilibrium E^T f(delta0 + E q) + tau_j(q) = 0 (double). Returns q, the Hessian
  // H = E^T F' E + d tau_j/dq at q, and f, f', f'' of every wheel at q (dims 6).
  void SolveSuspension(const double* delta0, Eigen::Vector3d* q, Eigen::Matrix3d* H, double* f,
                       double* fp, double* fpp, RoverWorkspace& workspace) const;

  RoverParameters parameters_;
  std::shared_ptr<const Terrain> terrain_;
  Eigen::Matrix<double, kWheelCount, 3> modes_;         // E
  Eigen::Matrix<double, 3, kWheelCount> linear_guess_;  // -(k E^T E + k_j I)^-1 k E^T
  std::array<Eigen::Vector3d, kWheelCount> probes_B_;
  double mode_scale_m_ = 0.0;  // max |E_ij| (lever arm), for tolerances
};

}  // namespace roverhm
