// RoverParameters: every physical constant of the six-wheel rocker-bogie rover plant.
//
// SI units throughout, the unit in each field name. Frames: body frame B has its origin at the
// centre of mass, x forward, y right, z down (NED-aligned when level, paper Fig. 2). Each
// struct has Validate(context) that throws std::invalid_argument naming the field and its value
// ("rover.motor.resistance_ohm = -1: must be > 0").
//
// The model these parameters feed is described in core/plant/rover_model.h; the formulas are
// repeated here next to the constants they control.
//
// Default rover (DefaultRoverParameters): a Sojourner-class micro-rover. The paper's PER is "a
// small six-wheel rover with rocker-bogie suspension and differential steering" without mass
// or size; Sojourner (11.5 kg, 0.63 m x 0.48 m x 0.30 m, 0.13 m wheels) is the nearest flown
// rover of that class and sits in the middle of the 10-15 kg range we were asked to cover.
//   * mass 11.5 kg; inertia of a uniform 0.63 x 0.48 x 0.30 m box, I = m (a^2 + b^2) / 12:
//     Ix = 0.31, Iy = 0.47, Iz = 0.60 kg m^2. (The Glasgow 4-wheel model, m = 2.148 kg,
//     L = 0.35 m, Iz = 0.0334, has Iz / (m L^2) = 0.127; ours is 0.13, the same scaling.)
//   * wheels r = 0.065 m at x = +0.25 / 0 / -0.25 m, track 0.42 m, wheel centres 0.105 m
//     below the CoM (CoM 0.17 m above the ground); rocker pivot above the middle wheel
//     (x = 0), bogie pivot midway between middle and rear wheel (x = -0.125), which puts W/6
//     on every wheel on flat ground. Overall length 0.63 m (acceptance radius 0.315 m).
//   * motor: a 12 V, 50:1 brushed gearmotor of the common 37 mm class: R = 2.2 ohm,
//     L = 1.5 mH (L/R = 0.68 ms: the stiff mode), back-EMF 0.011 V s/rad at the motor
//     shaft = 0.55 V s/rad at the wheel, lossless torque constant equal (SI), gear efficiency
//     0.673 so the output torque constant is 0.37 N m/A (stall 2.0 N m, 5.5 A at 12 V;
//     no-load 208 rpm). At 0.25 m/s the wheel turns at 3.85 rad/s: back-EMF 2.1 V plus
//     ~0.25 V of I R drop, i.e. about 2.4 V of the 12 V supply.
//   * wheel inertia 3.0e-3 kg m^2 = rotor 1.0e-6 kg m^2 x 50^2 (2.5e-3) + wheel and gearbox
//     output ~0.5e-3; viscous friction 3.5e-3 N m s/rad at the wheel (the 0.2 A no-load current
//     of such a gearmotor at 208 rpm, expressed as viscous drag).
//   * Mars gravity 3.721 m/s^2 (Jezero crater).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/plant/rover_state.h"

namespace roverhm {

// Rigid body. M = diag(m, m, m, Ix, Iy, Iz) (principal axes = body axes, CoM at the origin).
// The inertia is DERIVED from the mass and the mass distribution, the squared radii of gyration
// k^2 = I / m (m^2): Ix = m k_x^2 (DeriveInertia), so a heavier rover of the same build has a
// proportionally larger inertia. The defaults are the box values 0.31, 0.47, 0.60 kg m^2 divided
// by 11.5 kg (written as that quotient, so m k^2 gives the box values to the last bit); an
// explicit inertia_*_kgm2 overrides the derivation (the run configuration's rover.body keys).
struct BodyParameters {
  double mass_kg = 11.5;                               // > 0
  double inertia_per_mass_xx_m2 = 0.31 / 11.5;         // k_x^2 = Ix / m, > 0
  double inertia_per_mass_yy_m2 = 0.47 / 11.5;         // k_y^2 = Iy / m, > 0
  double inertia_per_mass_zz_m2 = 0.60 / 11.5;         // k_z^2 = Iz / m, > 0
  double inertia_xx_kgm2 = 0.31;  // roll inertia Ix, > 0 (derived: m k_x^2)
  double inertia_yy_kgm2 = 0.47;  // pitch inertia Iy, > 0 (derived: m k_y^2)
  double inertia_zz_kgm2 = 0.60;  // yaw inertia Iz, > 0 (derived: m k_z^2)
  // Height of the CoM above the ground plane under unloaded wheels on flat ground; fixes the
  // wheel-centre depth below the CoM: z_B(wheel centre) = com_height_m - wheel_radius_m.
  double com_height_m = 0.17;  // > wheel radius

