#include "integrators/integrator.h"

#include "core/config/validation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "integrators/cvode_integrator.h"
#include "integrators/explicit_integrator.h"

namespace roverhm {

const char* ToString(IntegrationMethod m) {
  switch (m) {
    case IntegrationMethod::kCvodeBdf: return "cvode-bdf";
    case IntegrationMethod::kDormandPrince: return "dormand-prince";
    case IntegrationMethod::kRk4: return "rk4";
  }
  return "?";
}

const char* ToString(LinearSolverKind k) {
  switch (k) {
    case LinearSolverKind::kDense: return "dense";
    case LinearSolverKind::kSparseKlu: return "klu";
  }
  return "?";
}

const char* ToString(JacobianKind k) {
  switch (k) {
    case JacobianKind::kAuto: return "auto";
    case JacobianKind::kAnalytic: return "analytic";
    case JacobianKind::kDifferenceQuotient: return "dq";
  }
  return "?";
}

namespace {
template <typename Enum, size_t N>
Enum ParseEnum(const std::string& s, const std::string& option, const Enum (&values)[N]) {
  std::string allowed;
  for (Enum v : values) {
    if (s == ToString(v)) return v;
    allowed += (allowed.empty() ? "" : "|") + std::string(ToString(v));
  }
  throw std::invalid_argument(option + ": unknown value '" + s + "' (allowed: " + allowed + ")");
}
}  // namespace

IntegrationMethod ParseIntegrationMethod(const std::string& s, const std::string& option) {
  static const IntegrationMethod kAll[] = {IntegrationMethod::kCvodeBdf,
                                           IntegrationMethod::kDormandPrince,
                                           IntegrationMethod::kRk4};
  return ParseEnum(s, option, kAll);
}

LinearSolverKind ParseLinearSolverKind(const std::string& s, const std::string& option) {
  static const LinearSolverKind kAll[] = {LinearSolverKind::kDense, LinearSolverKind::kSparseKlu};
  return ParseEnum(s, option, kAll);
}

JacobianKind ParseJacobianKind(const std::string& s, const std::string& option) {
  static const JacobianKind kAll[] = {JacobianKind::kAuto, JacobianKind::kAnalytic,
                                      JacobianKind::kDifferenceQuotient};
  return ParseEnum(s, option, kAll);
}

void IntegratorOptions::Validate(int state_size) const {
  if (!(rtol > 0.0) || !std::isfinite(rtol)) ThrowInvalidField("integrator", "rtol", rtol, "finite > 0");
  if (rtol < 1e-15) ThrowInvalidField("integrator", "rtol", rtol, ">= 1e-15 (below double precision)");
  if (atol_vector.empty()) {
    if (!(atol > 0.0) || !std::isfinite(atol)) ThrowInvalidField("integrator", "atol", atol, "finite > 0");
  } else {
    if (static_cast<int>(atol_vector.size()) != state_size) {
      throw std::invalid_argument("integrator option atol_vector has " +
                                  std::to_string(atol_vector.size()) +
                                  " entries; the system has " + std::to_string(state_size) +
                                  " states (allowed: empty or exactly one per state)");
    }
    for (size_t i = 0; i < atol_vector.size(); ++i)
      if (!(atol_vector[i] > 0.0) || !std::isfinite(atol_vector[i]))
        ThrowInvalidField("integrator", "atol_vector[" + std::to_string(i) + "]", atol_vector[i], "finite > 0");
  }
  if (max_step_s < 0.0 || !std::isfinite(max_step_s))
    ThrowInvalidField("integrator", "max_step_s", max_step_s, ">= 0 (0 = unlimited)");
  if (max_steps <= 0) ThrowInvalidField("integrator", "max_steps", static_cast<double>(max_steps), "> 0");
  if (initial_step_s < 0.0 || !std::isfinite(initial_step_s))
    ThrowInvalidField("integrator", "initial_step_s", initial_step_s, ">= 0 (0 = automatic)");
  if (max_order < 1 || max_order > 5) ThrowInvalidField("integrator", "max_order", max_order, "1..5");
  if (max_error_test_failures < 1 || max_error_test_failures > 1000)
    ThrowInvalidField("integrator", "max_error_test_failures", max_error_test_failures, "1..1000");
  if (method == IntegrationMethod::kRk4 && (!(fixed_step_s > 0.0) || !std::isfinite(fixed_step_s)))
    ThrowInvalidField("integrator", "fixed_step_s", fixed_step_s, "finite > 0");
}

IntegratorStats& IntegratorStats::operator+=(const IntegratorStats& o) {
  steps += o.steps;
  rhs_evals += o.rhs_evals;
  rhs_evals_jacobian += o.rhs_evals_jacobian;
  jac_evals += o.jac_evals;
  jacobians_reused += o.jacobians_reused;
  linear_setups += o.linear_setups;
  error_test_failures += o.error_test_failures;
  nonlinear_iterations += o.nonlinear_iterations;
  nonlinear_conv_failures += o.nonlinear_conv_failures;
  root_evals += o.root_evals;
  restarts += o.restarts;
  continuations += o.continuations;
  return *this;
}

IntegratorStats operator-(IntegratorStats later, const IntegratorStats& earlier) {
  later.steps -= earlier.steps;
  later.rhs_evals -= earlier.rhs_evals;
  later.rhs_evals_jacobian -= earlier.rhs_evals_jacobian;
  later.jac_evals -= earlier.jac_evals;
  later.jacobians_reused -= earlier.jacobians_reused;
  later.linear_setups -= earlier.linear_setups;
  later.error_test_failures -= earlier.error_test_failures;
  later.nonlinear_iterations -= earlier.nonlinear_iterations;
  later.nonlinear_conv_failures -= earlier.nonlinear_conv_failures;
  later.root_evals -= earlier.root_evals;
  later.restarts -= earlier.restarts;
  later.continuations -= earlier.continuations;
  return later;
}

std::string IntegratorStats::BriefReport() const {
  std::ostringstream os;
  os << "steps=" << steps << " rhs=" << rhs_evals << " rhs(jac)=" << rhs_evals_jacobian
     << " jac=" << jac_evals << " (reused " << jacobians_reused << ") setups=" << linear_setups << " etf=" << error_test_failures
     << " nli=" << nonlinear_iterations << " ncf=" << nonlinear_conv_failures
     << " restarts=" << restarts << " continuations=" << continuations;
  return os.str();
}

std::unique_ptr<Integrator> MakeIntegrator(const OdeSystem& system,
                                           const IntegratorOptions& options) {
  options.Validate(system.StateSize());
  switch (options.method) {
    case IntegrationMethod::kCvodeBdf:
      return std::make_unique<CvodeIntegrator>(system, options);
    case IntegrationMethod::kDormandPrince:
    case IntegrationMethod::kRk4:
      return std::make_unique<ExplicitIntegrator>(system, options);
  }
  throw std::logic_error("MakeIntegrator: unhandled method");
}

}  // namespace roverhm
