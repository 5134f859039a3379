#include "studies/accuracy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "integrators/test_problems/accuracy_run.h"
#include "integrators/test_problems/registry.h"
#include "studies/io/atomic_file.h"
#include "studies/io/finite_output.h"
#include "studies/plot/gnuplot.h"

namespace roverhm {

namespace {

constexpr const char* kMethodAllowed = "auto|cvode-bdf|dormand-prince";

std::string FormatG(double v, int precision = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

std::string FormatE(double v, int precision = 2) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*e", precision, v);
  return buffer;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CsvNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.10g", v);
  return buffer;
}

// Names to run, "all" expanded, duplicates dropped, order kept. `explicit_names` gets the
// names given explicitly (they are run with an explicit method even when stiff).
std::vector<std::string> ExpandProblems(const std::vector<std::string>& requested,
                                        std::set<std::string>* explicit_names) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& r : requested) {
    if (r == "all") {
      for (const auto& n : ListAccuracyProblems())
        if (seen.insert(n).second) names.push_back(n);
    } else {
      if (explicit_names) explicit_names->insert(r);
      if (seen.insert(r).second) names.push_back(r);
    }
  }
  return names;
}

struct MeasuredRun {
  AccuracyRun run;
  double best_wall_s = 0.0;
};

MeasuredRun Measure(const std::string& name, const AccuracyRunOptions& run_options,
                    int repetitions) {
  MeasuredRun measured;
  for (int rep = 0; rep < repetitions; ++rep) {
    auto problem = MakeAccuracyProblem(name, "--problem");
    AccuracyRun run = RunAccuracyProblem(*problem, run_options);
    if (rep == 0) {
      measured.run = run;
      measured.best_wall_s = run.wall_s;
    } else {
      measured.best_wall_s = std::min(measured.best_wall_s, run.wall_s);
    }
    if (!run.ok) break;  // a failing run is not worth timing again
  }
  return measured;
}

AccuracyRunOptions RunOptionsFor(const AccuracyOptions& options, IntegrationMethod method,
                                 double rtol) {
  AccuracyRunOptions run_options;
  run_options.integrator.method = method;
  run_options.integrator.rtol = rtol;
  run_options.integrator.linear_solver = options.linear_solver;
  run_options.integrator.jacobian = options.jacobian;
  return run_options;
}

// Max mixed difference between two runs' states at the same reference points.
double MaxDifference(const AccuracyProblem& problem, const AccuracyRun& a, const AccuracyRun& b) {
  if (!a.ok || !b.ok || a.states.size() != b.states.size())
    return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (size_t k = 0; k < a.states.size(); ++k)
    worst = std::max(worst, problem.MixedError(b.states[k].x, a.states[k].x));
  return worst;
}

AccuracyCheck CompareRuns(const std::string& check_name, const std::string& problem_name,
                          const AccuracyRunOptions& a_options, const AccuracyRunOptions& b_options,
                          double rtol, const std::string& what) {
  AccuracyCheck check;
  check.name = check_name;
  check.bound = kCheckAgreementFactor * rtol;
  auto problem_a = MakeAccuracyProblem(problem_name);
  auto problem_b = MakeAccuracyProblem(problem_name);
  const AccuracyRun a = RunAccuracyProblem(*problem_a, a_options);
  const AccuracyRun b = RunAccuracyProblem(*problem_b, b_options);
  check.measured = MaxDifference(*problem_a, a, b);
  check.passed = check.measured <= check.bound;
  std::ostringstream os;
  os << problem_name << " at rtol " << FormatG(rtol) << ": " << what << "; errors vs exact "
     << FormatE(a.max_error) << " / " << FormatE(b.max_error) << ", steps " << a.stats.steps
     << " / " << b.stats.steps;
  if (!a.ok) os << "; first run failed: " << a.message;
  if (!b.ok) os << "; second run failed: " << b.message;
  check.detail = os.str();
  return check;
}

