// Accuracy study: how close do the integrators come to known answers, at what cost?
//
// For each selected problem of integrators/test_problems/ (closed-form solutions and the Test
// Set for IVP Solvers references) and each relative tolerance rtol of a sweep, the problem is
// integrated with CVODE BDF (and, for the non-stiff closed-form problems, Dormand–Prince) with
// per-component absolute tolerances  atol_i = rtol s_i  (s_i: the problem's error floor, e.g.
// 1e-20 for Robertson's y2 ~ 1e-13, the component's amplitude for oscillating ones), and the
// error is measured as the Test Set's mixed error
//     e = max_k max_i |x_i(t_k) - ref_i(t_k)| / (|ref_i(t_k)| + s_i)
// over the reference points t_k. Recorded per run: e, steps, RHS evaluations (method and
// difference-quotient Jacobian separately), Jacobian evaluations, linear setups, and the wall
// time (best of `repetitions` runs, integrator construction included).
//
// Derived:
//   * tolerance proportionality: the least-squares slope of log10 e against log10 rtol per
//     (problem, method) over the successful runs — 1 when the error follows the tolerance;
//   * checks (at check_rtol, default 1e-8):
//       restart-vs-once   sine-motor integrated in one run vs stopped + Reset every
//                         check_restart_period_s (smooth input: must agree to the tolerance);
//       explicit-vs-cvode dc-motor by Dormand–Prince vs CVODE (unrelated methods agree);
//     each passes when the max mixed difference is below kCheckAgreementFactor · check_rtol.
// Outputs under output_dir (each file written atomically): accuracy.csv (one row per run),
// accuracy_slopes.csv, accuracy_report.txt (the table, slopes and checks) and the
// work-precision figure work_precision.{png,svg} (+ .gp/.dat): log–log error against RHS
// evaluations and against wall time, one curve per (problem, method).
//
// A failed integration (e.g. CVODE's error-test failure on OREGO at rtol 1e-5) is a row with
// ok = false and its message, not an exception; invalid options throw std::invalid_argument
// naming the command-line option (--problem, --rtol, --method, --repeat).
#pragma once

#include <string>
#include <vector>

#include "integrators/integrator.h"
#include "studies/io/provenance.h"

namespace roverhm {

// A check passes when the max mixed difference is below this multiple of check_rtol. Each
// side is within ~20 rtol of the exact solution (measured at 1e-8: sine-motor 5–7 rtol,
// dc-motor 17 rtol by BDF, 1.2 rtol by Dormand–Prince), so 100 leaves a margin of ~5.
inline constexpr double kCheckAgreementFactor = 100.0;

struct AccuracyOptions {
  std::vector<std::string> problems = {"all"};  // registry names, or "all"
  std::vector<double> rtols = {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};  // 1e-15..<1
  // "auto": CVODE on every problem + Dormand–Prince on the non-stiff ones; "cvode-bdf";
  // "dormand-prince" (stiff problems are skipped unless named explicitly).
  std::string method = "auto";
  LinearSolverKind linear_solver = LinearSolverKind::kDense;  // CVODE's linear solver
  JacobianKind jacobian = JacobianKind::kAuto;                // CVODE's Jacobian
  int repetitions = 3;                          // wall time = best of this many runs, >= 1
  std::string output_dir = "results/accuracy";  // "" = write no files
  Provenance provenance;  // ends accuracy_report.txt; also written as accuracy_provenance.json
  bool write_plot = true;                       // work-precision figure (needs gnuplot)
  bool run_checks = true;
  double check_rtol = 1e-8;              // tolerance of the two checks, 1e-15..<1
  double check_restart_period_s = 0.02;  // restart period of restart-vs-once, > 0

  // Throws std::invalid_argument naming the option ("--rtol: ...") on invalid input.
  void Validate() const;
};

struct AccuracyRow {
  std::string problem, method;          // method: "cvode-bdf" or "dormand-prince"
  std::string linear_solver, jacobian;  // CVODE only ("-" for explicit)
  double rtol = 0.0;
  bool ok = false;
  std::string message;          // failure reason when !ok
  double max_error = 0.0;       // mixed error (inf when !ok)
  std::string worst_component;  // state name where max_error occurred
  double worst_time_s = 0.0;
  long steps = 0, rhs_evals = 0, rhs_evals_jacobian = 0, jac_evals = 0, linear_setups = 0;
  long error_test_failures = 0, nonlinear_conv_failures = 0, restarts = 0;
  double wall_ms = 0.0;  // best of the repetitions
};

struct AccuracySlope {
  std::string problem, method;
  double slope = 0.0;  // d log10(error) / d log10(rtol); NaN with fewer than 2 points
  int points = 0;      // successful runs fitted
};

struct AccuracyCheck {
  std::string name;  // "restart-vs-once", "explicit-vs-cvode"
  bool passed = false;
  double measured = 0.0, bound = 0.0;
  std::string detail;
};

struct AccuracyReport {
  bool ok = false;      // every check passed and every file was written
  std::string message;  // summary / first problem
  std::vector<AccuracyRow> rows;
  std::vector<AccuracySlope> slopes;
  std::vector<AccuracyCheck> checks;
  std::vector<std::string> files;  // written
  std::string plot_message;        // why the figure is missing, if it is

  std::string Table() const;        // aligned: problem, method, rtol, error, steps, RHS, Jac, ms
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // table + slopes + checks + files
  std::string Csv() const;          // one row per run, header = AccuracyRow fields
  std::string SlopesCsv() const;
};

AccuracyReport RunAccuracyStudy(const AccuracyOptions& options);

// Parses "1e-4,1e-6" (commas, optional spaces) into numbers; throws std::invalid_argument
// "<option>: ..." for an empty list or an entry that is not a number. Range checks are
// AccuracyOptions::Validate's.
std::vector<double> ParseRtolList(const std::string& text, const std::string& option);

}  // namespace roverhm
