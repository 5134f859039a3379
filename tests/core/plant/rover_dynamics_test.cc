// Rover plant integrated with CVODE BDF: straight-line symmetry, steady speed per volt against
// the closed-form drive balance on flat ground and on a slope, integrated power balance,
// motor-failure yaw, rest, and the tip-over witness.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/plant/rover_model.h"
#include "core/plant/rover_plant_system.h"
#include "integrators/integrator.h"
#include "terrain/analytic_terrain.h"
#include "tests/core/plant/plant_test_util.h"
#include "tests/core/plant/test_terrains.h"

namespace roverhm {
namespace {

using plant_test::Flat;
using plant_test::MakeModel;
using Vec = Eigen::VectorXd;

IntegratorOptions BdfOptions(double rtol, double atol_scale) {
  IntegratorOptions o;
  o.method = IntegrationMethod::kCvodeBdf;
  o.rtol = rtol;
  o.atol_vector.assign(RoverState::kSize, atol_scale);  // m, rad, m/s, rad/s
  for (int i = 0; i < kWheelCount; ++i) {
    o.atol_vector[RoverState::WheelSpeed(i)] = 10 * atol_scale;    // rad/s, ~4 rad/s nominal
    o.atol_vector[RoverState::MotorCurrent(i)] = 10 * atol_scale;  // A
  }
  o.jacobian = JacobianKind::kAnalytic;
  return o;
}

// Integrates the plant under held inputs from t0 to t1; fails the test on solver failure.
Vec Integrate(RoverPlantSystem& sys, Integrator& integ, double t0, const Vec& x0, double t1) {
  integ.Reset(t0, x0);
  const AdvanceResult r = integ.AdvanceTo(t1);
  EXPECT_EQ(r.status, AdvanceStatus::kReachedStop) << r.message;
  return integ.state();
}

// Closed-form steady straight-line drive (all wheels alike, load N per wheel): with slip s and
// wheel speed omega at forward speed v,
//   i = (V - Ke omega) / R                                  (L di/dt = 0)
//   eta Kt i - b omega - r C_rr N tanh(r omega / v_rr) = r F_t   (J domega/dt = 0)
//   F_t = mu N tanh(s / s0),  s = (r omega - v) / sqrt(((r omega)^2 + v^2)/2 + v_eps^2)
//   6 F_t = d_u v + d_uu v^2 + W sin(alpha)                 (body surge balance on a grade)
// Given v the body balance fixes F_t, hence s, hence omega (1-D Newton); bisection on v then
// closes the wheel torque balance. The efficiency gate tanh(Kt i omega / P_eps) is 1 to
// 1e-17 at these powers; eta(i) is MotorParameters::Efficiency (constant for the default
// motor, 0.6 - 0.133 |i| smoothed for the Glasgow one).
double ClosedFormSteadySpeed(const RoverParameters& p, double V, double grade_rad) {
  const auto& T = p.traction;
  const auto& M = p.motor;
  const double r = p.geometry.wheel_radius_m, W = p.Weight_N();
  const double N = W * std::cos(grade_rad) / 6.0;
  auto omega_for = [&](double v) {
    const double Ft = (p.damping.surge_Ns_per_m * v + p.damping.quadratic_surge_Ns2_per_m2 * v * v +
                       W * std::sin(grade_rad)) /
                      6.0;
    const double s = T.slip_scale * std::atanh(Ft / (T.peak_friction_coefficient * N));
    double om = v / r;
    for (int it = 0; it < 60; ++it) {  // g(om) = r om - v - s D(om)
      const double rim = r * om;
      const double D = std::sqrt(0.5 * (rim * rim + v * v) +
                                 T.slip_regularisation_m_s * T.slip_regularisation_m_s);
      const double g = rim - v - s * D;
      const double dg = r - s * 0.5 * r * rim / D;
      om -= g / dg;
    }
    return std::make_pair(om, Ft);
  };
  auto torque_residual = [&](double v) {
    const auto [om, Ft] = omega_for(v);
    const double i = (V - M.back_emf_constant_Vs_per_rad * om) / M.resistance_ohm;
    return M.Efficiency(i) * M.torque_constant_Nm_per_A * i - M.viscous_friction_Nms_per_rad * om -
           r * T.rolling_resistance_coefficient * N *
               std::tanh(r * om / T.rolling_resistance_smoothing_m_s) -
           r * Ft;
  };
  double lo = 0.01, hi = 2.0;  // residual > 0 at lo (accelerating), < 0 at hi
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (torque_residual(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Speed(const Vec& x) { return std::hypot(x(RoverState::kU), x(RoverState::kV)); }

TEST(RoverDynamics, EqualVoltagesOnFlatGroundDriveAStraightLine) {
  auto model = MakeModel(Flat());
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-7, 1e-9));
  const Vec x0 = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
  sys.SetInputs(RoverInputs::Uniform(3.0));
  const Vec x = Integrate(sys, *integ, 0.0, x0, 10.0);
  EXPECT_GT(x(RoverState::kX), 2.0);  // it does drive (~0.3 m/s)
  // Left and right are mirror images, so any drift is numerical: rounding-level, far below
  // these bounds (a sign slip between sides would give metres and radians).
  EXPECT_LT(std::abs(x(RoverState::kY)), 1e-6);
  EXPECT_LT(std::abs(x(RoverState::kYaw)), 1e-6);
  EXPECT_LT(std::abs(x(RoverState::kRoll)), 1e-6);
}

TEST(RoverDynamics, SteadySpeedPerVoltMatchesTheClosedFormDriveBalance) {
  auto model = MakeModel(Flat());
  const RoverParameters& p = model->parameters();
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-8, 1e-10));
  const Vec x0 = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
  // The closed form assumes W/6 on every wheel; while driving, the traction at ground level
  // (~2.6 N in total) pitches ~0.9 N of load rearwards (h_c sum(F_t) / wheelbase). Speed
  // depends on the load split only at second order, because the motor torque is linear in
  // omega and the rolling resistance sums to C_rr W: measured 3e-7 (2 V) to 2.5e-6 (6 V).
  constexpr double kRelTolerance = 2e-5;
  for (double V : {2.0, 2.4, 6.0}) {
    sys.SetInputs(RoverInputs::Uniform(V));
    const Vec x = Integrate(sys, *integ, 0.0, x0, 15.0);  // vehicle time constant ~0.12 s
    const double expected = ClosedFormSteadySpeed(p, V, 0.0);
    EXPECT_NEAR(Speed(x), expected, kRelTolerance * expected) << "V = " << V;
    // And it is steady: no acceleration left.
    Vec xdot(24);
    sys.CalcDerivatives(0, x, xdot);
    EXPECT_LT(std::abs(xdot(RoverState::kU)), 1e-6) << "V = " << V;
  }
  // The default is sized so that the paper's nominal 0.25 m/s needs a few volts of 12.
  EXPECT_NEAR(ClosedFormSteadySpeed(p, 2.4, 0.0), 0.25, 0.03);
}

TEST(RoverDynamics, GlasgowMotorSteadySpeedFollowsItsCurrentDependentEfficiency) {
  RoverParameters p = DefaultRoverParameters();
  p.motor = GlasgowMotorPreset();  // L/R = 25 ms, J R / (eta Kt Ke) ~ 0.8 s
  auto model = MakeModel(Flat(), p);
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-8, 1e-10));
  const Vec x0 = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
  for (double V : {3.0, 9.0}) {
    sys.SetInputs(RoverInputs::Uniform(V));
    const Vec x = Integrate(sys, *integ, 0.0, x0, 20.0);
    const double expected = ClosedFormSteadySpeed(p, V, 0.0);
    // Same second-order load-split argument as for the default motor; measured 8e-7 (3 V) to
    // 8e-6 (9 V, ~1 m/s).
    EXPECT_NEAR(Speed(x), expected, 3e-5 * expected) << "V = " << V;
    RoverOutputs out;
    model->CalcOutputs(sys.inputs(), PlantFaultState{}, x, sys.workspace(), &out);
    const double i = x(RoverState::MotorCurrent(0));
    EXPECT_NEAR(out.wheels[0].efficiency, p.motor.Efficiency(i), 1e-14);
    // The linear law 0.6 - 0.133 i holds to ~0.133 i_e^2 / (2 i) in the useful range.
    EXPECT_NEAR(out.wheels[0].efficiency, 0.6 - 0.133 * std::abs(i), 1e-4) << "i = " << i;
  }
}

