// Parameter validation: every bad value is rejected with a message naming the field and value.
#include "core/plant/rover_parameters.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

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
  ExpectRejected(With([](RoverParameters& p) { p.body.inertia_per_mass_yy_m2 = -0.1; }),
                 {"rover.body.inertia_per_mass_yy_m2", "-0.1"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.shaft_torque_constant_Nm_per_A = 0.0; }),
                 {"rover.motor.shaft_torque_constant_Nm_per_A", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.motor.rotor_inertia_kgm2 = -1e-6; }),
                 {"rover.motor.rotor_inertia_kgm2", ">= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.gravity_m_s2 = 0.0; }),
                 {"rover.gravity_m_s2", "= 0"});
  ExpectRejected(With([](RoverParameters& p) { p.tip_over_limit_rad = 1.6; }),
                 {"tip_over_limit_rad", "1.6", "pi/2"});
  ExpectRejected(With([](RoverParameters& p) { p.body.com_height_m = 0.05; }),
                 {"body.com_height_m", "0.05", "wheel_radius_m"});
}

// The derived fields (inertia, layout, wheel-referred motor constants) at the default physical
// parameters are the constants the rover had before they were derived, to the last bit: a
// DeriveAll of the defaults changes nothing, so every run of the default rover is unchanged.
TEST(RoverParameters, DeriveAllAtTheDefaultsReproducesTheConstantsExactly) {
  RoverParameters p = DefaultRoverParameters();
  p.DeriveAll();
  EXPECT_EQ(p.body.inertia_xx_kgm2, 0.31);
  EXPECT_EQ(p.body.inertia_yy_kgm2, 0.47);
  EXPECT_EQ(p.body.inertia_zz_kgm2, 0.60);
  EXPECT_EQ(p.motor.torque_constant_Nm_per_A, 0.55);
  EXPECT_EQ(p.motor.back_emf_constant_Vs_per_rad, 0.55);
  EXPECT_EQ(p.motor.wheel_inertia_kgm2, 3.0e-3);
  const std::array<double, kWheelCount> x = {0.25, 0.0, -0.25, 0.25, 0.0, -0.25};
  const std::array<double, kWheelCount> y = {-0.21, -0.21, -0.21, 0.21, 0.21, 0.21};
  EXPECT_EQ(p.geometry.wheel_x_m, x);
  EXPECT_EQ(p.geometry.wheel_y_m, y);
  EXPECT_EQ(p.geometry.rocker_pivot_x_m, (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(p.geometry.bogie_pivot_x_m, (std::array<double, 2>{-0.125, -0.125}));
  // The Glasgow motor: shaft = wheel constants (N = 1), J all after the gear.
  MotorParameters g = GlasgowMotorPreset();
  EXPECT_EQ(g.DerivedTorqueConstant_Nm_per_A(), 0.35);
  EXPECT_EQ(g.DerivedBackEmfConstant_Vs_per_rad(), 0.35);
  EXPECT_EQ(g.DerivedWheelInertia_kgm2(), 0.005);
}

// Hand values are decimal; 1e-12 relative is a few ulps of the products below.
constexpr double kRoundOff = 1e-12;

TEST(RoverParameters, EachPhysicalParameterMovesItsDerivedQuantities) {
  {
    // Mass 23 kg at the default distribution: I = 23 x 0.31 / 11.5 = 0.62, 0.94, 1.2 kg m^2.
    RoverParameters p = DefaultRoverParameters();
    p.body.mass_kg = 23.0;
    p.DeriveAll();
    EXPECT_NEAR(p.body.inertia_xx_kgm2, 0.62, 0.62 * kRoundOff);
    EXPECT_NEAR(p.body.inertia_yy_kgm2, 0.94, 0.94 * kRoundOff);
    EXPECT_NEAR(p.body.inertia_zz_kgm2, 1.2, 1.2 * kRoundOff);
  }
  {
    // k_z^2 = 0.08 m^2 at 11.5 kg: Iz = 0.92 kg m^2; the other axes untouched.
    RoverParameters p = DefaultRoverParameters();
    p.body.inertia_per_mass_zz_m2 = 0.08;
    p.DeriveAll();
    EXPECT_NEAR(p.body.inertia_zz_kgm2, 0.92, 0.92 * kRoundOff);
    EXPECT_EQ(p.body.inertia_xx_kgm2, 0.31);
  }
  {
    // Gear ratio 100 at the default shaft: Kt = Ke = 100 x 0.011 = 1.1,
    // J = 100^2 x 1e-6 + 5e-4 = 0.0105 kg m^2.
    RoverParameters p = DefaultRoverParameters();
    p.motor.gear_ratio = 100.0;
    p.DeriveAll();
    EXPECT_NEAR(p.motor.torque_constant_Nm_per_A, 1.1, 1.1 * kRoundOff);
    EXPECT_NEAR(p.motor.back_emf_constant_Vs_per_rad, 1.1, 1.1 * kRoundOff);
    EXPECT_NEAR(p.motor.wheel_inertia_kgm2, 0.0105, 0.0105 * kRoundOff);
  }
  {
    // Shaft kt 0.02 -> Kt = 50 x 0.02 = 1.0 (Ke stays 0.55); ke 0.012 -> Ke = 0.6;
    // rotor 2e-6 -> J = 2500 x 2e-6 + 5e-4 = 5.5e-3; output 1e-3 -> J = 2.5e-3 + 1e-3 = 3.5e-3.
    RoverParameters p = DefaultRoverParameters();
    p.motor.shaft_torque_constant_Nm_per_A = 0.02;
    p.motor.shaft_back_emf_constant_Vs_per_rad = 0.012;
    p.motor.rotor_inertia_kgm2 = 2e-6;
    p.DeriveAll();
    EXPECT_NEAR(p.motor.torque_constant_Nm_per_A, 1.0, kRoundOff);
    EXPECT_NEAR(p.motor.back_emf_constant_Vs_per_rad, 0.6, 0.6 * kRoundOff);
    EXPECT_NEAR(p.motor.wheel_inertia_kgm2, 5.5e-3, 5.5e-3 * kRoundOff);
    p.motor.rotor_inertia_kgm2 = 1e-6;
    p.motor.output_inertia_kgm2 = 1e-3;
    p.DeriveAll();
    EXPECT_NEAR(p.motor.wheel_inertia_kgm2, 3.5e-3, 3.5e-3 * kRoundOff);
  }
  {
    // W = 0.6, T = 0.5, B = 0.3, R_l = 0.45, a = 0.3, c = 0.02:
    //   front 0.02 + 0.3 = 0.32, rear 0.02 - 0.3 = -0.28, middle -0.28 + 0.3 = 0.02,
    //   bogie pivot 0.32 - 0.45 = -0.13, rocker pivot 0.32 - 0.3 = 0.02, y = -+0.25.
    RoverParameters p = DefaultRoverParameters();
    SuspensionGeometry& g = p.geometry;
    g.wheelbase_m = 0.6;
    g.track_m = 0.5;
    g.bogie_length_m = 0.3;
    g.rocker_length_m = 0.45;
    g.rocker_front_arm_m = 0.3;
    g.wheelbase_centre_x_m = 0.02;
    p.DeriveAll();
    for (int side = 0; side < 2; ++side) {
      EXPECT_NEAR(g.wheel_x_m[3 * side], 0.32, kRoundOff);
      EXPECT_NEAR(g.wheel_x_m[3 * side + 1], 0.02, kRoundOff);
      EXPECT_NEAR(g.wheel_x_m[3 * side + 2], -0.28, kRoundOff);
      EXPECT_NEAR(g.bogie_pivot_x_m[side], -0.13, kRoundOff);
      EXPECT_NEAR(g.rocker_pivot_x_m[side], 0.02, kRoundOff);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(g.wheel_y_m[3 * side + k], side == 0 ? -0.25 : 0.25);
    }
    EXPECT_NEAR(g.Wheelbase(), 0.6, kRoundOff);
    EXPECT_NEAR(g.TrackWidth(), 0.5, kRoundOff);
    EXPECT_NO_THROW(p.Validate());
  }
}

// Lengths that describe no rocker-bogie are refused naming the length and the bound.
TEST(RoverParameters, DeriveLayoutRefusesImpossibleGeometryNamingTheKey) {
  const auto refused = [](const std::function<void(SuspensionGeometry&)>& edit,
                          const std::vector<std::string>& fragments) {
    RoverParameters p = DefaultRoverParameters();
    edit(p.geometry);
    try {
      p.DeriveAll();
      FAIL() << "expected std::invalid_argument mentioning " << fragments.front();
    } catch (const std::invalid_argument& e) {
      for (const auto& f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  };
  refused([](SuspensionGeometry& g) { g.bogie_length_m = 0.5; }, {"rover.geometry.bogie_length_m", "0.5", "wheelbase_m"});
  // R_l must lie in (W - B, W) = (0.25, 0.5).
  refused([](SuspensionGeometry& g) { g.rocker_length_m = 0.2; }, {"rover.geometry.rocker_length_m", "0.2", "0.25"});
  refused([](SuspensionGeometry& g) { g.rocker_length_m = 0.5; }, {"rover.geometry.rocker_length_m", "0.5"});
  refused([](SuspensionGeometry& g) { g.rocker_front_arm_m = 0.375; },
          {"rover.geometry.rocker_front_arm_m", "0.375", "rocker_length_m"});
  refused([](SuspensionGeometry& g) { g.track_m = 0.0; }, {"rover.geometry.track_m", "> 0"});
  refused([](SuspensionGeometry& g) { g.wheelbase_centre_x_m = NAN; }, {"rover.geometry.wheelbase_centre_x_m"});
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