  // Ix, Iy, Iz = m k^2 from the fields above (the derived values).
  double DerivedInertiaXx_kgm2() const { return mass_kg * inertia_per_mass_xx_m2; }
  double DerivedInertiaYy_kgm2() const { return mass_kg * inertia_per_mass_yy_m2; }
  double DerivedInertiaZz_kgm2() const { return mass_kg * inertia_per_mass_zz_m2; }
  void Validate(const std::string& context = "body") const;
};

// Rocker-bogie geometry (body frame B). Per side: the rocker carries the front wheel at one end
// and the bogie pivot at the other and turns about the rocker pivot on the body; the bogie
// carries the middle and rear wheels and turns about the bogie pivot; a differential forces
// the left and right rocker angles (relative to the body) to be equal and opposite.
// Only the x coordinates of the pivots enter the model (quasi-static vertical load sharing,
// see rover_model.h); their heights would only matter for traction-induced load transfer,
// which acts on the body directly in this model.
//
// The wheel and pivot coordinates are DERIVED from six lengths (DeriveLayout), the same on both
// sides (x forward from the CoM, y right):
//   front wheel   x_f = c + W / 2            rear wheel   x_r = c - W / 2
//   middle wheel  x_m = x_r + B              bogie pivot  x_b = x_f - R_l
//   rocker pivot  x_p = x_f - a              wheel y      = -+ T / 2 (left, right)
// with W the wheelbase, T the track, B the bogie length (middle to rear wheel), R_l the rocker
// length (front wheel to bogie pivot), a the rocker's front arm (front wheel to rocker pivot)
// and c the x of the wheelbase centre (0: the CoM above the wheelbase centre). Defaults W = 0.5,
// T = 0.42, B = 0.25, R_l = 0.375, a = 0.25, c = 0 give the arrays below exactly. A layout other
// than the six-wheel rocker-bogie (a four-wheel skid-steer rover, say) would set the arrays from
// its own lengths; the model reads only the arrays.
struct SuspensionGeometry {
  double wheelbase_m = 0.5;             // W: front minus rear wheel-centre x, > 0
  double track_m = 0.42;                // T: right minus left wheel-centre y, > 0
  double bogie_length_m = 0.25;         // B: middle minus rear wheel x, in (0, W)
  double rocker_length_m = 0.375;       // R_l: front wheel minus bogie pivot x, in (W - B, W)
  double rocker_front_arm_m = 0.25;     // a: front wheel minus rocker pivot x, in (0, R_l)
  double wheelbase_centre_x_m = 0.0;    // c: x of the midpoint between front and rear wheels
  // Wheel-centre x (forward) and y (right) coordinates in B, in Wheel order (derived, above).
  // Their z follows from BodyParameters::com_height_m.
  std::array<double, kWheelCount> wheel_x_m = {0.25, 0.0, -0.25, 0.25, 0.0, -0.25};
  std::array<double, kWheelCount> wheel_y_m = {-0.21, -0.21, -0.21, 0.21, 0.21, 0.21};
  double wheel_radius_m = 0.065;                             // > 0
  std::array<double, 2> rocker_pivot_x_m = {0.0, 0.0};       // [left, right] (derived)
  std::array<double, 2> bogie_pivot_x_m = {-0.125, -0.125};  // [left, right] (derived)
  // Overall length used by guidance (acceptance radius = length_m / 2), >= wheelbase.
  double length_m = 0.63;