plot::Figure MakeWorkPrecisionFigure(const AccuracyReport& report) {
  plot::Figure figure;
  figure.title = "Work-precision: max mixed error vs cost (one curve per problem and method)";
  figure.columns = 2;
  figure.panel_width_px = 720;
  figure.panel_height_px = 540;
  plot::Panel by_evals, by_time;
  by_evals.title = "error vs RHS evaluations";
  by_evals.x_label = "RHS evaluations (incl. difference-quotient Jacobian)";
  by_time.title = "error vs wall time";
  by_time.x_label = "wall time [ms], best of repetitions";
  by_evals.y_label = by_time.y_label = "max mixed error";
  by_evals.log_x = by_evals.log_y = by_time.log_x = by_time.log_y = true;
  std::vector<std::pair<std::string, std::string>> keys;
  for (const auto& row : report.rows) {
    const auto key = std::make_pair(row.problem, row.method);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  std::set<std::string> methods;
  for (const auto& key : keys) methods.insert(key.second);
  // One colour per problem (a ten-colour qualitative palette), solid for CVODE, dashed with
  // open points for Dormand–Prince.
  static const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  std::vector<std::string> problems;
  for (const auto& key : keys)
    if (std::find(problems.begin(), problems.end(), key.first) == problems.end())
      problems.push_back(key.first);
  for (const auto& [problem, method] : keys) {
    plot::Series evals, time;
    evals.label = time.label = methods.size() > 1 ? problem + " (" + method + ")" : problem;
    const size_t index = static_cast<size_t>(std::find(problems.begin(), problems.end(), problem) -
                                             problems.begin());
    evals.color = time.color = kPalette[index % 10];
    const bool explicit_method = method == ToString(IntegrationMethod::kDormandPrince);
    evals.dashed = time.dashed = explicit_method;
    evals.point_type = time.point_type = explicit_method ? 6 : 7;  // open / filled circle
    for (const auto& row : report.rows) {
      if (row.problem != problem || row.method != method || !row.ok) continue;
      evals.x.push_back(static_cast<double>(row.rhs_evals + row.rhs_evals_jacobian));
      evals.y.push_back(row.max_error);
      time.x.push_back(row.wall_ms);
      time.y.push_back(row.max_error);
    }
    by_evals.series.push_back(evals);
    by_time.series.push_back(time);
  }
  figure.panels = {by_evals, by_time};
  return figure;
}

}  // namespace

std::vector<double> ParseRtolList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    if (first == std::string::npos) {
      throw std::invalid_argument(option + ": empty entry in '" + text +
                                  "' (expected a comma-separated list such as 1e-4,1e-6)");
    }
    item = item.substr(first, last - first + 1);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0')
      throw std::invalid_argument(option + ": '" + item +
                                  "' is not a number (expected e.g. 1e-4,1e-6)");
    values.push_back(v);
  }
  if (values.empty())
    throw std::invalid_argument(option + ": empty list (expected e.g. 1e-4,1e-6)");
  return values;
}

void AccuracyOptions::Validate() const {
  if (problems.empty())
    throw std::invalid_argument("--problem: no problem selected (give a name or 'all')");
  for (const auto& name : problems) {
    if (name == "all") continue;
    try {
      MakeAccuracyProblem(name, "--problem");
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + " or 'all'");
    }
  }
  ValidateToleranceList(rtols, "--rtol");
  if (method == "rk4")
    throw std::invalid_argument(
        "--method: rk4 is fixed-step and has no tolerance to sweep (allowed: " +
        std::string(kMethodAllowed) + ")");
  if (method != "auto" && method != "cvode-bdf" && method != "dormand-prince")
    throw std::invalid_argument("--method: unknown value '" + method +
                                "' (allowed: " + kMethodAllowed + ")");
  if (repetitions < 1)
    throw std::invalid_argument("--repeat: " + std::to_string(repetitions) +
                                " is invalid (allowed: >= 1)");
  ValidateToleranceList({check_rtol}, "check_rtol");
  if (!(check_restart_period_s > 0.0) || !std::isfinite(check_restart_period_s))
    throw std::invalid_argument("check_restart_period_s: must be finite and > 0");
}

