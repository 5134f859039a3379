// Accuracy of the integrators on problems with known answers (integrators/test_problems/):
// closed-form solutions and the Test Set for IVP Solvers references, tolerance proportionality,
// restart-at-every-sample vs one run, explicit vs CVODE, and rejection of bad sweep input.
//
// Bounds are "measured × 10" unless stated: the measured value (CVODE 6.4.1, analytic dense
// Jacobian, per-component atol = rtol s_i, this machine) is in each comment, so a regression of
// an order of magnitude fails while ordinary changes of step heuristics do not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "integrators/integrator.h"
#include "integrators/test_problems/accuracy_run.h"
#include "integrators/test_problems/registry.h"

namespace roverhm {
namespace {

using ::testing::HasSubstr;

AccuracyRun RunProblem(const std::string& name, double rtol,
                       IntegrationMethod method = IntegrationMethod::kCvodeBdf,
                       double restart_period_s = 0.0,
                       LinearSolverKind solver = LinearSolverKind::kDense,
                       JacobianKind jacobian = JacobianKind::kAuto,
                       const IntegratorOptions* base = nullptr) {
  auto problem = MakeAccuracyProblem(name);
  AccuracyRunOptions options;
  if (base) options.integrator = *base;
  options.integrator.method = method;
  options.integrator.rtol = rtol;
  options.integrator.linear_solver = solver;
  options.integrator.jacobian = jacobian;
  options.restart_period_s = restart_period_s;
  return RunAccuracyProblem(*problem, options);
}

// ---------------------------------------------------------------------------------------------
// Closed-form problems, CVODE at rtol = 1e-8.

// BDF's global error is the accumulation of local errors controlled to ~rtol per step, so it is
// a problem-dependent multiple of rtol. Measured max error / rtol at 1e-8: linear-decay 54,
// lowpass2 36, dc-motor 17, lowpass1 5.3, sine-motor 5.3, zoh-linear 0.64 (restarted every
// sample, so its error cannot accumulate). The bound is 10 × the worst.
constexpr double kClosedFormBdfFactor = 600.0;

class ClosedFormProblem : public ::testing::TestWithParam<std::string> {};

TEST_P(ClosedFormProblem, CvodeMeetsTheExactSolution) {
  constexpr double kRtol = 1e-8;
  const AccuracyRun run = RunProblem(GetParam(), kRtol);
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_LE(run.max_error, kClosedFormBdfFactor * kRtol)
      << GetParam() << ": worst component " << run.worst_component
      << " at t = " << run.worst_time_s;
  // A run that did not look at the reference points would pass trivially.
  EXPECT_EQ(run.states.size(), MakeAccuracyProblem(GetParam())->ReferencePoints().size());
  EXPECT_GT(run.stats.steps, 0);
  EXPECT_GT(run.stats.jac_evals, 0);           // analytic Jacobian used ...
  EXPECT_EQ(run.stats.rhs_evals_jacobian, 0);  // ... so no difference-quotient evaluations
}

// Dormand–Prince's error per unit step is controlled with the 5th-order solution propagated
// (local extrapolation), and its global error stays close to rtol: measured max error / rtol
// at 1e-8: linear-decay 2.1, dc-motor 1.2, zoh-linear 1.1, lowpass2 1.1, sine-motor 0.45,
// lowpass1 0.20; bound ~10 × the worst.
constexpr double kClosedFormDopriFactor = 25.0;

TEST_P(ClosedFormProblem, DormandPrinceMeetsTheExactSolution) {
  constexpr double kRtol = 1e-8;
  const AccuracyRun run = RunProblem(GetParam(), kRtol, IntegrationMethod::kDormandPrince);
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_LE(run.max_error, kClosedFormDopriFactor * kRtol) << GetParam();
  EXPECT_EQ(run.stats.jac_evals, 0);
}

INSTANTIATE_TEST_SUITE_P(Accuracy, ClosedFormProblem,
                         ::testing::Values("linear-decay", "dc-motor", "lowpass1", "lowpass2",
                                           "zoh-linear", "sine-motor"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

// ---------------------------------------------------------------------------------------------
// Test Set problems at rtol = 1e-8 against the published reference values.

struct TestSetCase {
  const char* name;
  double bound;  // max mixed error allowed at rtol = 1e-8 (measured × ~10)
};

class TestSetProblem : public ::testing::TestWithParam<TestSetCase> {};

TEST_P(TestSetProblem, CvodeMatchesThePublishedReference) {
  constexpr double kRtol = 1e-8;
  const TestSetCase c = GetParam();
  const AccuracyRun run = RunProblem(c.name, kRtol);
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_LE(run.max_error, c.bound) << c.name << ": worst component " << run.worst_component;
  // The reference is a 16-digit number, the run a 1e-8 one: an error below 1e-12 would mean
  // the comparison is not looking at the integrated state.
  EXPECT_GT(run.max_error, 1e-12) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Accuracy, TestSetProblem,
    ::testing::Values(TestSetCase{"robertson", 1.5e-6},  // measured 1.06e-7 (y2 at 1e11)
                      TestSetCase{"vanderpol", 1.5e-6},  // measured 1.45e-7 (y2)
                      TestSetCase{"hires", 2e-6},        // measured 2.02e-7 (y6)
                      TestSetCase{"orego", 1.5e-5}),     // measured 1.44e-6 (y3)
    [](const ::testing::TestParamInfo<TestSetCase>& param_info) {
      return std::string(param_info.param.name);
    });

// OREGO over the whole tolerance sweep: with CVODE's default of 7 error-test failures per step
// the integration ended at t = 217.47 for rtol 1e-5 (and 233.4 for 2e-5), where a 5.6 s step
// meets the onset of a relaxation spike (IntegratorOptions::max_error_test_failures). The error
// must still follow the tolerance: ≤ 300 rtol (measured 3.4–250 rtol over 1e-3..1e-6).
TEST(TestSetProblem, OregoPassesTheWholeToleranceSweep) {
  for (double rtol : {1e-3, 1e-4, 3e-5, 2e-5, 1e-5, 5e-6, 1e-6}) {
    for (JacobianKind jacobian : {JacobianKind::kAnalytic, JacobianKind::kDifferenceQuotient}) {
      const AccuracyRun run = RunProblem("orego", rtol, IntegrationMethod::kCvodeBdf, 0.0,
                                         LinearSolverKind::kDense, jacobian);
      ASSERT_TRUE(run.ok) << "rtol " << rtol << ": " << run.message;
      EXPECT_LE(run.max_error, 300 * rtol) << "rtol " << rtol;
    }
  }
}

TEST(TestSetProblem, SevenErrorTestFailuresEndOregoAtTheSpike) {
  // The default CVODE limit reproduces the failure this option exists for.
  IntegratorOptions o;
  o.max_error_test_failures = 7;
  const AccuracyRun run = RunProblem("orego", 1e-5, IntegrationMethod::kCvodeBdf, 0.0,
                                     LinearSolverKind::kDense, JacobianKind::kAnalytic, &o);
  EXPECT_FALSE(run.ok);
}

// The same reference reached through the other Jacobian and linear-solver paths: difference
// quotients (dense) and the KLU solver with the analytic Jacobian. Robertson and
// HIRES at 1e-8; bound as above.
TEST(TestSetProblem, OtherJacobianAndSolverPathsReachTheReference) {
  constexpr double kRtol = 1e-8;
  struct PathCase {
    const char* name;
    LinearSolverKind solver;
    JacobianKind jacobian;
    double bound;
  };
  for (const PathCase& c :
       {PathCase{"robertson", LinearSolverKind::kDense, JacobianKind::kDifferenceQuotient, 1.5e-6},
        PathCase{"hires", LinearSolverKind::kDense, JacobianKind::kDifferenceQuotient, 2e-6},
        PathCase{"hires", LinearSolverKind::kSparseKlu, JacobianKind::kAnalytic, 2e-6},
        PathCase{"robertson", LinearSolverKind::kSparseKlu, JacobianKind::kDifferenceQuotient,
                 1.5e-6}}) {
    const AccuracyRun run =
        RunProblem(c.name, kRtol, IntegrationMethod::kCvodeBdf, 0.0, c.solver, c.jacobian);
    const std::string label =
        std::string(c.name) + " " + ToString(c.solver) + " " + ToString(c.jacobian);
    ASSERT_TRUE(run.ok) << label << ": " << run.message;
    EXPECT_LE(run.max_error, c.bound) << label;
    if (c.jacobian == JacobianKind::kDifferenceQuotient) {
      EXPECT_GT(run.stats.rhs_evals_jacobian, 0) << label << ": DQ evaluations not counted";
    } else {
      EXPECT_EQ(run.stats.rhs_evals_jacobian, 0) << label;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Tolerance proportionality: log10(error) against log10(rtol) has slope ~1 when the error
// follows the tolerance. Fitted over rtol = 1e-4 .. 1e-10 (1e-3 is left out: at that
// tolerance BDF's step control is still in its startup regime). Measured slopes: hires 0.89,
// robertson 0.86, dc-motor 0.79 (all ten problems: 0.77 .. 0.97). The 0.7 .. 1.3 window is wide
// enough for heuristics to move and narrow enough to catch an integrator that ignores the tolerance
// (slope 0) or one whose error is floored (slope falls with tighter rtol).
constexpr double kMinSlope = 0.7;
constexpr double kMaxSlope = 1.3;

TEST(ToleranceProportionality, ErrorScalesWithRtol) {
  const std::vector<double> rtols = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  for (const char* name : {"hires", "robertson", "dc-motor"}) {
    std::vector<double> errors;
    for (double rtol : rtols) {
      const AccuracyRun run = RunProblem(name, rtol);
      ASSERT_TRUE(run.ok) << name << " rtol " << rtol << ": " << run.message;
      errors.push_back(run.max_error);
    }
    const double slope = LogLogSlope(rtols, errors);
    EXPECT_GE(slope, kMinSlope) << name;
    EXPECT_LE(slope, kMaxSlope) << name;
  }
}

TEST(LogLogSlope, RecoversAPowerLawAndRejectsDegenerateInput) {
  const std::vector<double> x = {1e-2, 1e-4, 1e-6, 1e-8};
  std::vector<double> y;
  for (double v : x) y.push_back(3.0 * std::pow(v, 0.8));
  EXPECT_NEAR(LogLogSlope(x, y), 0.8, 1e-12);
  // Non-positive or non-finite pairs are ignored, not fitted.
  std::vector<double> y_bad = y;
  y_bad[1] = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(LogLogSlope(x, y_bad), 0.8, 1e-12);
  EXPECT_TRUE(std::isnan(LogLogSlope({1e-3}, {1e-2})));
  EXPECT_TRUE(std::isnan(LogLogSlope({1e-3, 1e-3}, {1e-2, 1e-4})));
}

// ---------------------------------------------------------------------------------------------
// Restart at every sample vs one run, on a smooth input (sine-motor, rtol = 1e-8).

TEST(Restart, EverySampleAgreesWithOneRunOnASmoothInput) {
  constexpr double kRtol = 1e-8;
  constexpr double kSamplePeriod = 0.02;  // 50 Hz, as the rover's controller
  const AccuracyRun once = RunProblem("sine-motor", kRtol);
  const AccuracyRun restarted =
      RunProblem("sine-motor", kRtol, IntegrationMethod::kCvodeBdf, kSamplePeriod);
  ASSERT_TRUE(once.ok) << once.message;
  ASSERT_TRUE(restarted.ok) << restarted.message;
  // Both meet the exact solution (measured 5.3e-8 once, 6.8e-8 restarted).
  EXPECT_LE(once.max_error, kClosedFormBdfFactor * kRtol);
  EXPECT_LE(restarted.max_error, kClosedFormBdfFactor * kRtol);
  // And each other, point by point, in the problem's own error measure: at most the sum of the
  // two errors; measured 7.8e-8, bound 10 × that.
  constexpr double kAgreement = 8e-7;
  const auto problem = MakeAccuracyProblem("sine-motor");
  ASSERT_EQ(once.states.size(), restarted.states.size());
  double worst = 0.0;
  for (size_t k = 0; k < once.states.size(); ++k) {
    ASSERT_EQ(once.states[k].t_s, restarted.states[k].t_s);
    worst = std::max(worst, problem->MixedError(restarted.states[k].x, once.states[k].x));
  }
  EXPECT_LE(worst, kAgreement);
  // 24 interior restarts (0.5 s / 20 ms - 1), each starting again at order 1: more steps.
  EXPECT_EQ(restarted.stats.restarts, 24);
  EXPECT_EQ(once.stats.restarts, 0);
  EXPECT_GT(restarted.stats.steps, once.stats.steps);
}

TEST(Restart, HeldInputProblemIsRestartedAtEverySample) {
  constexpr double kRtol = 1e-8;
  const AccuracyRun run = RunProblem("zoh-linear", kRtol);
  ASSERT_TRUE(run.ok) << run.message;
  EXPECT_EQ(run.stats.restarts, 24);  // 25 held intervals
  EXPECT_LE(run.max_error, kClosedFormBdfFactor * kRtol);
}

// ---------------------------------------------------------------------------------------------
// Explicit vs CVODE on non-stiff problems: two unrelated methods agree to the tolerance.

TEST(ExplicitVsCvode, AgreeOnNonStiffProblems) {
  constexpr double kRtol = 1e-8;
  // Each is within its own bound of the exact solution, so they agree to the sum; measured
  // disagreement 1.7e-7 (dc-motor), 3.5e-7 (lowpass2), 5.2e-7 (linear-decay); bound 10 × worst.
  constexpr double kAgreement = 5e-6;
  for (const char* name : {"dc-motor", "lowpass2", "linear-decay"}) {
    const AccuracyRun bdf = RunProblem(name, kRtol);
    const AccuracyRun dopri = RunProblem(name, kRtol, IntegrationMethod::kDormandPrince);
    ASSERT_TRUE(bdf.ok) << bdf.message;
    ASSERT_TRUE(dopri.ok) << dopri.message;
    const auto problem = MakeAccuracyProblem(name);
    ASSERT_EQ(bdf.states.size(), dopri.states.size());
    double worst = 0.0;
    for (size_t k = 0; k < bdf.states.size(); ++k)
      worst = std::max(worst, problem->MixedError(dopri.states[k].x, bdf.states[k].x));
    EXPECT_LE(worst, kAgreement) << name;
    EXPECT_GT(worst, 0.0) << name << ": identical states suggest the same method ran twice";
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input.

TEST(BadInput, ToleranceListNamesTheOption) {
  auto message_of = [](const std::vector<double>& rtols) -> std::string {
    try {
      ValidateToleranceList(rtols, "--rtol");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_THAT(message_of({1e-6, -1e-6}), HasSubstr("--rtol"));
  EXPECT_THAT(message_of({0.0}), HasSubstr("--rtol"));
  EXPECT_THAT(message_of({}), HasSubstr("--rtol"));
  EXPECT_THAT(message_of({1.0}), HasSubstr("--rtol"));
  EXPECT_THAT(message_of({1e-20}), HasSubstr("--rtol"));
  EXPECT_THAT(message_of({std::numeric_limits<double>::quiet_NaN()}), HasSubstr("--rtol"));
  EXPECT_EQ(message_of({1e-3, 1e-10}), "(accepted)");
}

TEST(BadInput, RunOptionsAreRejected) {
  auto problem = MakeAccuracyProblem("robertson");
  AccuracyRunOptions options;
  options.restart_period_s = -1.0;
  EXPECT_THROW(RunAccuracyProblem(*problem, options), std::invalid_argument);
  // 1e11 s / 1 ms = 1e14 stops: refused rather than allocated.
  options.restart_period_s = 1e-3;
  EXPECT_THROW(RunAccuracyProblem(*problem, options), std::invalid_argument);
  options.restart_period_s = 0.0;
  options.integrator.rtol = -1.0;
  try {
    RunAccuracyProblem(*problem, options);
    FAIL() << "negative rtol accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("rtol"));
  }
}

TEST(BadInput, IntegrationFailureIsAValueNotAnException) {
  // Dormand–Prince on Robertson to 1e11 runs out of its step budget: reported, not thrown.
  auto problem = MakeAccuracyProblem("robertson");
  AccuracyRunOptions options;
  options.integrator.method = IntegrationMethod::kDormandPrince;
  options.integrator.rtol = 1e-6;
  options.integrator.max_steps = 2000;
  const AccuracyRun run = RunAccuracyProblem(*problem, options);
  EXPECT_FALSE(run.ok);
  EXPECT_FALSE(run.message.empty());
  EXPECT_EQ(run.max_error, std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace roverhm
