#include "studies/accuracy_command.h"

#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "integrators/test_problems/registry.h"
#include "studies/accuracy.h"

namespace roverhm {

namespace {

struct AccuracyCommandArgs {
  std::string problem = "all";
  std::string rtol = "1e-3,1e-4,1e-5,1e-6,1e-7,1e-8,1e-9,1e-10";
  std::string out = "results/accuracy";
  std::string method = "auto";
  std::string linear_solver = "dense";
  std::string jacobian = "auto";
  int repeat = 3;
  bool no_plot = false;
  bool no_checks = false;
};

std::vector<std::string> SplitCommaList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    items.push_back(first == std::string::npos ? "" : item.substr(first, last - first + 1));
  }
  return items;
}

AccuracyOptions ToOptions(const AccuracyCommandArgs& args) {
  AccuracyOptions options;
  options.problems = SplitCommaList(args.problem);
  options.rtols = ParseRtolList(args.rtol, "--rtol");
  options.output_dir = args.out;
  options.method = args.method;
  options.linear_solver = ParseLinearSolverKind(args.linear_solver, "--linear-solver");
  options.jacobian = ParseJacobianKind(args.jacobian, "--jacobian");
  options.repetitions = args.repeat;
  options.write_plot = !args.no_plot;
  options.run_checks = !args.no_checks;
  options.Validate();
  return options;
}

std::string ProblemList() {
  std::string names;
  for (const auto& n : ListAccuracyProblems()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

}  // namespace

CLI::App* AddAccuracyCommand(CLI::App& app) {
  auto args = std::make_shared<AccuracyCommandArgs>();
  CLI::App* cmd = app.add_subcommand(
      "accuracy",
      "Accuracy study: integrate closed-form and Test Set for IVP Solvers problems over a "
      "tolerance sweep; print error, steps, RHS/Jacobian evaluations and wall time; fit the "
      "tolerance-proportionality slope; check restart-vs-once and explicit-vs-CVODE agreement; "
      "write CSV, a report and a work-precision plot.");
  cmd->add_option("--problem", args->problem,
                  "Problem name, a comma-separated list of names, or 'all' (default: all). "
                  "Names: " +
                      ProblemList() + ".");
  cmd->add_option("--rtol", args->rtol,
                  "Comma-separated relative tolerances, each in [1e-15, 1) (default: "
                  "1e-3,...,1e-10 by decades). The absolute tolerance of each component is "
                  "rtol times the problem's error floor.");
  cmd->add_option("--out", args->out,
                  "Output directory for accuracy.csv, accuracy_slopes.csv, accuracy_report.txt "
                  "and work_precision.{png,svg} (default: results/accuracy; '' writes no files).");
  cmd->add_option("--method", args->method,
                  "auto (CVODE BDF on every problem plus Dormand-Prince on the non-stiff ones), "
                  "cvode-bdf, or dormand-prince (stiff problems only when named explicitly). "
                  "Default: auto.");
  cmd->add_option("--linear-solver", args->linear_solver,
                  "CVODE linear solver: dense or klu (default: dense).");
  cmd->add_option("--jacobian", args->jacobian,
                  "CVODE Jacobian: auto (analytic when available), analytic, or dq "
                  "(difference quotients) (default: auto).");
  cmd->add_option("--repeat", args->repeat,
                  "Repetitions per run; the wall time reported is the best (default: 3, >= 1).");
  cmd->add_flag("--no-plot", args->no_plot, "Do not render the work-precision plot (gnuplot).");
  cmd->add_flag("--no-checks", args->no_checks,
                "Skip the restart-vs-once and explicit-vs-CVODE checks.");
  cmd->callback([args, cmd]() {
    AccuracyOptions options;
    try {
      options = ToOptions(*args);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    options.provenance.command = cmd->get_name();
    options.provenance.AddFlags(*cmd);
    const AccuracyReport report = RunAccuracyStudy(options);
    std::cout << report.FullReport() << std::flush;
    if (!report.ok) throw CLI::RuntimeError(report.BriefReport(), 1);
  });
  return cmd;
}

}  // namespace roverhm
