// MissionSystem: the coupled sampled-data system of one mission (paper Fig. 1) as a
// HybridSystem for the driver in integrators/hybrid_driver.h.
//
// Continuous state (CVODE integrates all of it together, with error control):
//     x = [ real rover (24) | observer rover (24, if any) | monitor filters (if any) ]
// The observer and the monitor are one ObserverMonitorBlock (core/sim/observer_monitor_block.h,
// shared with TelemetrySystem). The monitor needs the observer: its residuals are
// R_ψ = wrap(ψ_m − ψ_obs) and R_V = V_m − V_obs, its vitals come from the real rover's
// measured signals, and its filter states (health filter, HPF, LPF) are integrated with the
// plants, driven by values held over each sample interval.
// Discrete state: guidance, controllers, held voltages, plant faults.
// At each sample t_k = k T_s: both rovers sample their sensors; the real rover's GNC runs on
// its (noisy, possibly faulty) measurements; the observer runs its own GNC on ideal
// measurements of itself (closed loop) or takes the real rover's voltages (open loop); one
// row is recorded: the columns of the signal schema (core/sim/signals.h) for the blocks
// present. Fault onsets are scheduled events. Roots: tip-over (roll, pitch) and "left
// terrain" of either rover end the run with their RunStatus (RoverModel::RootStatus), as does
// a wheel without valid terrain data at a sample; the mission ends when the real rover has
// collected its last waypoint.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/monitor/health_monitor.h"
#include "core/sim/observer_monitor_block.h"
#include "core/sim/rover_agent.h"
#include "core/sim/run_status.h"
#include "core/sim/signals.h"
#include "core/sim/time_series.h"
#include "core/system/hybrid_system.h"

namespace roverhm {

enum class ObserverMode { kNone, kClosedLoop, kOpenLoop };
const char* ToString(ObserverMode m);
ObserverMode ParseObserverMode(const std::string& s, const std::string& option);

struct MissionSystemOptions {
  ObserverMode observer = ObserverMode::kClosedLoop;
  bool stop_when_complete = true;  // end the run when the real rover finishes its mission
  bool monitor = true;             // run the health monitor (requires an observer)
  // Closed loop: the observer's active waypoint is the real rover's (lockstep: it collects
  // none on its own). The two rovers' positions enter an acceptance circle a few samples
  // apart; without this both turn at different times and every residual sees the mismatch at
  // each waypoint switch (docs/model.md §7.1).
  bool observer_follows_waypoints = true;
  // At sample 0 the observer is restarted at rest where the real rover's navigation puts it
  // (measured position, estimated heading of that sample) instead of at mission.start, the
  // true pose (docs/model.md, "What the onboard model knows").
  bool observer_starts_from_navigation = false;
  HealthMonitorParams monitor_params;
};

struct MissionOutcome {
  bool completed = false;          // real rover collected every waypoint
  double completion_time_s = -1;   // when (−1 if not)
  // Set when the system stopped the run: completed (stop_when_complete), tip-over-roll,
  // tip-over-pitch or left-terrain; empty when it ran until the driver stopped it.
  std::optional<RunStatus> stop_status;
  std::string stop_reason;         // why and who ("observer left terrain")
};

class MissionSystem final : public HybridSystem {
 public:
  MissionSystem(std::shared_ptr<const RoverModel> real_model,
                std::shared_ptr<const RoverModel> observer_model, const MissionSpec& mission,
                const RoverAgentConfig& real, const RoverAgentConfig& observer,
                const MissionSystemOptions& options);

  Eigen::VectorXd InitialState() const;

  // OdeSystem
  int StateSize() const override { return n_; }
  void CalcDerivatives(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> xdot) const override;
  bool HasDenseJacobian() const override { return true; }
  void CalcDenseJacobian(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::MatrixXd> J) const override;
  std::vector<Eigen::Triplet<double>> JacobianPattern() const override;
  int RootCount() const override;
  void CalcRoots(double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::VectorXd> g) const override;
  std::vector<RootDirection> RootDirections() const override;
  std::string RootName(int i) const override;

  // HybridSystem
  double SamplePeriod() const override { return real_.config().sample_period_s; }
  std::vector<double> EventTimes() const override;
  DiscreteOutcome OnSample(long k, double t, Eigen::Ref<Eigen::VectorXd> x) override;
  // Both rovers' voltage jumps and the monitor filters' (their rates before and after the
  // sample's held inputs, at the same state).
  bool CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump) const override;
  DiscreteOutcome OnEvent(int index, double t, Eigen::Ref<Eigen::VectorXd> x) override;
  DiscreteOutcome OnRoot(const std::vector<int>& roots, double t,
                         Eigen::Ref<Eigen::VectorXd> x) override;

  const TimeSeries& series() const { return series_; }
  const MissionOutcome& outcome() const { return outcome_; }
  const RoverAgent& real() const { return real_; }
  const RoverAgent* observer() const { return block_ ? &block_->observer() : nullptr; }
  // The observer and the monitor (null with observer mode none).
  const ObserverMonitorBlock* observer_block() const { return block_.get(); }
  const MissionSpec& mission() const { return mission_; }
  const HealthMonitor* monitor() const { return block_ ? block_->monitor() : nullptr; }
  int monitor_offset() const { return block_ ? block_->monitor_offset() : -1; }

  // Component names of the continuous state (for diagnostics and tolerances).
  std::vector<std::string> StateNames() const;
  // Per-component absolute tolerances scaled by `scale` (positions, angles, speeds, currents
  // get their own natural sizes; docs/numerics.md §3: atol dominates the step count).
  std::vector<double> AbsoluteTolerances(double scale) const;

 private:
  void DeclareColumns();
  void Record(double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  // Value of `signal` (of wheel `wheel` for per-wheel signals) at sample time t.
  double SignalValue(Signal signal, int wheel, double t,
                     const Eigen::Ref<const Eigen::VectorXd>& x) const;
  DiscreteOutcome Stop(RunStatus status, std::string reason);

  MissionSpec mission_;
  MissionSystemOptions options_;
  RoverAgent real_;
  std::unique_ptr<ObserverMonitorBlock> block_;  // observer and monitor; null: observer none
  // The plants' scratch (suspension warm start, evaluation counters), one per rover. The
  // integrator evaluates the system through the const OdeSystem interface, so the scratch of
  // those evaluations is the one mutable part of a MissionSystem.
  struct Workspaces {
    RoverWorkspace real, observer;
  };
  mutable Workspaces workspaces_;
  int n_ = 0;
  std::vector<int> event_fault_index_;  // EventTimes()[j] -> index into real faults
  TimeSeries series_;
  std::vector<SignalColumn> columns_;  // series_ layout, in column order
  MissionOutcome outcome_;
};

}  // namespace roverhm