TEST(RoverDynamics, SteadySpeedOnASlopeShiftsByTheGradeResistance) {
  const double grade = 5.0 * M_PI / 180.0;
  PlaneTerrainOptions o;
  o.slope_rad = grade;
  o.uphill_azimuth_rad = 0.0;  // uphill towards north, the rover's heading
  auto slope = MakeModel(std::make_shared<PlaneTerrain>(o));
  auto flat = MakeModel(Flat());
  const RoverParameters& p = slope->parameters();
  const double V = 4.0;
  double v_sim[2];
  int k = 0;
  for (const auto& model : {flat, slope}) {
    RoverPlantSystem sys(model);
    auto integ = MakeIntegrator(sys, BdfOptions(1e-8, 1e-10));
    const Vec x0 = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
    sys.SetInputs(RoverInputs::Uniform(V));
    v_sim[k++] = Speed(Integrate(sys, *integ, 0.0, x0, 15.0));
  }
  const double v_flat = ClosedFormSteadySpeed(p, V, 0.0);
  const double v_slope = ClosedFormSteadySpeed(p, V, grade);
  // On the grade the weight's along-slope component also acts at CoM height, moving ~1.3 N of
  // load rearwards (dN/N ~ 0.2) at a larger slip (s ~ 0.025): second-order effect
  // (dN/N)^2 s ~ 1e-3 in slip, measured 2.8e-4 in speed; 1e-3 of the speed.
  constexpr double kRelTolerance = 1e-3;
  EXPECT_NEAR(v_sim[0], v_flat, kRelTolerance * v_flat);
  EXPECT_NEAR(v_sim[1], v_slope, kRelTolerance * v_slope);
  // The predicted shift itself (~12% slower uphill), to 2% of the shift.
  EXPECT_GT(v_flat - v_slope, 0.05 * v_flat);
  EXPECT_NEAR(v_sim[0] - v_sim[1], v_flat - v_slope, 0.02 * (v_flat - v_slope));
}

