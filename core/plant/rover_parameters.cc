#include "core/plant/rover_parameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/plant/scalar_math.h"

namespace roverhm {

namespace {

std::string Format(double v) {
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}

[[noreturn]] void Fail(const std::string& context, const std::string& field, double value,
                       const std::string& expected) {
  throw std::invalid_argument(context + "." + field + " = " + Format(value) + ": " + expected);
}

void RequirePositive(const std::string& context, const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) Fail(context, field, v, "must be finite and > 0");
}

void RequireNonNegative(const std::string& context, const std::string& field, double v) {
  if (!std::isfinite(v) || !(v >= 0.0)) Fail(context, field, v, "must be finite and >= 0");
}

void RequireFinite(const std::string& context, const std::string& field, double v) {
  if (!std::isfinite(v)) Fail(context, field, v, "must be finite");
}

std::string Indexed(const std::string& field, int i, const char* name) {
  return field + "[" + std::to_string(i) + "] (" + name + ")";
}

}  // namespace

void BodyParameters::Validate(const std::string& context) const {
  RequirePositive(context, "mass_kg", mass_kg);
  RequirePositive(context, "inertia_per_mass_xx_m2", inertia_per_mass_xx_m2);
  RequirePositive(context, "inertia_per_mass_yy_m2", inertia_per_mass_yy_m2);
  RequirePositive(context, "inertia_per_mass_zz_m2", inertia_per_mass_zz_m2);
  RequirePositive(context, "inertia_xx_kgm2", inertia_xx_kgm2);
  RequirePositive(context, "inertia_yy_kgm2", inertia_yy_kgm2);
  RequirePositive(context, "inertia_zz_kgm2", inertia_zz_kgm2);
  RequirePositive(context, "com_height_m", com_height_m);
}

void SuspensionGeometry::DeriveLayout(const std::string& context) {
  RequirePositive(context, "wheelbase_m", wheelbase_m);
  RequirePositive(context, "track_m", track_m);
  RequirePositive(context, "bogie_length_m", bogie_length_m);
  RequirePositive(context, "rocker_length_m", rocker_length_m);
  RequirePositive(context, "rocker_front_arm_m", rocker_front_arm_m);
  RequireFinite(context, "wheelbase_centre_x_m", wheelbase_centre_x_m);
  // The middle wheel must lie ahead of the rear one and behind the front one; the bogie pivot
  // strictly between the rear and middle wheels; the rocker pivot strictly between the bogie
  // pivot and the front wheel (Validate's conditions, stated on the lengths).
  if (!(bogie_length_m < wheelbase_m))
    Fail(context, "bogie_length_m", bogie_length_m,
         "must be < wheelbase_m (" + Format(wheelbase_m) + "): the middle wheel would sit at or ahead of the front wheel");
  if (!(rocker_length_m > wheelbase_m - bogie_length_m && rocker_length_m < wheelbase_m))
    Fail(context, "rocker_length_m", rocker_length_m,
         "must lie strictly between wheelbase_m - bogie_length_m (" + Format(wheelbase_m - bogie_length_m) +
             ") and wheelbase_m (" + Format(wheelbase_m) +
             "): the bogie pivot must sit between the middle and rear wheels");
  if (!(rocker_front_arm_m < rocker_length_m))
    Fail(context, "rocker_front_arm_m", rocker_front_arm_m,
         "must be < rocker_length_m (" + Format(rocker_length_m) +
             "): the rocker pivot must sit between the front wheel and the bogie pivot");
  const double x_front = wheelbase_centre_x_m + 0.5 * wheelbase_m;
  const double x_rear = wheelbase_centre_x_m - 0.5 * wheelbase_m;
  const double x_middle = x_rear + bogie_length_m;
  for (int side = 0; side < 2; ++side) {
    const double y = (side == 0 ? -0.5 : 0.5) * track_m;
    wheel_x_m[3 * side] = x_front;
    wheel_x_m[3 * side + 1] = x_middle;
    wheel_x_m[3 * side + 2] = x_rear;
    for (int k = 0; k < 3; ++k) wheel_y_m[3 * side + k] = y;
    bogie_pivot_x_m[side] = x_front - rocker_length_m;
    rocker_pivot_x_m[side] = x_front - rocker_front_arm_m;
  }
}

