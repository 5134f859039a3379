// RoverModel: analytic Jacobian vs finite differences, the input jump vs the right-hand side,
// static load sharing of the rocker-bogie, instantaneous power balance, output flags and root
// functions.
#include "core/plant/rover_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "core/plant/rover_plant_system.h"
#include "terrain/analytic_terrain.h"
#include "tests/core/plant/plant_test_util.h"
#include "tests/core/plant/test_terrains.h"

namespace roverhm {
namespace {

using plant_test::Flat;
using plant_test::MakeModel;
using plant_test::Uniform;
using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

std::shared_ptr<const Terrain> Slope(double slope_rad, double azimuth_rad) {
  PlaneTerrainOptions o;
  o.slope_rad = slope_rad;
  o.uphill_azimuth_rad = azimuth_rad;
  return std::make_shared<PlaneTerrain>(o);
}

// A random driving state near contact equilibrium at (x, y, yaw).
Vec RandomState(const RoverModel& model, Uniform& rnd, double x_m, double y_m, double yaw_rad,
                bool slow) {
  RoverWorkspace ws;
  Vec x = model.CalcRestingState(x_m, y_m, yaw_rad, ws);
  x(RoverState::kZ) += rnd(-1.5e-3, 1.5e-3);
  x(RoverState::kRoll) += rnd(-0.03, 0.03);
  x(RoverState::kPitch) += rnd(-0.03, 0.03);
  const double speed = slow ? 0.004 : 0.6;
  x(RoverState::kU) = rnd(-0.5 * speed, speed);
  x(RoverState::kV) = rnd(-0.15, 0.15) * speed;
  x(RoverState::kW) = rnd(-0.05, 0.05);
  x(RoverState::kP) = rnd(-0.2, 0.2);
  x(RoverState::kQ) = rnd(-0.2, 0.2);
  x(RoverState::kR) = rnd(-0.5, 0.5) * speed;
  for (int i = 0; i < kWheelCount; ++i) {
    x(RoverState::WheelSpeed(i)) = rnd(-2.0, 12.0) * speed;
    x(RoverState::MotorCurrent(i)) = rnd(-2.0, 3.0);
  }
  return x;
}

// Central differences, step h_k = 1e-6 max(1, |x_k|) (truncation ~h^2 f''' vs rounding ~eps/h).
Mat CentralDifferenceJacobian(const RoverModel& model, const RoverInputs& in,
                              const PlantFaultState& f, const Vec& x) {
  RoverWorkspace ws;
  Mat J(24, 24);
  Vec xp = x, xm = x, fp(24), fm(24);
  for (int k = 0; k < 24; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
    xp = x;
    xm = x;
    xp(k) += h;
    xm(k) -= h;
    model.CalcDerivatives(in, f, xp, fp, ws);
    model.CalcDerivatives(in, f, xm, fm, ws);
    J.col(k) = (fp - fm) / (2.0 * h);
  }
  return J;
}

struct JacobianCase {
  const char* name;
  std::shared_ptr<const Terrain> terrain;
  PlantFaultState faults;
  bool slow;
};

TEST(RoverModelJacobian, MatchesCentralDifferencesOnFlatSlopedAndCurvedTerrain) {
  PlantFaultState failed = PlantFaultState::FailedMotor(Wheel::kFrontLeft);
  PlantFaultState degraded;
  degraded.motor_torque_scale[4] = 0.5;
  degraded.friction_scale[4] = 3.0;
  const std::vector<JacobianCase> cases = {
      {"flat", Flat(), PlantFaultState{}, false},
      {"flat, near zero speed (slip regularisation)", Flat(), PlantFaultState{}, true},
      {"8 deg slope, uphill east", Slope(8.0 * M_PI / 180.0, M_PI / 2), PlantFaultState{}, false},
      {"wavy", std::make_shared<testing_terrain::WavyTerrain>(0.04, 3.0, 2.0, 0.3, 0.05),
       PlantFaultState{}, false},
      {"wavy, failed front-left motor",
       std::make_shared<testing_terrain::WavyTerrain>(0.04, 3.0, 2.0, 0.3, 0.05), failed, false},
      {"bump under a bogie, degraded middle-right motor",
       std::make_shared<testing_terrain::BumpTerrain>(0.05, -0.2, 0.03, 0.08), degraded, false},
  };
  // The autodiff Jacobian is exact to rounding; the reference carries the FD error. Measured
  // worst row error 1.4e-6 of the row's largest entry (near-zero-speed slip regularisation,
  // large third derivatives); 2e-5 leaves margin and still catches a wrong term (a missing or
  // mis-signed partial is O(1) of its entry).
  constexpr double kRowRelTolerance = 2e-5;
  Uniform rnd(20240611);
  const RoverInputs in = RoverInputs::Sides(3.0, 2.0);
  const auto pattern = RoverModel::JacobianPattern();
  std::set<std::pair<int, int>> structural;
  for (const auto& t : pattern) structural.insert({t.row(), t.col()});
  for (const auto& c : cases) {
    const auto model = MakeModel(c.terrain);
    for (int trial = 0; trial < 4; ++trial) {
      const Vec x = RandomState(*model, rnd, rnd(-1, 1), rnd(-1, 1), rnd(-M_PI, M_PI), c.slow);
      RoverWorkspace ws;
      Mat J(24, 24);
      model->CalcJacobian(in, c.faults, x, J, ws);
      const Mat Jfd = CentralDifferenceJacobian(*model, in, c.faults, x);
      for (int r = 0; r < 24; ++r) {
        const double scale = std::max(1.0, J.row(r).cwiseAbs().maxCoeff());
        const double err = (J.row(r) - Jfd.row(r)).cwiseAbs().maxCoeff();
        EXPECT_LE(err, kRowRelTolerance * scale)
            << c.name << " trial " << trial << " row " << RoverState::StateNames()[r] << "\n AD "
            << J.row(r) << "\n FD " << Jfd.row(r);
        for (int col = 0; col < 24; ++col) {
          if (J(r, col) != 0.0) {
            EXPECT_TRUE(structural.count({r, col}))
                << c.name << ": nonzero outside JacobianPattern at (" << r << ", " << col << ")";
          }
        }
      }
      // Values from the Jacobian path agree with the plain RHS.
      Vec f1(24), f2(24);
      Mat J2(24, 24);
      model->CalcDerivatives(in, c.faults, x, f1, ws);
      model->CalcDerivativesAndJacobian(in, c.faults, x, f2, J2, ws);
      EXPECT_LE((f1 - f2).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, f1.cwiseAbs().maxCoeff()));
    }
  }
}

// CalcInputJump is f(x; to) − f(x; from) at random driving states, nominal and with a failed
// (locked) and a degraded motor: the voltages enter only the currents' rows, linearly. The
// difference of two evaluations carries the rounding of the rows' other terms (R i, s Ke ω):
// 1e-12 relative to |f| is a few thousand ulps; every other row must agree exactly.
TEST(RoverModelInputJump, IsTheRightHandSideDifference) {
  const auto model = MakeModel(Flat());
  Uniform rnd(7);
  PlantFaultState faulty = PlantFaultState::FailedMotor(Wheel::kMiddleLeft);
  faulty.motor_torque_scale[Index(Wheel::kRearRight)] = 0.4;
  for (const PlantFaultState& faults : {PlantFaultState{}, faulty}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Vec x = RandomState(*model, rnd, rnd(-1, 1), rnd(-1, 1), rnd(-3, 3), false);
      RoverInputs from, to;
      for (int i = 0; i < kWheelCount; ++i) {
        from.motor_voltage_V[i] = rnd(-12, 12);
        to.motor_voltage_V[i] = from.motor_voltage_V[i] + rnd(-0.5, 0.5);
      }
      RoverWorkspace ws;
      Vec f_from(24), f_to(24), jump = Vec::Constant(24, 1e300);
      model->CalcDerivatives(from, faults, x, f_from, ws);
      model->CalcDerivatives(to, faults, x, f_to, ws);
      model->CalcInputJump(from, to, jump);
      for (int k = 0; k < 24; ++k) {
        bool current = false;
        for (int i = 0; i < kWheelCount; ++i) current = current || k == RoverState::MotorCurrent(i);
        if (current) {
          EXPECT_NEAR(jump(k), f_to(k) - f_from(k), 1e-12 * (1 + std::abs(f_to(k)) + std::abs(f_from(k))))
              << "state " << k << ", trial " << trial;
        } else {
          EXPECT_EQ(f_to(k), f_from(k)) << "state " << k << " sees the voltages";
          EXPECT_EQ(jump(k), 0.0) << "state " << k;
        }
      }
      EXPECT_GT(jump.cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(RoverModelJacobian, WritesIntoABlockOfALargerMatrix) {
  const auto model = MakeModel(Flat());
  RoverWorkspace ws;
  const Vec x = model->CalcRestingState(0, 0, 0, ws);
  Mat big = Mat::Constant(30, 30, 7.0), J(24, 24);
  model->CalcJacobian(RoverInputs::Uniform(1), PlantFaultState{}, x, big.block(3, 3, 24, 24), ws);
  model->CalcJacobian(RoverInputs::Uniform(1), PlantFaultState{}, x, J, ws);
  EXPECT_EQ((big.block(3, 3, 24, 24) - J).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(big(0, 0), 7.0);
  Vec xx = Vec::Zero(40), xd = Vec::Zero(40), xd1(24);
  xx.segment(10, 24) = x;
  model->CalcDerivatives(RoverInputs::Uniform(1), PlantFaultState{}, xx.segment(10, 24),
                         xd.segment(10, 24), ws);
  model->CalcDerivatives(RoverInputs::Uniform(1), PlantFaultState{}, x, xd1, ws);
  EXPECT_EQ((xd.segment(10, 24) - xd1).cwiseAbs().maxCoeff(), 0.0);
}

TEST(RoverModelStatics, RestOnFlatGroundCarriesWOver6PerWheelAtTheStaticSinkage) {
  const auto model = MakeModel(Flat());
  const RoverParameters& p = model->parameters();
  RoverWorkspace ws;
  const Vec x = model->CalcRestingState(2.0, -1.0, 0.7, ws);
  RoverOutputs out;
  model->CalcOutputs(RoverInputs::Uniform(0), PlantFaultState{}, x, ws, &out);
  const double N = p.Weight_N() / 6.0;
  const double k = p.contact.normal_stiffness_N_per_m, w = p.contact.penetration_smoothing_m;
  // f(delta) = k w softplus(delta / w) = N  =>  delta = w ln(e^(N/(k w)) - 1).
  const double sinkage = w * std::log(std::expm1(N / (k * w)));
  for (int i = 0; i < kWheelCount; ++i) {
    EXPECT_NEAR(out.wheels[i].normal_force_N, N, 1e-9 * N) << WheelName(i);
    EXPECT_NEAR(out.wheels[i].penetration_m, sinkage, 1e-12) << WheelName(i);
  }
  EXPECT_NEAR(x(RoverState::kZ), -(p.body.com_height_m - sinkage), 1e-12);
  EXPECT_LE(out.state_derivative.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(x(RoverState::kRoll), 0.0, 1e-12);
  EXPECT_NEAR(x(RoverState::kPitch), 0.0, 1e-12);
}

TEST(RoverModelStatics, LoadSharingFollowsLeverArmsNotARigidChassis) {
  // Wheels shifted forward of the CoM. Statics of a rocker-bogie with differential (both sides
  // alike): bogie splits equally (pivot midway), and the front/bogie split follows from pitch
  // equilibrium about the CoM: N_f = (W/2) (-x_b) / (x_f - x_b) = W/10, N_m = N_r = W/5.
  // A rigid six-spring chassis would instead give loads linear in x (N_m != N_r).
  RoverParameters p = DefaultRoverParameters();
  p.geometry.wheel_x_m = {0.30, 0.05, -0.20, 0.30, 0.05, -0.20};
  p.geometry.bogie_pivot_x_m = {-0.075, -0.075};
  p.geometry.rocker_pivot_x_m = {0.05, 0.05};
  const auto model = MakeModel(Flat(), p);
  RoverWorkspace ws;
  const Vec x = model->CalcRestingState(0, 0, 0, ws);
  RoverOutputs out;
  model->CalcOutputs(RoverInputs::Uniform(0), PlantFaultState{}, x, ws, &out);
  const double W = p.Weight_N();
  // The body settles nose-up/down by the sinkage difference, which moves the CoM over the
  // contacts by h_c sin(theta): use the world lever arms X_i = x_i cos(theta) + h_c sin(theta).
  const double th = x(RoverState::kPitch), hc = p.body.com_height_m;
  auto X = [&](int i) { return p.geometry.wheel_x_m[i] * std::cos(th) + hc * std::sin(th); };
  const double ratio = -(X(1) + X(2)) / X(0);  // f_f = ratio f_m
  const double fm = W / (2.0 * (2.0 + ratio)), ff = ratio * fm;
  EXPECT_NEAR(ff, W / 10, 0.01 * W / 10);  // the statics above, to first order in theta
  // Joint regularisation k_j moves each link moment by k_j * angle; with link angles ~0.01 rad
  // that is < 1e-3 N m, i.e. < 1e-2 N on the wheel loads.
  constexpr double kTolerance_N = 1e-2;
  for (int side = 0; side < 2; ++side) {
    EXPECT_NEAR(out.wheels[3 * side].normal_force_N, ff, kTolerance_N);
    EXPECT_NEAR(out.wheels[3 * side + 1].normal_force_N, fm, kTolerance_N);
    EXPECT_NEAR(out.wheels[3 * side + 2].normal_force_N, fm, kTolerance_N);
  }
  double sum = 0;
  for (const auto& w : out.wheels) sum += w.normal_force_N;
  EXPECT_NEAR(sum, W, 1e-9 * W);
}

TEST(RoverModelStatics, BogieArticulatesOverABumpAndKeepsItsLoadSplit) {
  const RoverParameters p = DefaultRoverParameters();
  // A 3 cm bump under the middle-left wheel.
  auto terrain = std::make_shared<testing_terrain::BumpTerrain>(0.0, -0.21, 0.03, 0.06);
  const auto model = MakeModel(terrain);
  RoverWorkspace ws;
  const Vec x = model->CalcRestingState(0, 0, 0, ws);
  RoverOutputs out;
  model->CalcOutputs(RoverInputs::Uniform(0), PlantFaultState{}, x, ws, &out);
  const double gamma = out.bogie_angle_rad[0];
  const double lever = p.geometry.wheel_x_m[1] - p.geometry.bogie_pivot_x_m[0];  // = 0.125
  // The left bogie pitches nose up by ~ bump / wheel spacing, the right one barely moves.
  EXPECT_GT(gamma, 0.05);
  EXPECT_LT(std::abs(out.bogie_angle_rad[1]), 0.2 * gamma);
  // Bogie moment balance about its pivot: lever (f_m - f_r) = tau_joint(gamma).
  const double fm = out.wheels[1].elastic_force_N, fr = out.wheels[2].elastic_force_N;
  EXPECT_NEAR(lever * (fm - fr), p.joints.Torque_Nm(gamma), 1e-9);
  EXPECT_NEAR(fm, fr, 0.01 * fm);  // the bump wheel does not take over the bogie's load
  // Differential: the left and right rocker moments about their pivots balance.
  const auto& E = model->SuspensionModes();
  double rocker = p.joints.Torque_Nm(out.differential_angle_rad);
  for (int i = 0; i < kWheelCount; ++i) rocker += E(i, 0) * out.wheels[i].elastic_force_N;
  EXPECT_NEAR(rocker, 0.0, 1e-9);
  // Every wheel stays loaded (a rigid chassis resting on a 3 cm bump with ~2.4 mm sinkage
  // would lift wheels off the ground).
  for (int i = 0; i < kWheelCount; ++i)
    EXPECT_GT(out.wheels[i].elastic_force_N, 0.3 * p.Weight_N() / 6) << WheelName(i);
}

TEST(RoverModelPower, InstantaneousBalanceHoldsAtRandomStates) {
  Uniform rnd(7);
  for (const auto& terrain :
       {Flat(), Slope(0.1, 0.4),
        std::shared_ptr<const Terrain>(
            std::make_shared<testing_terrain::WavyTerrain>(0.03, 4.0, 3.0, 0.0, 0.02))}) {
    const auto model = MakeModel(terrain);
    for (int trial = 0; trial < 5; ++trial) {
      const Vec x = RandomState(*model, rnd, rnd(-1, 1), rnd(-1, 1), rnd(-3, 3), trial == 0);
      PlantFaultState f =
          trial == 3 ? PlantFaultState::FailedMotor(Wheel::kMiddleRight) : PlantFaultState{};
      if (trial == 4) f.friction_scale[1] = 2.5;
      RoverInputs in;
      for (auto& v : in.motor_voltage_V) v = rnd(-6, 12);
      RoverWorkspace ws;
      RoverOutputs out;
      model->CalcOutputs(in, f, x, ws, &out);
      const RoverPowerTerms& pw = out.power;
      const double scale = std::abs(pw.electrical_input_W) + pw.copper_loss_W +
                           std::abs(pw.Dissipation_W()) + std::abs(pw.kinetic_energy_rate_W) +
                           std::abs(pw.potential_energy_rate_W) +
                           std::abs(pw.elastic_energy_rate_W) + std::abs(pw.magnetic_energy_rate_W);
      // Identity up to rounding of sums of O(scale) terms.
      EXPECT_LE(std::abs(pw.BalanceResidual_W()), 1e-11 * scale) << "trial " << trial;
      // Every dissipation term is a loss.
      EXPECT_GE(pw.gear_loss_W, -1e-12);
      EXPECT_GE(pw.slip_W, 0.0);
      EXPECT_GE(pw.lateral_friction_W, 0.0);
      EXPECT_GE(pw.rolling_resistance_W, 0.0);
      EXPECT_GE(pw.bearing_friction_W, 0.0);
      EXPECT_GE(pw.contact_damping_W, -1e-12);
      EXPECT_GE(pw.body_damping_W, 0.0);
    }
  }
}

TEST(RoverModelOutputs, LockedWheelHasNoSpinDynamicsAndDragsWithSlidingFriction) {
  const auto model = MakeModel(Flat());
  RoverWorkspace ws;
  Vec x = model->CalcRestingState(0, 0, 0, ws);
  x(RoverState::kU) = 0.25;
  for (int i = 0; i < kWheelCount; ++i) x(RoverState::WheelSpeed(i)) = 0.25 / 0.065;
  const PlantFaultState f = PlantFaultState::FailedMotor(Wheel::kFrontLeft);
  model->ApplyFaultOnset(f, x);
  EXPECT_EQ(x(RoverState::WheelSpeed(Wheel::kFrontLeft)), 0.0);
  RoverOutputs out;
  model->CalcOutputs(RoverInputs::Uniform(3), f, x, ws, &out);
  EXPECT_EQ(out.state_derivative(RoverState::WheelSpeed(Wheel::kFrontLeft)), 0.0);
  const WheelOutputs& w = out.wheels[0];
  EXPECT_EQ(w.motor_torque_Nm, 0.0);
  EXPECT_LT(w.slip, -1.0);  // locked: s -> -sqrt(2)
  const double mu = model->parameters().traction.peak_friction_coefficient;
  EXPECT_NEAR(w.longitudinal_force_N, -mu * w.normal_force_N, 1e-6 * w.normal_force_N);
}

TEST(RoverModelOutputs, FlagsWheelsOffTheTerrainAndRootsWitnessIt) {
  PlaneTerrainOptions o;
  o.bounds = {-1.0, 1.0, -1.0, 1.0};
  const auto model = MakeModel(std::make_shared<PlaneTerrain>(o));
  RoverWorkspace ws;
  Vec x = model->CalcRestingState(0.9, 0.0, 0.0, ws);  // front wheels at x = 1.15
  RoverOutputs out;
  model->CalcOutputs(RoverInputs::Uniform(0), PlantFaultState{}, x, ws, &out);
  EXPECT_FALSE(out.all_contacts_valid);
  EXPECT_EQ(out.invalid_contact_count, 2);
  EXPECT_FALSE(out.wheels[Index(Wheel::kFrontLeft)].terrain_valid);
  EXPECT_TRUE(out.wheels[Index(Wheel::kMiddleLeft)].terrain_valid);
  EXPECT_NEAR(out.terrain_margin_m, -0.15, 1e-3);
  EXPECT_GT(ws.invalid_terrain_samples, 0);
  Vec g(RoverModel::kRootCount);
  model->CalcRoots(x, g);
  EXPECT_NEAR(g(2), out.terrain_margin_m, 1e-12);
  x(RoverState::kRoll) = 0.5;
  model->CalcRoots(x, g);
  EXPECT_NEAR(g(0), M_PI / 4 - 0.5, 1e-15);
  EXPECT_GT(g(1), 0.0);
  EXPECT_EQ(RoverModel::RootName(1), "tip-over (pitch)");
}

TEST(RoverModelOutputs, AccelerometerReadsGravityAtRestAndGravityCompensatedZero) {
  const auto model = MakeModel(Slope(0.1, 0.0));
  RoverWorkspace ws;
  const Vec x = model->CalcRestingState(0, 0, 0, ws);  // facing uphill, pitched up 0.1 rad
  RoverOutputs out;
  model->CalcOutputs(RoverInputs::Uniform(0), PlantFaultState{}, x, ws, &out);
  const double g = model->parameters().gravity_m_s2;
  EXPECT_NEAR(x(RoverState::kPitch), 0.1, 1e-3);
  // Specific force balances gravity in the body's z: about -g cos(theta).
  EXPECT_NEAR(out.specific_force_B_m_s2(2), -g * std::cos(x(RoverState::kPitch)), 1e-6);
  // Compensated x acceleration equals the actual u' (the rover starts to creep back).
  EXPECT_NEAR(out.acceleration_B_m_s2(0), out.state_derivative(RoverState::kU), 1e-12);
}

TEST(RoverPlantSystem, ExposesJacobianPatternRootsAndValidatesFaults) {
  RoverPlantSystem sys(MakeModel(Flat()));
  EXPECT_EQ(sys.StateSize(), 24);
  EXPECT_TRUE(sys.HasDenseJacobian());
  EXPECT_EQ(sys.RootCount(), 3);
  for (auto d : sys.RootDirections()) EXPECT_EQ(d, RootDirection::kFalling);
  EXPECT_EQ(sys.RootName(0), "tip-over (roll)");
  EXPECT_FALSE(sys.JacobianPattern().empty());
  PlantFaultState bad;
  bad.motor_torque_scale[0] = -0.1;
  EXPECT_THROW(sys.SetFaults(bad), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
