// Integrator: advances an OdeSystem from one time to an exact stop time.
//
// Two families sit behind this one interface:
//   * kCvodeBdf — SUNDIALS CVODE, variable-order BDF (1..5) with Newton iteration and a
//     dense or KLU-sparse direct linear solver; the stiff workhorse.
//   * kDormandPrince — adaptive explicit Runge–Kutta 5(4) with the Hairer–Wanner error norm,
//     and kRk4 — classical fixed-step RK4; non-stiff references for cross-checks and benchmarks.
//
// Error control (all methods): a step is accepted when the weighted RMS norm of the local
// error estimate e satisfies  sqrt(mean_i (e_i / (rtol*|x_i| + atol_i))^2) <= 1.
//
// AdvanceTo(t_stop) never steps past t_stop (CVODE stop time), so discontinuities of held
// inputs at sample instants are handled by stopping there and calling Reset().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/system/ode_system.h"

namespace roverhm {

enum class IntegrationMethod { kCvodeBdf, kDormandPrince, kRk4 };
enum class LinearSolverKind { kDense, kSparseKlu };
// kAuto: the system's analytic Jacobian when it has one for the chosen solver, else
// difference quotients. kAnalytic: required (error if the system has none).
enum class JacobianKind { kAuto, kAnalytic, kDifferenceQuotient };

const char* ToString(IntegrationMethod m);
const char* ToString(LinearSolverKind k);
const char* ToString(JacobianKind k);
// Parse "cvode-bdf|dormand-prince|rk4", "dense|klu", "auto|analytic|dq"; throw
// std::invalid_argument naming `option` and the allowed values otherwise.
IntegrationMethod ParseIntegrationMethod(const std::string& s, const std::string& option);
LinearSolverKind ParseLinearSolverKind(const std::string& s, const std::string& option);
JacobianKind ParseJacobianKind(const std::string& s, const std::string& option);

struct IntegratorOptions {
  IntegrationMethod method = IntegrationMethod::kCvodeBdf;
  double rtol = 1e-6;                 // relative tolerance, > 0
  double atol = 1e-9;                 // scalar absolute tolerance, > 0 (used if atol_vector empty)
  std::vector<double> atol_vector;    // per-component absolute tolerance, each > 0, size n
  double max_step_s = 0.0;            // largest step; 0 = unlimited, < 0 invalid
  long max_steps = 500000;            // steps per AdvanceTo call before "too much work", > 0
  double initial_step_s = 0.0;        // first step after Reset; 0 = method's own estimate
  int max_order = 5;                  // BDF order limit, 1..5
  // Error-test failures allowed within one step before CVODE gives up (CVodeSetMaxErrTestFails;
  // CVODE's own default is 7), 1..1000. 20 because a relaxation spike after a long slow phase
  // (OREGO at t = 217.5 with rtol 1e-5: a 5.6 s step at order 4 meets the onset of a spike that
  // needs h ~ 1e-4 s) must shrink h by 4-5 decades; at most 5-10x per failure that takes more
  // than 7 attempts, and with 7 the integration ended there with CV_ERR_FAILURE.
  int max_error_test_failures = 20;
  // Answer CVODE's first Jacobian request after each Reset() with the last Jacobian computed
  // (before the reset) instead of a new one. CVodeReInit forces a fresh Jacobian although the
  // state moved only one sample; modified Newton tolerates an older J (CVODE itself keeps one
  // for up to 50 steps), and if it does not converge CVODE asks again and gets a fresh one.
  // Counted in IntegratorStats::jacobians_reused; convergence failures in
  // nonlinear_conv_failures.
  bool reuse_jacobian_across_resets = false;
  LinearSolverKind linear_solver = LinearSolverKind::kDense;
  JacobianKind jacobian = JacobianKind::kAuto;
  double fixed_step_s = 1e-3;         // kRk4 only: step, > 0 (shortened to land on t_stop)

  // Throws std::invalid_argument naming the offending option, its value and what is allowed.
  void Validate(int state_size) const;
};

// Counters. Per-call values come back in AdvanceResult; cumulative ones survive Reset().
struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;            // f evaluations by the method (excluding Jacobian DQ)
  long rhs_evals_jacobian = 0;   // f evaluations spent on difference-quotient Jacobians
  long jac_evals = 0;             // Jacobian requests by CVODE (computed or reused)
  long jacobians_reused = 0;      // of those, answered with the previous Jacobian (see options)
  long linear_setups = 0;        // Newton matrix factorisations
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
  long nonlinear_conv_failures = 0;
  long root_evals = 0;
  long restarts = 0;             // Reset() calls after the first initialisation
  long continuations = 0;        // ContinueAfterInputChange() calls (history kept across a sample)
  IntegratorStats& operator+=(const IntegratorStats& o);
  // Counters accumulated between two readings: later - earlier, field by field.
  friend IntegratorStats operator-(IntegratorStats later, const IntegratorStats& earlier);
  std::string BriefReport() const;     // one line, for logs
};

enum class AdvanceStatus { kReachedStop, kRootFound, kFailure };

struct AdvanceResult {
  AdvanceStatus status = AdvanceStatus::kReachedStop;
  double t = 0.0;                   // time reached (== t_stop on kReachedStop)
  std::vector<int> roots;           // kRootFound: per root, +1 rising / -1 falling / 0 none
  int flag = 0;                     // method's return flag (CVODE flag, 0 = success)
  std::string flag_name;            // e.g. "CV_TOO_MUCH_WORK"
  std::string message;              // human-readable reason on failure
  IntegratorStats stats;            // this call only
  bool ok() const { return status != AdvanceStatus::kFailure; }
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // (Re)start at (t0, x0): order 1, fresh step-size estimate, new Jacobian.
  virtual void Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) = 0;
  // Continue from (time(), state()) after the right-hand side changed there through held
  // inputs, the state itself untouched, keeping what the method has learnt: CVODE keeps its
  // BDF history (order, step size, Nordsieck array, Jacobian) and lets its error control
  // absorb the change (integrators/hybrid_driver.h says when that is accurate); the explicit
  // methods keep their step size and re-evaluate the derivative at the current point.
  virtual void ContinueAfterInputChange() = 0;
  // Integrate from time() to exactly t_stop (> time()), or to a root, or until failure.
  virtual AdvanceResult AdvanceTo(double t_stop) = 0;
  // The step size the method will attempt next (0 before the first AdvanceTo after a Reset;
  // the fixed step for rk4).
  virtual double NextStepSize() const = 0;
  virtual double time() const = 0;
  virtual const Eigen::VectorXd& state() const = 0;
  virtual const IntegratorStats& cumulative_stats() const = 0;
  virtual const IntegratorOptions& options() const = 0;
};

// Factory. `system` must outlive the integrator. Validates options (throws
// std::invalid_argument). Thread-safety: one integrator per thread; each CVODE instance
// owns its own SUNContext.
std::unique_ptr<Integrator> MakeIntegrator(const OdeSystem& system,
                                           const IntegratorOptions& options);

}  // namespace roverhm