AccuracyReport RunAccuracyStudy(const AccuracyOptions& options) {
  options.Validate();
  AccuracyReport report;
  std::set<std::string> explicit_names;
  const std::vector<std::string> names = ExpandProblems(options.problems, &explicit_names);

  for (const auto& name : names) {
    const auto problem = MakeAccuracyProblem(name, "--problem");
    const std::vector<std::string> state_names = problem->StateNames();
    std::vector<IntegrationMethod> methods;
    if (options.method != "dormand-prince") methods.push_back(IntegrationMethod::kCvodeBdf);
    const bool explicit_ok = !problem->IsStiff() || explicit_names.count(name) > 0;
    if ((options.method == "auto" && !problem->IsStiff()) ||
        (options.method == "dormand-prince" && explicit_ok))
      methods.push_back(IntegrationMethod::kDormandPrince);

    for (IntegrationMethod method : methods) {
      const bool cvode = method == IntegrationMethod::kCvodeBdf;
      std::vector<double> fit_rtol, fit_error;
      for (double rtol : options.rtols) {
        const MeasuredRun m =
            Measure(name, RunOptionsFor(options, method, rtol), options.repetitions);
        AccuracyRow row;
        row.problem = name;
        row.method = ToString(method);
        row.linear_solver = cvode ? ToString(options.linear_solver) : "-";
        row.jacobian = cvode ? ToString(options.jacobian) : "-";
        row.rtol = rtol;
        row.ok = m.run.ok;
        row.message = m.run.message;
        row.max_error = m.run.max_error;
        if (m.run.ok && m.run.worst_component >= 0 &&
            m.run.worst_component < static_cast<int>(state_names.size()))
          row.worst_component = state_names[static_cast<size_t>(m.run.worst_component)];
        row.worst_time_s = m.run.worst_time_s;
        const IntegratorStats& s = m.run.stats;
        row.steps = s.steps;
        row.rhs_evals = s.rhs_evals;
        row.rhs_evals_jacobian = s.rhs_evals_jacobian;
        row.jac_evals = s.jac_evals;
        row.linear_setups = s.linear_setups;
        row.error_test_failures = s.error_test_failures;
        row.nonlinear_conv_failures = s.nonlinear_conv_failures;
        row.restarts = s.restarts;
        row.wall_ms = 1e3 * m.best_wall_s;
        report.rows.push_back(row);
        if (row.ok) {
          fit_rtol.push_back(rtol);
          fit_error.push_back(row.max_error);
        }
      }
      AccuracySlope slope;
      slope.problem = name;
      slope.method = ToString(method);
      slope.slope = LogLogSlope(fit_rtol, fit_error);
      slope.points = static_cast<int>(fit_rtol.size());
      report.slopes.push_back(slope);
    }
  }

  if (options.run_checks) {
    const AccuracyRunOptions once =
        RunOptionsFor(options, IntegrationMethod::kCvodeBdf, options.check_rtol);
    AccuracyRunOptions restarted = once;
    restarted.restart_period_s = options.check_restart_period_s;
    report.checks.push_back(CompareRuns(
        "restart-vs-once", "sine-motor", once, restarted, options.check_rtol,
        "one CVODE run vs stop + Reset every " + FormatG(options.check_restart_period_s) + " s"));
    const AccuracyRunOptions dopri =
        RunOptionsFor(options, IntegrationMethod::kDormandPrince, options.check_rtol);
    report.checks.push_back(CompareRuns("explicit-vs-cvode", "dc-motor", once, dopri,
                                        options.check_rtol,
                                        "CVODE BDF vs Dormand-Prince (cvode / explicit)"));
  }

  const bool checks_ok = std::all_of(report.checks.begin(), report.checks.end(),
                                     [](const AccuracyCheck& c) { return c.passed; });
  // The verdict is set before anything is written, so that accuracy_report.txt (written last)
  // carries the same verdict as the command; a file that cannot be written turns it to NOT OK.
  auto set_verdict = [&](bool files_ok, const std::string& failure) {
    report.ok = checks_ok && files_ok;
    if (!failure.empty()) {
      report.message = failure;
      return;
    }
    std::ostringstream os;
    const long failed_runs = std::count_if(report.rows.begin(), report.rows.end(),
                                           [](const AccuracyRow& r) { return !r.ok; });
    os << report.rows.size() << " runs (" << failed_runs << " failed), "
       << std::count_if(report.checks.begin(), report.checks.end(),
                        [](const AccuracyCheck& c) { return c.passed; })
       << "/" << report.checks.size() << " checks passed";
    if (!report.plot_message.empty()) os << "; no plot: " << report.plot_message;
    report.message = os.str();
  };
  set_verdict(true, "");
  if (!options.output_dir.empty()) {
    const std::filesystem::path dir(options.output_dir);
    try {
      std::filesystem::create_directories(dir);
      WriteFileAtomically((dir / "accuracy.csv").string(), report.Csv());
      report.files.push_back((dir / "accuracy.csv").string());
      WriteFileAtomically((dir / "accuracy_slopes.csv").string(), report.SlopesCsv());
      report.files.push_back((dir / "accuracy_slopes.csv").string());
      if (options.write_plot) {
        const plot::RenderReport rendered =
            plot::RenderFigure(MakeWorkPrecisionFigure(report), (dir / "work_precision").string());
        for (const auto& f :
             {rendered.png_path, rendered.svg_path, rendered.script_path, rendered.data_path})
          if (!f.empty()) report.files.push_back(f);
        if (!rendered.ok) {
          report.plot_message = rendered.message;
          set_verdict(false, "");
        }
      }
      // Last, so that it lists every file including itself.
      WriteJsonAtomically((dir / "accuracy_provenance.json").string(), options.provenance.ToJson());
      report.files.push_back((dir / "accuracy_provenance.json").string());
      report.files.push_back((dir / "accuracy_report.txt").string());
      WriteFileAtomically((dir / "accuracy_report.txt").string(),
                          report.FullReport() + "\n" + options.provenance.ToMarkdown());
    } catch (const std::exception& e) {
      set_verdict(false, std::string("writing results failed: ") + e.what());
    }
  }
  return report;
}

