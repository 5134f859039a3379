// Tests of the Integrator interface: one typed suite across CVODE (each linear solver) and
// the explicit references, plus CVODE-specific failure reporting and option validation.
#include "integrators/integrator.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "integrators/cvode_integrator.h"

namespace roverhm {
namespace {

// x' = A x with A = [[-1, 2], [-2, -1]]: decaying rotation, exact solution
// x(t) = e^{-t} [cos 2t, -sin 2t; sin 2t, cos 2t]^T-ish; we use x0 = (1, 0):
// x1 = e^{-t} cos 2t, x2 = -e^{-t} sin 2t.
class DampedRotation : public OdeSystem {
 public:
  int StateSize() const override { return 2; }
  void CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> f) const override {
    f[0] = -x[0] + 2 * x[1];
    f[1] = -2 * x[0] - x[1];
  }
  bool HasDenseJacobian() const override { return true; }
  void CalcDenseJacobian(double, const Eigen::Ref<const Eigen::VectorXd>&,
                         Eigen::Ref<Eigen::MatrixXd> J) const override {
    J << -1, 2, -2, -1;
  }
  std::vector<Eigen::Triplet<double>> JacobianPattern() const override {
    return {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}, {1, 1, 1}};
  }
  int RootCount() const override { return 1; }
  // Root when x1 crosses zero falling: cos 2t = 0 with decreasing sign at t = pi/4.
  void CalcRoots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = x[0]; }
  std::vector<RootDirection> RootDirections() const override { return {RootDirection::kFalling}; }
  static Eigen::Vector2d Exact(double t) {
    return {std::exp(-t) * std::cos(2 * t), -std::exp(-t) * std::sin(2 * t)};
  }
};

struct Config {
  const char* name;
  IntegrationMethod method;
  LinearSolverKind solver;
  JacobianKind jacobian;
};

class IntegratorSuite : public ::testing::TestWithParam<Config> {
 protected:
  IntegratorOptions Options() const {
    IntegratorOptions o;
    o.method = GetParam().method;
    o.linear_solver = GetParam().solver;
    o.jacobian = GetParam().jacobian;
    o.rtol = 1e-9;
    o.atol = 1e-12;
    o.fixed_step_s = 1e-3;
    return o;
  }
};

TEST_P(IntegratorSuite, MatchesClosedFormAndStopsExactly) {
  DampedRotation sys;
  auto integ = MakeIntegrator(sys, Options());
  integ->Reset(0.0, DampedRotation::Exact(0.0));
  // Stop before the root at pi/4 so only accuracy is tested here.
  for (double t : {0.1, 0.25, 0.5, 0.7}) {
    AdvanceResult r = integ->AdvanceTo(t);
    ASSERT_EQ(r.status, AdvanceStatus::kReachedStop) << r.message;
    EXPECT_EQ(integ->time(), t);  // exact stop, not interpolated past
    // 1e-7: ~100x rtol covers global error accumulation over a few time constants;
    // RK4 at h = 1e-3 has error ~h^4 = 1e-12.
    EXPECT_NEAR((integ->state() - DampedRotation::Exact(t)).norm(), 0.0, 1e-7) << "t = " << t;
  }
  EXPECT_GT(integ->cumulative_stats().steps, 0);
  EXPECT_GT(integ->cumulative_stats().rhs_evals, 0);
}

TEST_P(IntegratorSuite, FindsFallingRootOnly) {
  DampedRotation sys;
  auto integ = MakeIntegrator(sys, Options());
  integ->Reset(0.0, DampedRotation::Exact(0.0));
  AdvanceResult r = integ->AdvanceTo(2.0);
  ASSERT_EQ(r.status, AdvanceStatus::kRootFound) << r.message;
  ASSERT_EQ(r.roots.size(), 1u);
  EXPECT_EQ(r.roots[0], -1);
  // First falling zero of cos 2t: t = pi/4. 1e-6 s: root localisation plus solution error.
  EXPECT_NEAR(r.t, M_PI / 4, 1e-6);
  // Continue: the next zero of x1 (t = 3pi/4) is rising and must not stop the run; the one
  // after (5pi/4) is falling.
  r = integ->AdvanceTo(5.0);
  ASSERT_EQ(r.status, AdvanceStatus::kRootFound) << r.message;
  EXPECT_NEAR(r.t, 5 * M_PI / 4, 1e-6);
}

