#include "calibration/threshold_constant_fit.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "calibration/statistics.h"
#include "core/config/validation.h"
#include "core/monitor/monitor_replay.h"

namespace roverhm {

namespace {

// ĉ = c_(⌈qN⌉) of the pooled requirements, clamped to [0, c_max]. `pool` is reordered.
double OrderStatistic(std::vector<double>& pool, double q, double c_max) {
  const size_t n = pool.size();
  const size_t rank =
      std::max<size_t>(1, static_cast<size_t>(std::ceil(q * static_cast<double>(n))));
  auto it = pool.begin() + static_cast<long>(std::min(rank, n) - 1);
  std::nth_element(pool.begin(), it, pool.end());
  return std::clamp(*it, 0.0, c_max);
}

double MeanPinballLoss(const std::vector<std::vector<double>>& required, double q, double c) {
  double sum = 0.0;
  long n = 0;
  for (const auto& run : required)
    for (double ck : run) {
      const double u = ck - c;
      sum += u * (q - (u < 0 ? 1.0 : 0.0));
      ++n;
    }
  return sum / static_cast<double>(n);
}

}  // namespace


void ThresholdConstantFitOptions::Validate(const std::string& name) const {
  if (!std::isfinite(margin) || !(margin >= 0))
    ThrowInvalidField(name, "margin", margin, "finite >= 0");
  if (!(quantile > 0) || !(quantile <= 1))
    ThrowInvalidField(name, "quantile", quantile, "in (0, 1]");
  if (!std::isfinite(c_max) || !(c_max > 0)) ThrowInvalidField(name, "c_max", c_max, "finite > 0");
  if (bootstrap_replicates < 0)
    ThrowInvalidField(name, "bootstrap_replicates", bootstrap_replicates, ">= 0");
  if (!(confidence > 0) || !(confidence < 1))
    ThrowInvalidField(name, "confidence", confidence, "in (0, 1)");
}

ThresholdConstantFit FitThresholdConstant(const std::vector<RunTrace>& runs,
                                          const HealthMonitorParams& monitor,
                                          ResidualFamily residual,
                                          const ThresholdConstantFitOptions& o) {
  o.Validate();
  monitor.Validate();
  if (monitor.initial_state != FilterInit::kSteadyState)
    throw std::invalid_argument(
        "FitThresholdConstant: monitor.initial_state must be steady-state (with zero initial "
        "filters the constant c reaches the threshold only as c(1 − e^{−t/τ}))");
  const bool heading = residual == ResidualFamily::kHeading;
  ThresholdParams tp = heading ? monitor.heading_threshold : monitor.velocity_threshold;
  tp.c = 0.0;

  // c_k = (1 + m)|R_k| − ΔR_tol,k(0) over the nominal samples, one vector per run.
  std::vector<std::vector<double>> required;
  std::vector<double> tol0;
  long n = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunTrace& run = runs[i];
    run.Validate("runs[" + std::to_string(i) + "]");
    const std::vector<double> health = ReplayTraceHealth(run, monitor);
    const std::vector<double>& r = heading ? run.heading_residual : run.velocity_residual;
    const std::vector<double>& u = heading ? run.heading_command : run.velocity_command;
    ThresholdReplay(tp, run.sample_period_s, FilterInit::kSteadyState)
        .CalcTolerances(r, u, health, tol0);
    std::vector<double> ck;
    for (long k = 0; k < run.size(); ++k)
      if (run.Nominal(k)) ck.push_back((1 + o.margin) * std::abs(r[k]) - tol0[k]);
    if (ck.empty()) continue;
    n += static_cast<long>(ck.size());
    required.push_back(std::move(ck));
  }
  if (n == 0) {
    std::ostringstream os;
    os << "FitThresholdConstant: the " << runs.size()
       << " runs have no nominal samples (active, before onset)";
    throw std::invalid_argument(os.str());
  }

  std::vector<double> pool;
  for (const auto& run : required) pool.insert(pool.end(), run.begin(), run.end());
  ThresholdConstantFit out;
  out.samples = n;
  out.runs = static_cast<long>(required.size());
  out.c = OrderStatistic(pool, o.quantile, o.c_max);
  long covered = 0;
  for (const auto& run : required)
    for (double ck : run) covered += ck <= out.c;
  out.coverage = static_cast<double>(covered) / static_cast<double>(n);
  out.at_lower_bound = out.c == 0.0;
  out.at_upper_bound = out.c == o.c_max && out.coverage < o.quantile;
  if (out.at_lower_bound || out.at_upper_bound) out.summary.at_bound = {"c"};

  out.summary.solver = "closed-form";
  out.summary.termination = "CLOSED_FORM";
  out.summary.initial_cost = MeanPinballLoss(required, o.quantile, 0.0);
  out.summary.final_cost = MeanPinballLoss(required, o.quantile, out.c);
  std::ostringstream msg;
  msg << ToString(residual) << ": order statistic " << std::ceil(o.quantile * n) << " of " << n
      << " nominal samples in " << out.runs << " runs, coverage " << out.coverage;
  if (out.at_lower_bound) msg << "; c = 0: the threshold without c already covers the samples";
  if (out.at_upper_bound) msg << "; c at c_max = " << o.c_max << ", coverage below the quantile";

  if (o.bootstrap_replicates > 0 && required.size() >= 2) {
    std::vector<double> replicates;
    for (int b = 0; b < o.bootstrap_replicates; ++b) {
      pool.clear();
      for (int g :
           ResampleGroups(static_cast<int>(required.size()), o.seed, static_cast<uint64_t>(b)))
        pool.insert(pool.end(), required[g].begin(), required[g].end());
      replicates.push_back(OrderStatistic(pool, o.quantile, o.c_max));
    }
    out.c_uncertainty = BootstrapUncertainty(replicates, o.confidence);
    msg << "; bootstrap over runs";
  } else if (o.bootstrap_replicates > 0) {
    out.summary.no_covariance = true;
    msg << "; bootstrap needs at least 2 runs with nominal samples";
  }
  out.summary.message = msg.str();
  return out;
}

}  // namespace roverhm
