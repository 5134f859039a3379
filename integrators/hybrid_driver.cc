#include "integrators/hybrid_driver.h"

#include "core/config/validation.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace roverhm {

const char* ToString(HybridStatus s) {
  switch (s) {
    case HybridStatus::kCompleted: return "completed";
    case HybridStatus::kStoppedBySystem: return "stopped";
    case HybridStatus::kStoppedByRoot: return "root";
    case HybridStatus::kSolverFailure: return "solver-failure";
  }
  return "?";
}

const char* ToString(RestartPolicy p) {
  switch (p) {
    case RestartPolicy::kEverySample: return "every-sample";
    case RestartPolicy::kOnJump: return "on-jump";
  }
  return "?";
}

RestartPolicy ParseRestartPolicy(const std::string& s, const std::string& option) {
  if (s == "every-sample") return RestartPolicy::kEverySample;
  if (s == "on-jump") return RestartPolicy::kOnJump;
  throw std::invalid_argument(option + ": unknown restart policy '" + s +
                              "' (allowed: every-sample|on-jump)");
}

void RestartOptions::Validate() const {
  if (!(jump_bound >= 0.0) || !std::isfinite(jump_bound))
    ThrowInvalidField("integrator", "restart_jump_bound", jump_bound, "finite >= 0");
}

void HybridDriverOptions::Validate() const {
  if (!std::isfinite(t_start_s) || !std::isfinite(t_final_s) || !(t_final_s > t_start_s)) {
    std::ostringstream os;
    os << "hybrid driver: t_final_s = " << t_final_s << " must be finite and > t_start_s = "
       << t_start_s;
    throw std::invalid_argument(os.str());
  }
  if (!(time_tolerance > 0.0 && time_tolerance < 1e-3))
    throw std::invalid_argument("hybrid driver: time_tolerance must be in (0, 1e-3)");
  restart.Validate();
}

namespace {

// J = h·‖Δf‖_W of the header comment, with the integrator's tolerances at the state x.
double WeightedJump(const Eigen::VectorXd& jump, const Eigen::VectorXd& x, double h,
                    const IntegratorOptions& io) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double atol = io.atol_vector.empty() ? io.atol : io.atol_vector[static_cast<size_t>(i)];
    const double v = h * jump[i] / (io.rtol * std::abs(x[i]) + atol);
    sum += v * v;
  }
  return std::sqrt(sum / static_cast<double>(std::max<Eigen::Index>(1, x.size())));
}

}  // namespace

HybridReport RunHybrid(HybridSystem& system, Integrator& integrator, Eigen::VectorXd& x,
                       const HybridDriverOptions& options) {
  options.Validate();
  const auto wall0 = std::chrono::steady_clock::now();
  const double T = system.SamplePeriod();
  if (!(T > 0.0) || !std::isfinite(T))
    throw std::invalid_argument("hybrid driver: SamplePeriod() must be finite and > 0");
  if (x.size() != system.StateSize())
    throw std::invalid_argument("hybrid driver: state size differs from the system's");

  const std::vector<double> events = system.EventTimes();
  for (size_t j = 1; j < events.size(); ++j)
    if (events[j] < events[j - 1])
      throw std::invalid_argument("hybrid driver: EventTimes() must be ascending");

  HybridReport report;
  const IntegratorStats stats0 = integrator.cumulative_stats();
  const double t0 = options.t_start_s, tf = options.t_final_s;
  auto close = [&](double a, double b) {
    return std::abs(a - b) <= options.time_tolerance * std::max(1.0, std::abs(b));
  };
  auto finish = [&](HybridStatus status, double t, std::string message) {
    report.status = status;
    report.t_end_s = t;
    report.message = std::move(message);
    report.stats = integrator.cumulative_stats() - stats0;  // counters over this run only
    report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return report;
  };

  size_t next_event = 0;
  // Events at or before the start are applied first.
  while (next_event < events.size() &&
         (events[next_event] < t0 || close(events[next_event], t0))) {
    ++report.events;
    DiscreteOutcome o = system.OnEvent(static_cast<int>(next_event), t0, x);
    ++next_event;
    if (o.stop) return finish(HybridStatus::kStoppedBySystem, t0, o.stop_reason);
  }
  long k = 0;
  {
    DiscreteOutcome o = system.OnSample(0, t0, x);
    ++report.samples;
    if (options.on_sample) options.on_sample(0, t0, x);
    if (o.stop) return finish(HybridStatus::kStoppedBySystem, t0, o.stop_reason);
  }
  integrator.Reset(t0, x);
  double t = t0;
  const bool on_jump = options.restart.policy == RestartPolicy::kOnJump;
  Eigen::VectorXd jump = Eigen::VectorXd::Zero(on_jump ? x.size() : 0);

  while (t < tf && !close(t, tf)) {
    const double t_sample = t0 + static_cast<double>(k + 1) * T;
    double t_stop = std::min(t_sample, tf);
    if (next_event < events.size()) t_stop = std::min(t_stop, events[next_event]);
    // Snap to the sample instant if an event lies within tolerance of it.
    if (close(t_stop, t_sample)) t_stop = t_sample;
    if (close(t_stop, tf)) t_stop = std::min(t_stop, tf);

    AdvanceResult r = integrator.AdvanceTo(t_stop);
    x = integrator.state();
    if (r.status == AdvanceStatus::kFailure) {
      report.flag_name = r.flag_name;
      return finish(HybridStatus::kSolverFailure, r.t, r.message);
    }
    if (r.status == AdvanceStatus::kRootFound) {
      DiscreteOutcome o = system.OnRoot(r.roots, r.t, x);
      if (o.stop) {
        std::ostringstream os;
        os << o.stop_reason << " at t = " << r.t << " s";
        return finish(HybridStatus::kStoppedByRoot, r.t, os.str());
      }
      integrator.Reset(r.t, x);
      t = r.t;
      continue;
    }
    t = t_stop;
    bool event_applied = false, sampled = false;
    while (next_event < events.size() && close(events[next_event], t)) {
      ++report.events;
      DiscreteOutcome o = system.OnEvent(static_cast<int>(next_event), t, x);
      ++next_event;
      event_applied = true;
      if (o.stop) return finish(HybridStatus::kStoppedBySystem, t, o.stop_reason);
    }
    if (t == t_sample) {
      ++k;
      DiscreteOutcome o = system.OnSample(k, t, x);
      ++report.samples;
      if (options.on_sample) options.on_sample(k, t, x);
      sampled = true;
      if (o.stop) return finish(HybridStatus::kStoppedBySystem, t, o.stop_reason);
    }
    if ((!event_applied && !sampled) || close(t, tf)) continue;
    bool restart = !on_jump || event_applied || x != integrator.state() ||
                   !system.CalcHeldInputJump(jump);
    if (!restart) {
      const double J = WeightedJump(jump, x, std::min(std::abs(integrator.NextStepSize()), T),
                                    integrator.options());
      restart = !(J <= options.restart.jump_bound);
      if (restart) ++report.jump_restarts;
      else report.max_continued_jump = std::max(report.max_continued_jump, J);
    }
    if (restart) integrator.Reset(t, x);
    else integrator.ContinueAfterInputChange();
  }
  return finish(HybridStatus::kCompleted, tf, "reached t_final");
}

}  // namespace roverhm