  // Sets wheel_x_m, wheel_y_m, rocker_pivot_x_m and bogie_pivot_x_m from the six lengths.
  // Throws std::invalid_argument naming the length when they describe no mechanism
  // ("geometry.rocker_length_m = 0.2: must exceed wheelbase_m - bogie_length_m (0.25) ...").
  void DeriveLayout(const std::string& context = "geometry");
  // Mean right-wheel y minus mean left-wheel y.
  double TrackWidth() const;
  // Front-most minus rear-most wheel-centre x.
  double Wheelbase() const;
  // Requires, per side, rear x < bogie pivot x < middle x and bogie pivot x < rocker pivot
  // x < front x (otherwise the mechanism cannot carry load), left wheels at y < 0, right at
  // y > 0.
  void Validate(const std::string& context = "geometry") const;
};

// Compliant normal contact of one wheel (all six wheels identical).
//   Vertical penetration of wheel i: delta_i = z_i + h(x_i, y_i) (+ suspension offset), with
//   (x_i, y_i, z_i) the NED lowest point of the wheel in its body-fixed position.
//   Elastic force (C-infinity, convex, f -> 0 exponentially out of contact):
//       f(delta) = k w softplus(delta / w),   softplus(s) = ln(1 + e^s),
//       f'(delta) = k logistic(delta / w) in (0, k);  f ~ k delta for delta >> w.
//   Damping, stiffness-proportional so it fades with the contact and never sticks:
//       d_i = (c / k) f'(delta_i) d(delta_i)/dt.
// Defaults: k = 3000 N/m gives ~2.4 mm static sinkage per wheel under W/6 = 7.1 N and a
// 6.3 Hz heave mode; c = 80 N s/m damps it at zeta ~ 0.5.
struct ContactParameters {
  double normal_stiffness_N_per_m = 3000.0;  // k, > 0
  double normal_damping_Ns_per_m = 80.0;     // c, >= 0
  double penetration_smoothing_m = 5.0e-4;   // w, > 0
  void Validate(const std::string& context = "contact") const;
};

// The three suspension joints (differential, left bogie, right bogie), massless and otherwise
// free. Joint moment for joint angle q (rad):
//   tau_j(q) = k_j q + k_lim w_q [softplus((q - q_max)/w_q) - softplus((-q - q_max)/w_q)]
// k_j is a weak spring that only keeps the mechanism determinate when wheels are airborne
// (it shifts the load split by k_j q / lever, ~1e-3 N at the default); the smooth end stop
// at +-q_max stands for the links' travel limits, so a lifted wheel cannot send the
// small-angle mechanism to nonsensical angles.
struct SuspensionJointParameters {
  double stiffness_Nm_per_rad = 0.05;        // k_j, > 0
  double limit_rad = 0.35;                   // q_max (20 deg), > 0
  double limit_stiffness_Nm_per_rad = 50.0;  // k_lim (~ k lever^2 of one wheel), >= 0
  double limit_smoothing_rad = 0.02;         // w_q, > 0