std::string AccuracyReport::Table() const {
  struct Column {
    std::string header;
    bool left;
  };
  const std::vector<Column> columns = {
      {"problem", true},    {"method", true},   {"rtol", false},      {"max rel error", false},
      {"err/rtol", false},  {"steps", false},   {"RHS evals", false}, {"RHS (Jac DQ)", false},
      {"Jac evals", false}, {"wall ms", false}, {"note", true}};
  std::vector<std::vector<std::string>> cells;
  for (const auto& r : rows) {
    cells.push_back({r.problem, r.method, FormatE(r.rtol, 0), FormatE(r.max_error),
                     r.ok ? FormatG(r.max_error / r.rtol, 3) : "-", std::to_string(r.steps),
                     std::to_string(r.rhs_evals), std::to_string(r.rhs_evals_jacobian),
                     std::to_string(r.jac_evals), FormatG(r.wall_ms, 3),
                     r.ok ? "" : "FAILED: " + r.message});
  }
  std::vector<size_t> width(columns.size());
  for (size_t c = 0; c < columns.size(); ++c) {
    width[c] = columns[c].header.size();
    for (const auto& row : cells) width[c] = std::max(width[c], row[c].size());
  }
  width.back() = 0;  // the note is not padded
  std::ostringstream os;
  auto emit = [&](const std::vector<std::string>& line) {
    std::string text;
    for (size_t c = 0; c < columns.size(); ++c) {
      const std::string& v = line[c];
      const std::string pad(width[c] > v.size() ? width[c] - v.size() : 0, ' ');
      text += (c ? "  " : "") + (columns[c].left ? v + pad : pad + v);
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    os << text << "\n";
  };
  std::vector<std::string> header;
  for (const auto& c : columns) header.push_back(c.header);
  emit(header);
  std::vector<std::string> rule;
  for (size_t c = 0; c < columns.size(); ++c)
    rule.push_back(std::string(std::max<size_t>(width[c], columns[c].header.size()), '-'));
  emit(rule);
  for (const auto& line : cells) emit(line);
  return os.str();
}

std::string AccuracyReport::BriefReport() const {
  return std::string(ok ? "accuracy study OK: " : "accuracy study NOT OK: ") + message;
}

std::string AccuracyReport::FullReport() const {
  std::ostringstream os;
  os << "Accuracy study: max mixed error |x - ref| / (|ref| + s) over the reference points;\n"
     << "atol_i = rtol * s_i per problem (see integrators/test_problems/*.h).\n\n";
  os << Table() << "\n";
  os << "Tolerance proportionality (least-squares slope of log10 error vs log10 rtol):\n";
  for (const auto& s : slopes)
    os << "  " << std::left << std::setw(14) << s.problem << std::setw(16) << s.method << "slope "
       << FormatG(s.slope, 3) << "  (" << s.points << " runs)\n";
  if (!checks.empty()) {
    os << "\nChecks (pass: max mixed difference <= " << FormatG(kCheckAgreementFactor)
       << " rtol):\n";
    for (const auto& c : checks)
      os << "  " << (c.passed ? "PASS " : "FAIL ") << std::left << std::setw(19) << c.name
         << "difference " << FormatE(c.measured) << " <= " << FormatE(c.bound) << "  " << c.detail
         << "\n";
  }
  if (!files.empty()) {
    os << "\nFiles:\n";
    for (const auto& f : files) os << "  " << f << "\n";
  }
  if (!plot_message.empty()) os << "\nNo work-precision plot: " << plot_message << "\n";
  os << "\n" << BriefReport() << "\n";
  return os.str();
}

std::string AccuracyReport::Csv() const {
  std::ostringstream os;
  os << "problem,method,linear_solver,jacobian,rtol,ok,max_error,worst_component,worst_time_s,"
        "steps,rhs_evals,rhs_evals_jacobian,jac_evals,linear_setups,error_test_failures,"
        "nonlinear_conv_failures,restarts,wall_ms,message\n";
  for (const auto& r : rows) {
    os << CsvField(r.problem) << ',' << CsvField(r.method) << ',' << CsvField(r.linear_solver)
       << ',' << CsvField(r.jacobian) << ',' << CsvNumber(r.rtol) << ',' << (r.ok ? 1 : 0) << ','
       << CsvNumber(r.max_error) << ',' << CsvField(r.worst_component) << ','
       << CsvNumber(r.worst_time_s) << ',' << r.steps << ',' << r.rhs_evals << ','
       << r.rhs_evals_jacobian << ',' << r.jac_evals << ',' << r.linear_setups << ','
       << r.error_test_failures << ',' << r.nonlinear_conv_failures << ',' << r.restarts << ','
       << CsvNumber(r.wall_ms) << ',' << CsvField(r.message) << '\n';
  }
  return os.str();
}

std::string AccuracyReport::SlopesCsv() const {
  std::ostringstream os;
  os << "problem,method,slope,points\n";
  for (const auto& s : slopes)
    os << CsvField(s.problem) << ',' << CsvField(s.method) << ',' << CsvNumber(s.slope) << ','
       << s.points << '\n';
  return os.str();
}

}  // namespace roverhm
