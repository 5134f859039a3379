// CvodeIntegrator: SUNDIALS CVODE (variable-order BDF, Newton iteration) behind Integrator.
//
// Solves x' = f(t, x) with the BDF formulas of order q ≤ 5,
//     Σ_{j=0..q} α_j x_{n-j} = h β_0 f(t_n, x_n),
// each step by Newton's method on the matrix M = I − γ J (γ = h β_0), J ≈ ∂f/∂x from the
// system's analytic Jacobian or difference quotients, factorised by a dense or KLU sparse
// direct solver. Owns every SUNDIALS handle (RAII), including its own SUNContext, so
// instances are independent across threads. No C++ exception crosses a CVODE callback:
// RecoverableEvaluationError and non-finite derivatives return +1 (CVODE retries with a
// smaller step); any other exception returns −1 and its message is reported in the result.
#pragma once

#include <memory>

#include "integrators/integrator.h"

namespace roverhm {

class CvodeIntegrator final : public Integrator {
 public:
  CvodeIntegrator(const OdeSystem& system, const IntegratorOptions& options);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) override;
  void ContinueAfterInputChange() override;
  AdvanceResult AdvanceTo(double t_stop) override;
  double NextStepSize() const override;
  double time() const override;
  const Eigen::VectorXd& state() const override;
  const IntegratorStats& cumulative_stats() const override;
  const IntegratorOptions& options() const override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace roverhm