  double Torque_Nm(double q_rad) const;  // tau_j(q)
  // tau_j(q) and d tau_j / dq with one exp + log1p per end stop.
  void TorqueAndStiffness(double q_rad, double* torque_Nm, double* stiffness_Nm_per_rad) const;
  double Stiffness_Nm_per_rad(double q_rad) const;        // d tau_j / dq
  double StiffnessSlope_Nm_per_rad2(double q_rad) const;  // d^2 tau_j / dq^2
  double Energy_J(double q_rad) const;                    // int tau_j dq (+ const)
  void Validate(const std::string& context = "joints") const;
};

// Wheel-terrain traction, per wheel, in the local tangent plane (t = wheel heading projected
// on the tangent plane, l = n x t lateral):
//   slip            s = (r omega - v_t) / sqrt(((r omega)^2 + v_t^2) / 2 + v_eps^2)
//                   (= classic driving slip (r omega - v)/(r omega) to first order near pure
//                   rolling, -> +-sqrt(2) when spinning in place or sliding locked, smooth
//                   through zero speed thanks to v_eps)
//   longitudinal    F_t = mu_max N tanh(s / s0)
//   lateral         F_l = -mu_lat N tanh(v_l / v_lat)       (skid steering needs it)
//   rolling resist. tau_rr = r C_rr N tanh(r omega / v_rr)  (a torque on the wheel)
// N is the elastic normal load f(delta) sqrt(1 + |grad h|^2) (never negative).
struct TractionParameters {
  double peak_friction_coefficient = 0.6;          // mu_max, > 0
  double slip_scale = 0.15;                        // s0, > 0 (76% of mu_max at s = s0)
  double slip_regularisation_m_s = 0.01;           // v_eps, > 0
  double lateral_friction_coefficient = 0.4;       // mu_lat, >= 0
  double lateral_smoothing_m_s = 0.02;             // v_lat, > 0
  double rolling_resistance_coefficient = 0.05;    // C_rr, >= 0 (loose regolith)
  double rolling_resistance_smoothing_m_s = 0.01;  // v_rr, > 0
  void Validate(const std::string& context = "traction") const;
};

// Body damping D(nu) nu = [d_u u + d_uu |u| u, d_v v, d_w w, d_p p, d_q q, d_r r].
// On Mars there is no meaningful aerodynamic drag; the defaults lump soil bulldozing into a
// small surge/sway term and add a little yaw damping. Heave, roll and pitch are damped by the
// contacts.
struct BodyDampingParameters {
  double surge_Ns_per_m = 1.0;              // d_u, >= 0
  double sway_Ns_per_m = 1.0;               // d_v, >= 0
  double heave_Ns_per_m = 0.0;              // d_w, >= 0
  double roll_Nms_per_rad = 0.0;            // d_p, >= 0
  double pitch_Nms_per_rad = 0.0;           // d_q, >= 0
  double yaw_Nms_per_rad = 0.1;             // d_r, >= 0
  double quadratic_surge_Ns2_per_m2 = 0.0;  // d_uu, >= 0
  void Validate(const std::string& context = "damping") const;
};

// DC motor + gearbox of one wheel, all constants referred to the WHEEL (after the gear):
//   L di/dt = V - R i - s Ke omega
//   tau_w   = s Kt i [1 - (1 - eta(i)) tanh(s Kt i omega / P_eps)]
//   J domega/dt = tau_w - r F_t - b omega - tau_rr
// s = motor_torque_scale fault factor (scales the flux: Kt and Ke together, energy-consistent).
// Kt here is the LOSSLESS constant (N x shaft kt; Kt = Ke in SI for a DC machine); gear losses
// are explicit through the efficiency eta, so a datasheet "output torque constant" is eta Kt.
// Efficiency, possibly current-dependent (Glasgow model: 0.6 - 0.133 i), made smooth and
// bounded: eta(i) = eta_min + softplus_w(eta_0 - eta_min - eta_1 |i|_e),
//   |i|_e = i^2 / sqrt(i^2 + i_e^2)  (= |i| - i_e^2 / (2|i|) + ..., 0 at i = 0),
//   softplus_w(x) = w ln(1 + e^(x/w)),
// so eta is C-infinity, equals eta_0 - eta_1 |i| over the useful range and never falls below
// eta_min (the linear law would turn negative above 4.5 A). The tanh gate applies the loss
// only in the direction of power flow: the loss power (1 - eta) s Kt i omega tanh(.) is never
// negative (motoring: tau = eta s Kt i; back-driven: the gear takes its share too), and it
// fades out below ~P_eps of transmitted power so the law stays smooth through i omega = 0.
struct MotorParameters {
  double resistance_ohm = 2.2;                   // R, > 0
  double inductance_H = 1.5e-3;                  // L, > 0
  // The wheel-referred constants are DERIVED from the motor's own (shaft) constants and the
  // gear ratio N (DeriveWheelConstants): Kt = N kt, Ke = N ke, J = N^2 J_rotor + J_output.
  // The shaft defaults are written as 0.55 / 50 so that N kt gives 0.55 to the last bit.
  double shaft_torque_constant_Nm_per_A = 0.55 / 50.0;      // kt at the motor shaft, > 0
  double shaft_back_emf_constant_Vs_per_rad = 0.55 / 50.0;  // ke (per shaft rad/s), > 0
  double rotor_inertia_kgm2 = 1.0e-6;                       // J_rotor at the shaft, >= 0
  double output_inertia_kgm2 = 0.5e-3;                      // J_output: wheel and gear output, >= 0
  double torque_constant_Nm_per_A = 0.55;        // Kt at the wheel, lossless, > 0 (derived: N kt)
  double back_emf_constant_Vs_per_rad = 0.55;    // Ke at the wheel (per wheel rad/s), > 0 (N ke)
  double gear_ratio = 50.0;                      // N: motor turns per wheel turn, >= 1
  double gear_efficiency = 0.673;                // eta_0, in (0, 1]
  double efficiency_current_slope_per_A = 0.0;   // eta_1, >= 0
  double efficiency_floor = 0.05;                // eta_min, in (0, eta_0]
  double efficiency_smoothing = 0.01;            // w, > 0 (dimensionless)
  double efficiency_current_smoothing_A = 0.01;  // i_e, > 0
  double efficiency_power_smoothing_W = 0.01;    // P_eps, > 0
  double wheel_inertia_kgm2 = 3.0e-3;            // J at the wheel, > 0 (derived: N^2 J_rotor + J_output)
  double viscous_friction_Nms_per_rad = 3.5e-3;  // b at the wheel, >= 0
  double supply_voltage_V = 12.0;                // for the caller's saturation, > 0