double SuspensionGeometry::TrackWidth() const {
  return (wheel_y_m[3] + wheel_y_m[4] + wheel_y_m[5] - wheel_y_m[0] - wheel_y_m[1] - wheel_y_m[2]) /
         3.0;
}

double SuspensionGeometry::Wheelbase() const {
  double lo = wheel_x_m[0], hi = wheel_x_m[0];
  for (double x : wheel_x_m) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return hi - lo;
}

void SuspensionGeometry::Validate(const std::string& context) const {
  RequirePositive(context, "wheel_radius_m", wheel_radius_m);
  for (int i = 0; i < kWheelCount; ++i) {
    RequireFinite(context, Indexed("wheel_x_m", i, WheelName(i)), wheel_x_m[i]);
    RequireFinite(context, Indexed("wheel_y_m", i, WheelName(i)), wheel_y_m[i]);
    if (IsLeft(i) && !(wheel_y_m[i] < 0.0))
      Fail(context, Indexed("wheel_y_m", i, WheelName(i)), wheel_y_m[i],
           "a left wheel must have y < 0 (body y points right)");
    if (!IsLeft(i) && !(wheel_y_m[i] > 0.0))
      Fail(context, Indexed("wheel_y_m", i, WheelName(i)), wheel_y_m[i],
           "a right wheel must have y > 0 (body y points right)");
  }
  static const char* kSide[2] = {"left", "right"};
  for (int side = 0; side < 2; ++side) {
    const double xf = wheel_x_m[3 * side], xm = wheel_x_m[3 * side + 1],
                 xr = wheel_x_m[3 * side + 2];
    const double xb = bogie_pivot_x_m[side], xp = rocker_pivot_x_m[side];
    const std::string bogie = Indexed("bogie_pivot_x_m", side, kSide[side]);
    const std::string rocker = Indexed("rocker_pivot_x_m", side, kSide[side]);
    RequireFinite(context, bogie, xb);
    RequireFinite(context, rocker, xp);
    if (!(xr < xb && xb < xm))
      Fail(context, bogie, xb,
           "must lie strictly between the rear (" + Format(xr) + ") and middle (" + Format(xm) +
               ") wheel x");
    if (!(xb < xp && xp < xf))
      Fail(context, rocker, xp,
           "must lie strictly between the bogie pivot (" + Format(xb) + ") and front wheel (" +
               Format(xf) + ") x");
  }
  RequirePositive(context, "length_m", length_m);
  if (length_m < Wheelbase())
    Fail(context, "length_m", length_m, "must be >= the wheelbase " + Format(Wheelbase()));
}

void ContactParameters::Validate(const std::string& context) const {
  RequirePositive(context, "normal_stiffness_N_per_m", normal_stiffness_N_per_m);
  RequireNonNegative(context, "normal_damping_Ns_per_m", normal_damping_Ns_per_m);
  RequirePositive(context, "penetration_smoothing_m", penetration_smoothing_m);
}

double SuspensionJointParameters::Torque_Nm(double q) const {
  const double w = limit_smoothing_rad;
  return stiffness_Nm_per_rad * q +
         limit_stiffness_Nm_per_rad * w *
             (scalar::SoftplusD((q - limit_rad) / w) - scalar::SoftplusD((-q - limit_rad) / w));
}

void SuspensionJointParameters::TorqueAndStiffness(double q, double* torque,
                                                   double* stiffness) const {
  const double w = limit_smoothing_rad;
  double spa, la, spb, lb;
  scalar::SoftplusAndLogisticD((q - limit_rad) / w, &spa, &la);
  scalar::SoftplusAndLogisticD((-q - limit_rad) / w, &spb, &lb);
  *torque = stiffness_Nm_per_rad * q + limit_stiffness_Nm_per_rad * w * (spa - spb);
  *stiffness = stiffness_Nm_per_rad + limit_stiffness_Nm_per_rad * (la + lb);
}

double SuspensionJointParameters::Stiffness_Nm_per_rad(double q) const {
  const double w = limit_smoothing_rad;
  return stiffness_Nm_per_rad +
         limit_stiffness_Nm_per_rad *
             (scalar::LogisticD((q - limit_rad) / w) + scalar::LogisticD((-q - limit_rad) / w));
}