// Continuing across an input change that did not happen (the right-hand side is the same)
// must be invisible to the solution: same accuracy as one long AdvanceTo, counted as a
// continuation and not a restart; the step size proposed for the next step is positive.
TEST_P(IntegratorSuite, ContinueAfterInputChangeKeepsTheSolution) {
  DampedRotation sys;
  auto integ = MakeIntegrator(sys, Options());
  integ->Reset(0.0, DampedRotation::Exact(0.0));
  for (double t : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7}) {
    ASSERT_EQ(integ->AdvanceTo(t).status, AdvanceStatus::kReachedStop);
    EXPECT_GT(integ->NextStepSize(), 0.0);
    integ->ContinueAfterInputChange();
  }
  // 1e-7 as in MatchesClosedFormAndStopsExactly.
  EXPECT_NEAR((integ->state() - DampedRotation::Exact(0.7)).norm(), 0.0, 1e-7);
  EXPECT_EQ(integ->cumulative_stats().continuations, 7);
  EXPECT_EQ(integ->cumulative_stats().restarts, 0);
}

TEST_P(IntegratorSuite, CumulativeStatsSurviveReset) {
  DampedRotation sys;
  auto integ = MakeIntegrator(sys, Options());
  integ->Reset(0.0, DampedRotation::Exact(0.0));
  AdvanceResult a = integ->AdvanceTo(0.3);
  const long steps_a = integ->cumulative_stats().steps;
  EXPECT_EQ(steps_a, a.stats.steps);
  integ->Reset(0.3, integ->state());
  AdvanceResult b = integ->AdvanceTo(0.6);
  EXPECT_EQ(integ->cumulative_stats().steps, steps_a + b.stats.steps);
  EXPECT_EQ(integ->cumulative_stats().restarts, 1);
  EXPECT_NEAR((integ->state() - DampedRotation::Exact(0.6)).norm(), 0.0, 1e-7);
}

// The per-call counters are differences of cumulative readings: every counter of a call is
// cumulative-after minus cumulative-before, and summing the calls gives the total back.
TEST_P(IntegratorSuite, CallStatsAreDifferencesOfCumulativeStats) {
  DampedRotation sys;
  auto integ = MakeIntegrator(sys, Options());
  integ->Reset(0.0, DampedRotation::Exact(0.0));
  const IntegratorStats before = integ->cumulative_stats();
  const AdvanceResult a = integ->AdvanceTo(0.4);
  const IntegratorStats after = integ->cumulative_stats();
  const IntegratorStats d = after - before;
  EXPECT_EQ(d.steps, a.stats.steps);
  EXPECT_EQ(d.rhs_evals, a.stats.rhs_evals);
  EXPECT_EQ(d.jac_evals, a.stats.jac_evals);
  EXPECT_EQ(d.error_test_failures, a.stats.error_test_failures);
  EXPECT_GT(d.steps, 0);
  IntegratorStats sum = before;
  sum += d;
  EXPECT_EQ((sum - after).BriefReport(), IntegratorStats{}.BriefReport());
}

TEST(IntegratorStats, DifferenceSubtractsEveryCounter) {
  IntegratorStats a, b;
  long* fa[] = {&a.steps, &a.rhs_evals, &a.rhs_evals_jacobian, &a.jac_evals, &a.linear_setups,
                &a.error_test_failures, &a.nonlinear_iterations, &a.nonlinear_conv_failures,
                &a.root_evals, &a.restarts, &a.continuations};
  long* fb[] = {&b.steps, &b.rhs_evals, &b.rhs_evals_jacobian, &b.jac_evals, &b.linear_setups,
                &b.error_test_failures, &b.nonlinear_iterations, &b.nonlinear_conv_failures,
                &b.root_evals, &b.restarts, &b.continuations};
  for (int i = 0; i < 11; ++i) {
    *fa[i] = 100 + 7 * i;
    *fb[i] = 3 + i;
  }
  const IntegratorStats d = a - b;
  const long* fd[] = {&d.steps, &d.rhs_evals, &d.rhs_evals_jacobian, &d.jac_evals, &d.linear_setups,
                      &d.error_test_failures, &d.nonlinear_iterations, &d.nonlinear_conv_failures,
                      &d.root_evals, &d.restarts, &d.continuations};
  for (int i = 0; i < 11; ++i) EXPECT_EQ(*fd[i], 97 + 6 * i) << "counter " << i;
}

