// HybridSystem: a sampled-data system, the shape of every simulation in roverhm.
//
// Continuous state x(t) (plant, motor electrics, monitor filters) obeys dx/dt = f(t, x; u_k)
// between sample instants t_k = t_0 + k*T_s, where u_k are values held constant over
// [t_k, t_{k+1}) (zero-order hold: controller outputs, sampled sensor values fed to filters).
// At each t_k the system samples its sensors, updates discrete state (controllers, guidance)
// and the held values, and may reset x. Scheduled events (fault onsets) fall between or on
// samples and are applied exactly at their time; root functions (OdeSystem::CalcRoots) are
// witnesses of conditions that end a run (tip-over).
//
// The driver (integrators/hybrid_driver.h) integrates only up to the next sample or event,
// applies it, and continues (Drake's simulator loop, SUNDIALS' stop time). It re-initialises
// the integrator there (CVodeReInit) after an event, a root, a state reset in place, or a held
// input jump too large for the integrator's error control to absorb; the system reports how
// far its held inputs moved through CalcHeldInputJump.
#pragma once

#include <string>
#include <vector>

#include "core/system/ode_system.h"

namespace roverhm {

// What a discrete update asks the driver to do next.
struct DiscreteOutcome {
  bool stop = false;          // end the run (mission complete, left terrain, ...)
  std::string stop_reason;    // why, for the report
  static DiscreteOutcome Continue() { return {}; }
  static DiscreteOutcome Stop(std::string reason) { return {true, std::move(reason)}; }
};

class HybridSystem : public OdeSystem {
 public:
  // Sample period T_s in seconds (> 0).
  virtual double SamplePeriod() const = 0;

  // Scheduled event times in seconds, ascending (e.g. fault onsets). An event at the same
  // time as a sample is applied before that sample's update.
  virtual std::vector<double> EventTimes() const { return {}; }

  // Discrete update at sample k (t = t_0 + k*T_s, k = 0 before any integration).
  // x (dim StateSize()) may be reset in place.
  virtual DiscreteOutcome OnSample(long k, double t, Eigen::Ref<Eigen::VectorXd> x) = 0;

  // How far the last OnSample moved the held inputs, as the jump it made in the right-hand
  // side at the state it left:
  //     jump = f(t_k, x_k; u_k) − f(t_k, x_k; u_{k−1})      (dim StateSize(), units of ẋ),
  // the derivative the integrator's history does not know about. The driver weighs it with
  // the integrator's tolerances to decide whether to restart (hybrid_driver.h). Returns false
  // when the system cannot say (the default): the driver then restarts at every sample. A
  // system that returns true must keep its root functions independent of the held inputs
  // (the integrator keeps their last values across a sample it does not restart at).
  virtual bool CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> /*jump*/) const { return false; }

  // Scheduled event `index` (into EventTimes()) at time t.
  virtual DiscreteOutcome OnEvent(int /*index*/, double /*t*/, Eigen::Ref<Eigen::VectorXd> /*x*/) {
    return DiscreteOutcome::Continue();
  }

  // A root function fired (roots[i] = +1 rising, -1 falling, 0 not). Default: stop the run
  // naming the root.
  virtual DiscreteOutcome OnRoot(const std::vector<int>& roots, double /*t*/,
                                 Eigen::Ref<Eigen::VectorXd> /*x*/) {
    for (size_t i = 0; i < roots.size(); ++i)
      if (roots[i] != 0) return DiscreteOutcome::Stop(RootName(static_cast<int>(i)));
    return DiscreteOutcome::Continue();
  }
};

}  // namespace roverhm