// The plant plus three energy accumulators integrated alongside it:
//   E_in' = sum V i,  E_cu' = sum R i^2,  E_diss' = total dissipation.
class EnergyAccountingSystem final : public OdeSystem {
 public:
  explicit EnergyAccountingSystem(std::shared_ptr<const RoverModel> m) : model_(std::move(m)) {}
  RoverInputs inputs;
  PlantFaultState faults;
  int StateSize() const override { return RoverState::kSize + 3; }
  void CalcDerivatives(double, const Eigen::Ref<const Vec>& x,
                       Eigen::Ref<Vec> xdot) const override {
    RoverOutputs out;
    model_->CalcOutputs(inputs, faults, x.head(RoverState::kSize), ws_, &out);
    xdot.head(RoverState::kSize) = out.state_derivative;
    xdot(24) = out.power.electrical_input_W;
    xdot(25) = out.power.copper_loss_W;
    xdot(26) = out.power.Dissipation_W();
  }
  double StoredEnergy(const Vec& x) const {
    RoverOutputs out;
    model_->CalcOutputs(inputs, faults, x.head(RoverState::kSize), ws_, &out);
    return out.power.StoredEnergy_J();
  }

 private:
  std::shared_ptr<const RoverModel> model_;
  mutable RoverWorkspace ws_;
};

TEST(RoverDynamics, IntegratedPowerBalanceClosesToIntegratorTolerance) {
  auto model = MakeModel(std::make_shared<testing_terrain::WavyTerrain>(0.03, 2.0, 1.5, 0.4, 0.03));
  EnergyAccountingSystem sys(model);
  IntegratorOptions o = BdfOptions(1e-9, 1e-11);
  o.atol_vector.resize(27, 1e-10);  // joules
  o.jacobian = JacobianKind::kDifferenceQuotient;
  auto integ = MakeIntegrator(sys, o);
  RoverWorkspace ws;
  Vec x = Vec::Zero(27);
  x.head(24) = model->CalcRestingState(0.0, 0.0, 0.3, ws);
  const double E0 = sys.StoredEnergy(x);
  // Skid-steer, reverse, a failed wheel and extra friction: every term of the balance moves.
  struct Phase {
    double t_end, left_V, right_V;
    int failed;
  };
  const std::vector<Phase> phases = {
      {1.0, 6, 6, -1}, {2.0, 8, 2, -1}, {3.0, -3, 5, 2}, {4.0, 4, 4, 0}};
  double t = 0;
  for (const Phase& ph : phases) {
    sys.inputs = RoverInputs::Sides(ph.left_V, ph.right_V);
    sys.faults = PlantFaultState{};
    if (ph.failed >= 0) {
      sys.faults = PlantFaultState::FailedMotor(static_cast<Wheel>(ph.failed));
      sys.faults.friction_scale[4] = 3.0;
      Eigen::Ref<Vec> xr = x.head(24);
      model->ApplyFaultOnset(sys.faults, xr);  // kinetic energy of that wheel leaves here
    }
    const double E_before = sys.StoredEnergy(x);
    const double in0 = x(24), cu0 = x(25), di0 = x(26);
    integ->Reset(t, x);
    const AdvanceResult r = integ->AdvanceTo(ph.t_end);
    ASSERT_EQ(r.status, AdvanceStatus::kReachedStop) << r.message;
    x = integ->state();
    t = ph.t_end;
    const double dE = sys.StoredEnergy(x) - E_before;
    const double supplied = (x(24) - in0) - (x(25) - cu0) - (x(26) - di0);
    // Both sides come from the same integration, so their mismatch is the global error:
    // measured <= 9e-10 of the energy exchanged at rtol = 1e-9; 2e-8 leaves margin, while a
    // missing or mis-signed power term would be O(0.1 W x 1 s) = 1e-2 of it.
    const double scale = std::abs(x(24) - in0) + std::abs(x(26) - di0);
    EXPECT_NEAR(dE, supplied, 2e-8 * scale) << "phase ending " << ph.t_end;
    EXPECT_GT(x(26) - di0, 0.0);
  }
  EXPECT_GT(std::abs(sys.StoredEnergy(x) - E0), 0.01);  // the run did exchange energy
}