double SuspensionJointParameters::StiffnessSlope_Nm_per_rad2(double q) const {
  const double w = limit_smoothing_rad;
  const double a = scalar::LogisticD((q - limit_rad) / w);
  const double b = scalar::LogisticD((-q - limit_rad) / w);
  return limit_stiffness_Nm_per_rad / w * (a * (1.0 - a) - b * (1.0 - b));
}

double SuspensionJointParameters::Energy_J(double q) const {
  const double w = limit_smoothing_rad;
  return 0.5 * stiffness_Nm_per_rad * q * q + limit_stiffness_Nm_per_rad * w * w *
                                                  (scalar::SoftplusIntegral((q - limit_rad) / w) +
                                                   scalar::SoftplusIntegral((-q - limit_rad) / w));
}

void SuspensionJointParameters::Validate(const std::string& context) const {
  RequirePositive(context, "stiffness_Nm_per_rad", stiffness_Nm_per_rad);
  RequirePositive(context, "limit_rad", limit_rad);
  RequireNonNegative(context, "limit_stiffness_Nm_per_rad", limit_stiffness_Nm_per_rad);
  RequirePositive(context, "limit_smoothing_rad", limit_smoothing_rad);
}

void TractionParameters::Validate(const std::string& context) const {
  RequirePositive(context, "peak_friction_coefficient", peak_friction_coefficient);
  RequirePositive(context, "slip_scale", slip_scale);
  RequirePositive(context, "slip_regularisation_m_s", slip_regularisation_m_s);
  RequireNonNegative(context, "lateral_friction_coefficient", lateral_friction_coefficient);
  RequirePositive(context, "lateral_smoothing_m_s", lateral_smoothing_m_s);
  RequireNonNegative(context, "rolling_resistance_coefficient", rolling_resistance_coefficient);
  RequirePositive(context, "rolling_resistance_smoothing_m_s", rolling_resistance_smoothing_m_s);
}

void BodyDampingParameters::Validate(const std::string& context) const {
  RequireNonNegative(context, "surge_Ns_per_m", surge_Ns_per_m);
  RequireNonNegative(context, "sway_Ns_per_m", sway_Ns_per_m);
  RequireNonNegative(context, "heave_Ns_per_m", heave_Ns_per_m);
  RequireNonNegative(context, "roll_Nms_per_rad", roll_Nms_per_rad);
  RequireNonNegative(context, "pitch_Nms_per_rad", pitch_Nms_per_rad);
  RequireNonNegative(context, "yaw_Nms_per_rad", yaw_Nms_per_rad);
  RequireNonNegative(context, "quadratic_surge_Ns2_per_m2", quadratic_surge_Ns2_per_m2);
}

double MotorParameters::Efficiency(double i) const {
  const double abs_i =
      i * i / std::sqrt(i * i + efficiency_current_smoothing_A * efficiency_current_smoothing_A);
  const double w = efficiency_smoothing;
  return efficiency_floor +
         w * scalar::SoftplusD(
                 (gear_efficiency - efficiency_floor - efficiency_current_slope_per_A * abs_i) / w);
}

