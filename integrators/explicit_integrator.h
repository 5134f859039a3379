// ExplicitIntegrator: the non-stiff references behind Integrator, on Eigen vectors.
//
//  * kDormandPrince: the Dormand–Prince RK5(4) pair (Hairer, Nørsett & Wanner, Solving ODEs
//    I, §II.5) with FSAL, local extrapolation (order 5 propagated), error norm
//      err = sqrt(mean_i ((x5_i − x4_i) / (atol_i + rtol·max(|x_i|, |x_new,i|)))^2),
//    step controller h_new = h·min(5, max(0.2, 0.9·err^(−1/5))) and Hairer's starting step.
//  * kRk4: classical fixed-step RK4 with step fixed_step_s, shortened to land on t_stop.
//
// Root functions are checked at the end of every step; a sign change matching the
// direction is located by bisection on the cubic Hermite interpolant of the step (uses the
// derivatives at both ends), to ~1e-12 relative in time.
#pragma once

#include "integrators/integrator.h"

namespace roverhm {

class ExplicitIntegrator final : public Integrator {
 public:
  ExplicitIntegrator(const OdeSystem& system, const IntegratorOptions& options);

  void Reset(double t0, const Eigen::Ref<const Eigen::VectorXd>& x0) override;
  void ContinueAfterInputChange() override;
  AdvanceResult AdvanceTo(double t_stop) override;
  double NextStepSize() const override;
  double time() const override { return t_; }
  const Eigen::VectorXd& state() const override { return x_; }
  const IntegratorStats& cumulative_stats() const override { return cumulative_; }
  const IntegratorOptions& options() const override { return options_; }

 private:
  // One attempted step of size h from (t_, x_); fills x_new_, f_new_; returns the error
  // norm (0 for RK4).
  double TryStep(double h);
  double InitialStep();
  void Eval(double t, const Eigen::VectorXd& x, Eigen::VectorXd& f);
  // Checks roots between (t_, x_) and (t_new, x_new_); returns true and sets the hit time
  // and state if one fired.
  bool LocateRoot(double h, AdvanceResult& r);

  const OdeSystem& system_;
  IntegratorOptions options_;
  int n_;
  double t_ = 0.0;
  double h_ = 0.0;  // proposed next step (Dormand–Prince)
  bool initialised_ = false;
  Eigen::VectorXd x_, f_, x_new_, f_new_, atol_, k_[7], tmp_, g_old_, g_new_, g_mid_, x_mid_;
  IntegratorStats cumulative_, call_;
};

}  // namespace roverhm
