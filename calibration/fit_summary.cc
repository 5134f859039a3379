#include "calibration/fit_summary.h"

#include <sstream>

#include <ceres/ceres.h>

namespace roverhm {

std::string FitSummary::Flags() const {
  std::string s;
  auto add = [&](const std::string& f) { s += (s.empty() ? "" : "; ") + f; };
  if (!usable) add("not usable");
  if (!at_bound.empty()) {
    std::string names;
    for (const std::string& n : at_bound) names += (names.empty() ? "" : ", ") + n;
    add("at bound (" + names + ")");
  }
  if (no_covariance) add("no covariance");
  return s;
}

std::string FitSummary::BriefReport() const {
  std::ostringstream os;
  os << solver << " " << termination << " in " << iterations << " iterations";
  if (solver_runs > 1) os << " (" << solver_runs << " solves)";
  os << ", cost " << initial_cost << " -> " << final_cost;
  if (!Trusted()) os << " [" << Flags() << "]";
  if (!message.empty()) os << "; " << message;
  return os.str();
}

template <class CeresSolverSummary>
void AddSolverRun(const CeresSolverSummary& s, FitSummary& fit) {
  if (fit.solver_runs == 0) fit.initial_cost = s.initial_cost;
  fit.solver = "ceres";
  ++fit.solver_runs;
  fit.iterations += s.num_successful_steps + s.num_unsuccessful_steps;
  fit.final_cost = s.final_cost;
  fit.termination = ceres::TerminationTypeToString(s.termination_type);
  fit.usable = s.IsSolutionUsable();
}

template void AddSolverRun<ceres::Solver::Summary>(const ceres::Solver::Summary&, FitSummary&);

}  // namespace roverhm
