// TelemetrySystem: the health monitor on recorded telemetry, as a HybridSystem for the driver
// in integrators/hybrid_driver.h. It is MissionSystem (core/sim/mission_system.h) with the
// real rover replaced by a TelemetryLog (core/sim/telemetry_log.h).
//
// Continuous state (CVODE integrates all of it, with error control):
//     x = [ observer rover (24) | monitor filters ]
// At each sample t_k = t_0 + k T (T = the log's period): the log row of instant k (or, over a
// gap, the last row before it, held) gives the real rover's signals; the observer samples its
// ideal sensors and either runs its own GNC on the configured mission, following the logged
// active waypoint (closed loop: guidance raised to at least target_index, as
// observer_follows_waypoints does in a simulated mission), or takes the logged voltages
// v_left, v_right (open loop); the monitor is fed MakeMonitorInputs(real, observer) — the
// observer and the monitor are the ObserverMonitorBlock MissionSystem uses
// (core/sim/observer_monitor_block.h) — and one row of the signal schema is recorded: the rover
// block from the log (columns the log lacks are NaN), the observer and monitor blocks as in a
// simulated mission. The run ends at the log's last row, or when the observer tips over or
// leaves the terrain (its roots, as in MissionSystem).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/monitor/health_monitor.h"
#include "core/sim/mission_system.h"
#include "core/sim/observer_monitor_block.h"
#include "core/sim/rover_agent.h"
#include "core/sim/telemetry_log.h"
#include "core/sim/time_series.h"
#include "core/system/hybrid_system.h"

namespace roverhm {

struct TelemetrySystemOptions {
  ObserverMode observer = ObserverMode::kClosedLoop;  // closed_loop | open_loop
  bool observer_follows_waypoints = true;             // closed loop: follow target_index
  HealthMonitorParams monitor_params;
};

class TelemetrySystem final : public HybridSystem {
 public:
  // `log` must outlive the system. `observer.sample_period_s` is replaced by the log's period.
  TelemetrySystem(std::shared_ptr<const RoverModel> observer_model, const MissionSpec& mission,
                  const RoverAgentConfig& observer, const TelemetryLog& log,
                  const TelemetrySystemOptions& options);

  Eigen::VectorXd InitialState() const;

  int StateSize() const override { return n_; }
  void CalcDerivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> xdot) const override;
  bool HasDenseJacobian() const override { return true; }
  void CalcDenseJacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::MatrixXd> J) const override;
  std::vector<Eigen::Triplet<double>> JacobianPattern() const override;
  int RootCount() const override { return RoverModel::kRootCount; }
  void CalcRoots(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::VectorXd> g) const override;
  std::vector<RootDirection> RootDirections() const override;
  std::string RootName(int i) const override;

  double SamplePeriod() const override { return log_.period_s; }
  DiscreteOutcome OnSample(long k, double t, Eigen::Ref<Eigen::VectorXd> x) override;
  // As MissionSystem's: the observer's voltage jump and the monitor filters'.
  bool CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump) const override;
  DiscreteOutcome OnRoot(const std::vector<int>& roots, double t,
                         Eigen::Ref<Eigen::VectorXd> x) override;

  const TimeSeries& series() const { return series_; }
  const MissionOutcome& outcome() const { return outcome_; }
  const ObserverMonitorBlock& observer_block() const { return block_; }
  long held_samples() const { return held_samples_; }
  // Per-component absolute tolerances (as MissionSystem::AbsoluteTolerances).
  std::vector<double> AbsoluteTolerances(double scale) const;

 private:
  DiscreteOutcome Stop(RunStatus status, std::string reason);
  void Record(double t, const MonitoredSignals& real, size_t row);

  MissionSpec mission_;
  const TelemetryLog& log_;
  TelemetrySystemOptions options_;
  ObserverMonitorBlock block_;  // at offset 0
  // The observer plant's scratch, as MissionSystem's (the one mutable part: the integrator
  // evaluates through the const OdeSystem interface).
  mutable RoverWorkspace observer_workspace_;
  int n_ = 0;
  size_t row_ = 0;  // log row of the current sample (the last at or before it)
  long held_samples_ = 0;
  TimeSeries series_;
  std::vector<SignalColumn> columns_;
  MissionOutcome outcome_;
};

}  // namespace roverhm
