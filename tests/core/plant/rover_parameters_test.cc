// Parameter validation: every bad value is rejected with a message naming the field and value.
#include "core/plant/rover_parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "core/plant/rover_model.h"

namespace roverhm {
namespace {

// Expects Validate() to throw std::invalid_argument whose message contains every fragment.
void ExpectRejected(const RoverParameters& p, const std::vector<std::string>& fragments) {
  try {
    p.Validate();
    FAIL() << "expected std::invalid_argument mentioning " << fragments.front();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg;
  }
}

RoverParameters With(const std::function<void(RoverParameters&)>& edit) {
  RoverParameters p = DefaultRoverParameters();
  edit(p);
  return p;
}

TEST(RoverParameters, DefaultsAndGlasgowPresetAreValid) {
  EXPECT_NO_THROW(DefaultRoverParameters().Validate());
  RoverParameters p = DefaultRoverParameters();
  p.motor = GlasgowMotorPreset();
  EXPECT_NO_THROW(p.Validate());
}

TEST(RoverParameters, DefaultMotorIsTheRealistic12VGearmotor) {
  const MotorParameters m = DefaultRoverParameters().motor;
  // docs/model.md §2.9: R ~ 2.2 ohm, L ~ 1-2 mH with L/R <~ 1 ms, output Kt ~ 0.37 N m/A,
  // Ke ~ 0.55 V s/rad.
  EXPECT_NEAR(m.resistance_ohm, 2.2, 1e-12);
  EXPECT_LE(m.inductance_H / m.resistance_ohm, 1e-3);
  EXPECT_GE(m.inductance_H, 1e-3);
  EXPECT_NEAR(m.OutputTorqueConstant(), 0.37, 0.005);
  EXPECT_NEAR(m.back_emf_constant_Vs_per_rad, 0.55, 1e-12);
  EXPECT_DOUBLE_EQ(m.gear_ratio, 50.0);
}

TEST(RoverParameters, GlasgowPresetHasPublishedValues) {
  const MotorParameters m = GlasgowMotorPreset();
  EXPECT_DOUBLE_EQ(m.resistance_ohm, 4.0);
  EXPECT_DOUBLE_EQ(m.inductance_H, 0.1);
  EXPECT_DOUBLE_EQ(m.torque_constant_Nm_per_A, 0.35);
  EXPECT_DOUBLE_EQ(m.back_emf_constant_Vs_per_rad, 0.35);
  EXPECT_DOUBLE_EQ(m.wheel_inertia_kgm2, 0.005);
  EXPECT_DOUBLE_EQ(m.viscous_friction_Nms_per_rad, 0.008);
  EXPECT_DOUBLE_EQ(m.gear_efficiency, 0.6);
  EXPECT_DOUBLE_EQ(m.efficiency_current_slope_per_A, 0.133);
}

TEST(RoverParameters, DefaultGeometryIsSmallPer) {
  const RoverParameters p = DefaultRoverParameters();
  EXPECT_GE(p.body.mass_kg, 10.0);
  EXPECT_LE(p.body.mass_kg, 15.0);
  EXPECT_GE(p.geometry.length_m, 0.5);
  EXPECT_LE(p.geometry.length_m, 0.7);
  EXPECT_NEAR(p.geometry.TrackWidth(), 0.42, 1e-12);
  EXPECT_NEAR(p.geometry.Wheelbase(), 0.50, 1e-12);
  EXPECT_DOUBLE_EQ(p.gravity_m_s2, 3.721);
}

TEST(RoverParameters, RejectsNonPhysicalValuesNamingFieldAndValue) {
  ExpectRejected(With([](RoverParameters& p) { p.body.mass_kg = -2.5; }),
                 {"rover.body.mass_kg", "-2.5", "> 0"});
  ExpectRejected(With([](RoverParameters& p) { p.body.inertia_zz_kgm2 = 0.0; }),
                 {"inertia_zz_kgm2", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.wheel_radius_m = 0.0; }),
                 {"rover.geometry.wheel_radius_m", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.length_m = -0.1; }),
                 {"length_m", "-0.1"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.length_m = 0.3; }),
                 {"length_m", "0.3", "wheelbase"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.bogie_pivot_x_m[1] = 0.1; }),
                 {"bogie_pivot_x_m[1] (right)", "0.1", "between"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.rocker_pivot_x_m[0] = 0.3; }),
                 {"rocker_pivot_x_m[0] (left)", "0.3"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.wheel_y_m[1] = 0.2; }),
                 {"wheel_y_m[1] (middle-left)", "0.2", "y < 0"});
  ExpectRejected(With([](RoverParameters& p) { p.geometry.wheel_x_m[0] = NAN; }),
                 {"wheel_x_m[0] (front-left)", "nan"});
  ExpectRejected(With([](RoverParameters& p) { p.contact.normal_stiffness_N_per_m = -1.0; }),
                 {"rover.contact.normal_stiffness_N_per_m", "-1"});
  ExpectRejected(With([](RoverParameters& p) { p.contact.normal_damping_Ns_per_m = -3.0; }),
                 {"normal_damping_Ns_per_m", "-3", ">= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.contact.penetration_smoothing_m = 0.0; }),
                 {"penetration_smoothing_m"});
  ExpectRejected(With([](RoverParameters& p) { p.traction.slip_scale = 0.0; }),
                 {"rover.traction.slip_scale", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.traction.peak_friction_coefficient = -0.6; }),
                 {"peak_friction_coefficient", "-0.6"});
  ExpectRejected(With([](RoverParameters& p) { p.damping.surge_Ns_per_m = -1.0; }),
                 {"rover.damping.surge_Ns_per_m", "-1"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.resistance_ohm = 0.0; }),
                 {"rover.motor.resistance_ohm", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.inductance_H = -1e-3; }),
                 {"inductance_H", "-0.001"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.gear_efficiency = 1.2; }),
                 {"gear_efficiency", "1.2", "<= 1"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.gear_ratio = 0.5; }), {"gear_ratio", "0.5"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.efficiency_floor = 0.9; }),
                 {"efficiency_floor", "0.9"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.wheel_inertia_kgm2 = 0.0; }),
                 {"wheel_inertia_kgm2"});
  ExpectRejected(With([](RoverParameters& p) { p.gravity_m_s2 = 0.0; }),
                 {"rover.gravity_m_s2", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.tip_over_limit_rad = 1.6; }),
                 {"tip_over_limit_rad", "1.6", "pi/2"});
  ExpectRejected(With([](RoverParameters& p) { p.body.com_height_m = 0.05; }),
                 {"body.com_height_m", "0.05", "wheel_radius_m"});
}