INSTANTIATE_TEST_SUITE_P(
    AllMethods, IntegratorSuite,
    ::testing::Values(
        Config{"cvode_dense_analytic", IntegrationMethod::kCvodeBdf, LinearSolverKind::kDense, JacobianKind::kAnalytic},
        Config{"cvode_dense_dq", IntegrationMethod::kCvodeBdf, LinearSolverKind::kDense, JacobianKind::kDifferenceQuotient},
        Config{"cvode_klu_analytic", IntegrationMethod::kCvodeBdf, LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic},
        Config{"cvode_klu_dq", IntegrationMethod::kCvodeBdf, LinearSolverKind::kSparseKlu, JacobianKind::kDifferenceQuotient},
        Config{"dormand_prince", IntegrationMethod::kDormandPrince, LinearSolverKind::kDense, JacobianKind::kAuto},
        Config{"rk4", IntegrationMethod::kRk4, LinearSolverKind::kDense, JacobianKind::kAuto}),
    [](const ::testing::TestParamInfo<Config>& tpi) { return std::string(tpi.param.name); });

TEST(CvodeIntegrator, JacobianReusedAcrossResetsKeepsTheSolutionAndIsCounted) {
  // Sampled-data use: stop and re-initialise every 0.02 s, as the mission driver does. With
  // reuse_jacobian_across_resets the first Jacobian request after each reset is answered with
  // the previous one; the solution must still meet the tolerance.
  struct NoRoots : DampedRotation {
    int RootCount() const override { return 0; }
  } sys;
  auto run = [&](bool reuse, IntegratorStats* total) {
    IntegratorOptions o;
    o.linear_solver = LinearSolverKind::kSparseKlu;
    o.jacobian = JacobianKind::kAnalytic;
    o.rtol = 1e-8;
    o.atol = 1e-12;
    o.reuse_jacobian_across_resets = reuse;
    auto integ = MakeIntegrator(sys, o);
    Eigen::VectorXd x = DampedRotation::Exact(0.0);
    for (int k = 0; k < 50; ++k) {
      integ->Reset(0.02 * k, x);
      const AdvanceResult a = integ->AdvanceTo(0.02 * (k + 1));
      EXPECT_EQ(a.status, AdvanceStatus::kReachedStop);
      x = integ->state();
    }
    *total = integ->cumulative_stats();
    return x;
  };
  IntegratorStats fresh, reused;
  const Eigen::VectorXd a = run(false, &fresh), b = run(true, &reused);
  const Eigen::Vector2d exact = DampedRotation::Exact(1.0);
  // 100·rtol, the bound of the accuracy suite's restart-vs-once check (50 restarts accumulate
  // the local errors; measured 2.7e-7). The Jacobian is constant here, so reuse changes nothing.
  EXPECT_LT((a - exact).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((b - exact).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(fresh.jacobians_reused, 0);
  EXPECT_GE(reused.jacobians_reused, 40);  // one per reset after the first (a failure may ask again)
}

// A system whose RHS misbehaves after a given time.
class Misbehaving : public OdeSystem {
 public:
  enum class Mode { kNaN, kThrow, kStiffBlowup };
  explicit Misbehaving(Mode m) : mode_(m) {}
  int StateSize() const override { return 1; }
  void CalcDerivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> f) const override {
    if (t > 0.5 && mode_ == Mode::kNaN) { f[0] = std::numeric_limits<double>::quiet_NaN(); return; }
    if (t > 0.5 && mode_ == Mode::kThrow) throw std::runtime_error("terrain no-data under wheel");
    f[0] = mode_ == Mode::kStiffBlowup ? x[0] * x[0] : -x[0];
  }
 private:
  Mode mode_;
};

TEST(CvodeIntegrator, NaNFromRhsIsAStatusNotACrash) {
  // NaN is treated as recoverable (a trial step may overshoot into a non-physical state),
  // so CVODE shrinks the step against t = 0.5 until a budget runs out; whichever flag ends
  // it, the report must carry the flag, the time reached and the cause.
  Misbehaving sys(Misbehaving::Mode::kNaN);
  IntegratorOptions o;
  o.max_steps = 5000;
  auto integ = MakeIntegrator(sys, o);
  integ->Reset(0.0, Eigen::VectorXd::Ones(1));
  AdvanceResult r = integ->AdvanceTo(1.0);
  EXPECT_EQ(r.status, AdvanceStatus::kFailure);
  EXPECT_EQ(r.flag_name.rfind("CV_", 0), 0u) << r.flag_name;
  EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
  EXPECT_LE(r.t, 0.5 + 1e-9);
  EXPECT_TRUE(integ->state().allFinite());
}

TEST(CvodeIntegrator, ExceptionInRhsIsReportedWithItsMessage) {
  Misbehaving sys(Misbehaving::Mode::kThrow);
  auto integ = MakeIntegrator(sys, IntegratorOptions{});
  integ->Reset(0.0, Eigen::VectorXd::Ones(1));
  AdvanceResult r = integ->AdvanceTo(1.0);
  EXPECT_EQ(r.status, AdvanceStatus::kFailure);
  EXPECT_NE(r.message.find("terrain no-data under wheel"), std::string::npos) << r.message;
}

TEST(CvodeIntegrator, FiniteTimeBlowupReportsTimeReachedAndFlag) {
  // x' = x^2, x(0) = 1 blows up at t = 1.
  Misbehaving sys(Misbehaving::Mode::kStiffBlowup);
  IntegratorOptions o;
  o.max_steps = 2000;
  auto integ = MakeIntegrator(sys, o);
  integ->Reset(0.0, Eigen::VectorXd::Ones(1));
  AdvanceResult r = integ->AdvanceTo(2.0);
  EXPECT_EQ(r.status, AdvanceStatus::kFailure);
  EXPECT_NEAR(r.t, 1.0, 1e-2);  // stalls just before the singularity
  EXPECT_NE(r.message.find(r.flag_name), std::string::npos);
}

TEST(IntegratorOptions, RejectsBadValuesNamingTheOption) {
  DampedRotation sys;
  auto expect_msg = [&](IntegratorOptions o, const std::string& needle) {
    try {
      MakeIntegrator(sys, o);
      FAIL() << "accepted invalid " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  IntegratorOptions o;
  o.rtol = 0;            expect_msg(o, "rtol");
  o = {}; o.rtol = -1;   expect_msg(o, "rtol");
  o = {}; o.atol = 0;    expect_msg(o, "atol");
  o = {}; o.atol_vector = {1e-6};  expect_msg(o, "atol_vector");
  o = {}; o.atol_vector = {1e-6, -1}; expect_msg(o, "atol_vector[1]");
  o = {}; o.max_step_s = -1; expect_msg(o, "max_step_s");
  o = {}; o.max_steps = 0; expect_msg(o, "max_steps");
  o = {}; o.max_order = 6; expect_msg(o, "max_order");
  o = {}; o.method = IntegrationMethod::kRk4; o.fixed_step_s = 0; expect_msg(o, "fixed_step_s");
}

TEST(IntegratorOptions, ParsersListAllowedValues) {
  EXPECT_EQ(ParseLinearSolverKind("klu", "--linear-solver"), LinearSolverKind::kSparseKlu);
  try {
    ParseLinearSolverKind("lapack", "--linear-solver");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--linear-solver"), std::string::npos);
    EXPECT_NE(m.find("dense|klu"), std::string::npos) << m;
  }
}

TEST(IntegratorOptions, AnalyticJacobianRequiredButMissingIsRejected) {
  Misbehaving sys(Misbehaving::Mode::kNaN);
  IntegratorOptions o;
  o.jacobian = JacobianKind::kAnalytic;
  EXPECT_THROW(MakeIntegrator(sys, o), std::invalid_argument);
}

TEST(CvodeIntegrator, PerComponentToleranceIsUsed) {
  // Loosening atol on a component that decays to ~0 must reduce work: proof the vector is
  // passed to CVODE.
  DampedRotation sys;
  IntegratorOptions tight, loose;
  tight.rtol = loose.rtol = 1e-6;
  tight.atol_vector = {1e-14, 1e-14};
  loose.atol_vector = {1e-4, 1e-4};
  auto a = MakeIntegrator(sys, tight), b = MakeIntegrator(sys, loose);
  a->Reset(0.0, DampedRotation::Exact(0.0));
  b->Reset(0.0, DampedRotation::Exact(0.0));
  // Integrate well past decay (roots fire on the way; keep going).
  while (a->AdvanceTo(20.0).status == AdvanceStatus::kRootFound) {}
  while (b->AdvanceTo(20.0).status == AdvanceStatus::kRootFound) {}
  EXPECT_LT(b->cumulative_stats().steps, a->cumulative_stats().steps);
}

}  // namespace
}  // namespace roverhm