TEST(RoverDynamics, FailedFrontLeftMotorYawsTheRoverTowardsTheFailedSide) {
  auto model = MakeModel(Flat());
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-7, 1e-9));
  Vec x = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
  sys.SetInputs(RoverInputs::Uniform(3.0));
  x = Integrate(sys, *integ, 0.0, x, 2.0);
  const double yaw_at_onset = x(RoverState::kYaw), y_at_onset = x(RoverState::kY);
  const PlantFaultState failed = PlantFaultState::FailedMotor(Wheel::kFrontLeft);
  sys.SetFaults(failed);
  model->ApplyFaultOnset(failed, x);
  x = Integrate(sys, *integ, 2.0, x, 10.0);
  // NED: yaw is positive clockwise from above, so turning left (towards the failed left
  // wheel) decreases yaw and moves the rover west (y < 0) of its northward line.
  const double turn = x(RoverState::kYaw) - yaw_at_onset;
  EXPECT_LT(turn, -0.1) << "yaw change " << turn << " rad";
  EXPECT_LT(x(RoverState::kY) - y_at_onset, -0.05);
  EXPECT_EQ(x(RoverState::WheelSpeed(Wheel::kFrontLeft)), 0.0);
  EXPECT_GT(x(RoverState::kX), 1.0);  // still makes progress on five wheels
}

TEST(RoverDynamics, ZeroVoltageOnFlatGroundStaysAtRestAtTheStaticSinkage) {
  auto model = MakeModel(Flat());
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-8, 1e-10));
  const Vec x0 = model->CalcRestingState(1.0, 2.0, 0.5, sys.workspace());
  sys.SetInputs(RoverInputs::Uniform(0.0));
  const Vec x = Integrate(sys, *integ, 0.0, x0, 5.0);
  // x0 is an exact equilibrium (residual ~1e-12 m/s^2): nothing may move beyond the atol.
  EXPECT_LT((x - x0).cwiseAbs().maxCoeff(), 1e-9) << (x - x0).transpose();
}

TEST(RoverDynamics, TipOverIsARootEventNotACrash) {
  // Airborne (1 m above flat ground, contact forces ~e^-2000) and rolling at 2 rad/s: with
  // only p non-zero the Euler equations keep p constant and phi' = p, so |roll| reaches the
  // 45 deg limit at t = (pi/4) / 2 exactly, long before touchdown (0.73 s).
  auto model = MakeModel(Flat());
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-9, 1e-11));
  Vec x = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
  x(RoverState::kZ) -= 1.0;
  x(RoverState::kP) = 2.0;
  integ->Reset(0.0, x);
  const AdvanceResult r = integ->AdvanceTo(2.0);
  ASSERT_EQ(r.status, AdvanceStatus::kRootFound) << r.message;
  ASSERT_EQ(r.roots.size(), 3u);
  EXPECT_EQ(r.roots[0], -1);
  EXPECT_EQ(r.roots[1], 0);
  EXPECT_NEAR(r.t, M_PI / 8.0, 1e-6);
  EXPECT_EQ(sys.RootName(0), "tip-over (roll)");
}

TEST(RoverDynamics, LeavingTheTerrainBoundsFiresTheTerrainRoot) {
  PlaneTerrainOptions o;
  o.bounds = {-5.0, 1.5, -5.0, 5.0};
  auto model = MakeModel(std::make_shared<PlaneTerrain>(o));
  RoverPlantSystem sys(model);
  auto integ = MakeIntegrator(sys, BdfOptions(1e-7, 1e-9));
  const Vec x0 = model->CalcRestingState(0.0, 0.0, 0.0, sys.workspace());
  sys.SetInputs(RoverInputs::Uniform(6.0));
  integ->Reset(0.0, x0);
  const AdvanceResult r = integ->AdvanceTo(20.0);
  ASSERT_EQ(r.status, AdvanceStatus::kRootFound) << r.message;
  EXPECT_EQ(r.roots[2], -1);
  // Front probes (0.25 m ahead of the CoM) reach x = 1.5 when the CoM is at 1.25, less the
  // h_c sin(pitch) ~ 3e-5 m the traction-induced pitch moves them forward.
  EXPECT_NEAR(integ->state()(RoverState::kX), 1.25, 2e-4);
}

}  // namespace
}  // namespace roverhm