void MotorParameters::Validate(const std::string& context) const {
  RequirePositive(context, "resistance_ohm", resistance_ohm);
  RequirePositive(context, "inductance_H", inductance_H);
  RequirePositive(context, "shaft_torque_constant_Nm_per_A", shaft_torque_constant_Nm_per_A);
  RequirePositive(context, "shaft_back_emf_constant_Vs_per_rad", shaft_back_emf_constant_Vs_per_rad);
  RequireNonNegative(context, "rotor_inertia_kgm2", rotor_inertia_kgm2);
  RequireNonNegative(context, "output_inertia_kgm2", output_inertia_kgm2);
  RequirePositive(context, "torque_constant_Nm_per_A", torque_constant_Nm_per_A);
  RequirePositive(context, "back_emf_constant_Vs_per_rad", back_emf_constant_Vs_per_rad);
  RequirePositive(context, "gear_ratio", gear_ratio);
  if (gear_ratio < 1.0) Fail(context, "gear_ratio", gear_ratio, "must be >= 1 (a reduction)");
  RequirePositive(context, "gear_efficiency", gear_efficiency);
  if (gear_efficiency > 1.0) Fail(context, "gear_efficiency", gear_efficiency, "must be <= 1");
  RequireNonNegative(context, "efficiency_current_slope_per_A", efficiency_current_slope_per_A);
  RequirePositive(context, "efficiency_floor", efficiency_floor);
  if (efficiency_floor > gear_efficiency)
    Fail(context, "efficiency_floor", efficiency_floor,
         "must be <= gear_efficiency (" + Format(gear_efficiency) + ")");
  RequirePositive(context, "efficiency_smoothing", efficiency_smoothing);
  RequirePositive(context, "efficiency_current_smoothing_A", efficiency_current_smoothing_A);
  RequirePositive(context, "efficiency_power_smoothing_W", efficiency_power_smoothing_W);
  RequirePositive(context, "wheel_inertia_kgm2", wheel_inertia_kgm2);
  RequireNonNegative(context, "viscous_friction_Nms_per_rad", viscous_friction_Nms_per_rad);
  RequirePositive(context, "supply_voltage_V", supply_voltage_V);
}

Eigen::Vector3d RoverParameters::ContactProbe_B(int wheel_index) const {
  return {geometry.wheel_x_m[static_cast<std::size_t>(wheel_index)],
          geometry.wheel_y_m[static_cast<std::size_t>(wheel_index)], body.com_height_m};
}

void RoverParameters::Validate(const std::string& context) const {
  body.Validate(context + ".body");
  geometry.Validate(context + ".geometry");
  contact.Validate(context + ".contact");
  joints.Validate(context + ".joints");
  traction.Validate(context + ".traction");
  damping.Validate(context + ".damping");
  motor.Validate(context + ".motor");
  if (!(body.com_height_m > geometry.wheel_radius_m))
    Fail(context, "body.com_height_m", body.com_height_m,
         "must exceed geometry.wheel_radius_m (" + Format(geometry.wheel_radius_m) +
             "): the CoM cannot sit below the wheel centres");
  RequirePositive(context, "gravity_m_s2", gravity_m_s2);
  if (!(tip_over_limit_rad > 0.0 && tip_over_limit_rad < 1.5707963267948966))
    Fail(context, "tip_over_limit_rad", tip_over_limit_rad,
         "must lie in (0, pi/2): the Euler transform is singular at pitch = +-pi/2");
}

void RoverParameters::DeriveAll(const std::string& context) {
  body.inertia_xx_kgm2 = body.DerivedInertiaXx_kgm2();
  body.inertia_yy_kgm2 = body.DerivedInertiaYy_kgm2();
  body.inertia_zz_kgm2 = body.DerivedInertiaZz_kgm2();
  geometry.DeriveLayout(context + ".geometry");
  motor.torque_constant_Nm_per_A = motor.DerivedTorqueConstant_Nm_per_A();
  motor.back_emf_constant_Vs_per_rad = motor.DerivedBackEmfConstant_Vs_per_rad();
  motor.wheel_inertia_kgm2 = motor.DerivedWheelInertia_kgm2();
}

RoverParameters DefaultRoverParameters() { return RoverParameters{}; }

MotorParameters GlasgowMotorPreset() {
  MotorParameters m;
  m.resistance_ohm = 4.0;
  m.inductance_H = 0.1;
  m.gear_ratio = 1.0;
  m.shaft_torque_constant_Nm_per_A = 0.35;
  m.shaft_back_emf_constant_Vs_per_rad = 0.35;
  m.torque_constant_Nm_per_A = m.DerivedTorqueConstant_Nm_per_A();
  m.back_emf_constant_Vs_per_rad = m.DerivedBackEmfConstant_Vs_per_rad();
  m.gear_efficiency = 0.6;
  m.efficiency_current_slope_per_A = 0.133;
  m.efficiency_floor = 0.05;
  m.rotor_inertia_kgm2 = 0.0;
  m.output_inertia_kgm2 = 0.005;
  m.wheel_inertia_kgm2 = m.DerivedWheelInertia_kgm2();
  m.viscous_friction_Nms_per_rad = 0.008;
  return m;
}

}  // namespace roverhm