  // N kt, N ke and N^2 J_rotor + J_output (the derived wheel-referred values).
  double DerivedTorqueConstant_Nm_per_A() const { return gear_ratio * shaft_torque_constant_Nm_per_A; }
  double DerivedBackEmfConstant_Vs_per_rad() const { return gear_ratio * shaft_back_emf_constant_Vs_per_rad; }
  double DerivedWheelInertia_kgm2() const { return gear_ratio * gear_ratio * rotor_inertia_kgm2 + output_inertia_kgm2; }
  // eta(i) above (dimensionless), in [efficiency_floor, gear_efficiency].
  double Efficiency(double current_A) const;
  // Datasheet-style output torque constant eta_0 Kt (N m/A).
  double OutputTorqueConstant() const { return gear_efficiency * torque_constant_Nm_per_A; }
  void Validate(const std::string& context = "motor") const;
};

struct RoverParameters {
  BodyParameters body;
  SuspensionGeometry geometry;
  ContactParameters contact;
  SuspensionJointParameters joints;
  TractionParameters traction;
  BodyDampingParameters damping;
  MotorParameters motor;
  double gravity_m_s2 = 3.721;                     // Mars; > 0
  double tip_over_limit_rad = 0.7853981633974483;  // |roll| or |pitch| limit (45 deg), (0, pi/2)

  // Wheel-bottom point of wheel i in B (the body-fixed contact probe):
  // (wheel_x, wheel_y, com_height_m).
  Eigen::Vector3d ContactProbe_B(int wheel_index) const;
  double Weight_N() const { return body.mass_kg * gravity_m_s2; }
  // Recomputes every derived field from the physical parameters: the inertia (m k^2), the
  // wheel and pivot layout (SuspensionGeometry::DeriveLayout) and the wheel-referred motor
  // constants (N kt, N ke, N^2 J_rotor + J_output). Code that changes a physical parameter calls
  // it; the run configuration calls it and then re-applies the derived keys a file set.
  void DeriveAll(const std::string& context = "rover");
  void Validate(const std::string& context = "rover") const;
};

// The Sojourner-class default rover with the realistic 12 V 50:1 gearmotor (see top).
RoverParameters DefaultRoverParameters();

// Motor of the Glasgow 4-wheel MATLAB model the paper builds on: R = 4 ohm, L = 0.1 H,
// Kt = Ke = 0.35 (quoted at the wheel, so gear_ratio = 1 and the shaft constants are the wheel
// constants), J = 0.005 kg m^2 (all of it J_output, J_rotor = 0), b = 0.008,
// efficiency 0.6 - 0.133 i, floored smoothly at 0.05 (the linear law reaches 0 at 4.5 A).
// L/R = 25 ms: barely stiff.
MotorParameters GlasgowMotorPreset();

}  // namespace roverhm
