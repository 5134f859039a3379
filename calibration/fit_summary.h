// What every calibration fit reports besides its estimate (Ceres's Summary, reduced to the
// fields a study needs, and the uncertainty of a scalar estimate), and whether to trust it.
//
// Uncertainty of an estimate θ̂ at confidence level γ (default 0.95):
//   method "covariance": std_error = √Cov(θ̂) from ceres::Covariance; [lower, upper] =
//                         θ̂ ∓ z_{(1+γ)/2}·std_error (asymptotic normal interval).
//   method "bootstrap":  B replicates θ̂*_b refitted on resampled data (seeded); std_error = their
//                         standard deviation; [lower, upper] = their (1−γ)/2 and (1+γ)/2 sample
//                         quantiles (percentile interval).
//   method "none":       not available (message in the FitSummary says why); fields are NaN.
//
// Trust. An estimate that ends on a bound of its search interval is the bound, not a solution
// of the fit's equations (the optimum lies at or beyond it: labels uninformative, the bound too
// tight, the model unable to meet the target); one whose covariance (or bootstrap interval)
// could not be computed has no stated precision (Fisher information singular, classes
// separable, too few runs to resample). Both are flagged here; a fit with either flag, or not
// usable, is not Trusted() and `roverhm calibrate` leaves its values out of the overlay it
// writes unless told otherwise (--accept-bounded). An interval the caller did not ask for
// (bootstrap_replicates = 0) is not a missing covariance.
//
// Solver statistics come from one function for every Ceres fit, AddSolverRun: a fit that solves
// several times (the σ fit's rejection rounds) calls it once per solve. Iterations are counted
// as Ceres's minimizer iterations, num_successful_steps + num_unsuccessful_steps — the
// evaluation at the start point (Ceres's "iteration 0", the first entry of
// Solver::Summary::iterations) is not an iteration — summed over the solves.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace roverhm {

struct Uncertainty {
  std::string method = "none";  // "covariance" | "bootstrap" | "none"
  double confidence = 0.95;     // γ
  double std_error = std::numeric_limits<double>::quiet_NaN();
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
  int replicates = 0;  // bootstrap only
  bool Contains(double value) const { return value >= lower && value <= upper; }
};

struct FitSummary {
  std::string solver;         // "ceres" | "closed-form"
  int solver_runs = 0;        // solves summed into this summary (0 for closed form)
  int iterations = 0;         // minimizer iterations, summed over the solves (header comment)
  double initial_cost = 0.0;  // the solver's objective at the start (first solve) and at the
  double final_cost = 0.0;    // estimate (last solve)
  std::string termination;  // Ceres TerminationType of the last solve ("CONVERGENCE",
                            // "NO_CONVERGENCE", "FAILURE", ...) or "CLOSED_FORM"
  bool usable = true;       // the estimate may be used (Ceres IsSolutionUsable of the last solve)
  // Names of the estimates that ended on a bound of their search interval ("k", "x0", "c", ...).
  std::vector<std::string> at_bound;
  // The fit's uncertainty method was applied but gave no covariance / interval (message: why).
  bool no_covariance = false;
  std::string message;  // bounds, outliers rejected, why an interval is missing

  bool AtBound() const { return !at_bound.empty(); }
  // usable, no estimate at a bound, and the uncertainty the fit promises is there.
  bool Trusted() const { return usable && at_bound.empty() && !no_covariance; }
  // The reasons not to trust the estimate, "; "-separated: "not usable", "at bound (x0)",
  // "no covariance"; empty when Trusted().
  std::string Flags() const;
  // One line: "ceres CONVERGENCE in 7 iterations, cost 1.2e+01 -> 3.4e-02 [at bound (x0)];
  // <message>".
  std::string BriefReport() const;
};

// Adds one Ceres solve to `fit`: solver = "ceres", solver_runs + 1, iterations + the solve's
// minimizer iterations, initial_cost from the first solve, final_cost, termination and usable
// from this one (the estimate is the last solve's). `CeresSolverSummary` is
// ceres::Solver::Summary, the only instantiation (fit_summary.cc): this header stays free of
// Ceres, which only calibration/*.cc see.
template <class CeresSolverSummary>
void AddSolverRun(const CeresSolverSummary& summary, FitSummary& fit);

}  // namespace roverhm