TEST(RoverParameters, ModelConstructorValidates) {
  RoverParameters p = DefaultRoverParameters();
  p.body.mass_kg = -1.0;
  EXPECT_THROW(RoverModel(p, nullptr), std::invalid_argument);
}

TEST(PlantFaultState, RejectsOutOfRangeScales) {
  PlantFaultState f;
  EXPECT_NO_THROW(f.Validate());
  EXPECT_TRUE(f.IsNominal());
  f.motor_torque_scale[2] = 1.5;
  try {
    f.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("motor_torque_scale[2] (rear-left) = 1.5"), std::string::npos) << msg;
  }
  f = PlantFaultState{};
  f.friction_scale[4] = -1.0;
  EXPECT_THROW(f.Validate(), std::invalid_argument);
}

TEST(PlantFaultState, FailedMotorIsZeroTorqueAndLocked) {
  const PlantFaultState f = PlantFaultState::FailedMotor(Wheel::kFrontLeft);
  EXPECT_FALSE(f.IsNominal());
  EXPECT_EQ(f.motor_torque_scale[0], 0.0);
  EXPECT_TRUE(f.wheel_locked[0]);
  for (int i = 1; i < kWheelCount; ++i) {
    EXPECT_EQ(f.motor_torque_scale[i], 1.0);
    EXPECT_FALSE(f.wheel_locked[i]);
  }
}

}  // namespace
}  // namespace roverhm
