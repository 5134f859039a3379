// ObserverMonitorBlock: the fault-free observer rover and the health monitor it feeds — the part
// of a lead system that is the same whether the real rover is simulated (MissionSystem,
// core/sim/mission_system.h) or read from a log (TelemetrySystem, core/sim/telemetry_system.h).
//
// Continuous state: a segment of the lead system's x, starting at offset():
//     [ observer rover (RoverState::kSize = 24) | monitor filters (monitor()->StateSize()) ]
// (no monitor part when the block runs without a monitor). The block gives that segment's
// derivatives, Jacobian (the observer's from RoverModel; the monitor's is constant,
// block-diagonal and does not couple to the rovers: its inputs only change at samples),
// sparsity pattern, roots (the observer's tip-over and left-terrain witnesses), absolute
// tolerances and state names.
//
// Discrete part, per sample k (the lead calls, in order):
//   SampleObserver  the observer's ideal sensors, navigation, guidance (its own waypoints, or
//                   following another rover's active waypoint) and control — or, open loop,
//                   the held voltages it is given;
//   SampleMonitor   the monitor fed MakeMonitorInputs(real, observer) (core/sim/monitor_feed.h):
//                   HealthMonitor::Step, which starts the run at k = 0;
//   SignalValue     the observer- and monitor-block columns of the recorded row.
// The monitor is an immutable HealthMonitor; its per-run discrete state is the block's
// HealthMonitorData. The observer plant's scratch (RoverWorkspace) is the lead system's, passed
// in, as for the real rover.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/monitor/health_monitor.h"
#include "core/sim/monitor_feed.h"
#include "core/sim/rover_agent.h"
#include "core/sim/signals.h"

namespace roverhm {

class ObserverMonitorBlock {
 public:
  // `config`: the observer's GNC and sample period (its faults are dropped: the observer is
  // fault-free by definition). `offset`: where the block starts in the lead system's state.
  // `monitor`: the monitor's parameters, or nullopt for an observer without a monitor.
  ObserverMonitorBlock(std::shared_ptr<const RoverModel> model, const MissionSpec& mission,
                       RoverAgentConfig config, int offset,
                       const std::optional<HealthMonitorParams>& monitor);

  int offset() const { return observer_.offset(); }
  int StateSize() const { return size_; }
  // Start of the monitor's states in the lead system's state (−1 without a monitor).
  int monitor_offset() const { return monitor_ ? offset() + RoverState::kSize : -1; }
  const RoverAgent& observer() const { return observer_; }
  const HealthMonitor* monitor() const { return monitor_ ? &*monitor_ : nullptr; }
  const HealthMonitorData& monitor_data() const { return monitor_data_; }
  const MonitorSample& monitor_sample() const { return monitor_sample_; }
  const MonitorInputs& monitor_inputs() const { return monitor_inputs_; }

  // The observer's resting start state into its segment; the monitor's states are set at the
  // first sample (HealthMonitor::Step).
  void InitialiseState(Eigen::Ref<Eigen::VectorXd> x_full, RoverWorkspace& ws) const;
  // Before its first sample: the observer starts over, at rest at `start` with heading
  // `heading_rad` instead of the mission's start (the real rover's navigation estimate at t_0:
  // docs/model.md, "What the onboard model knows"), and its resting state goes into x_full.
  void RestartObserverAt(const Waypoint& start, double heading_rad, Eigen::Ref<Eigen::VectorXd> x_full,
                         RoverWorkspace& ws);
  void CalcDerivatives(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                       Eigen::Ref<Eigen::VectorXd> xdot_full, RoverWorkspace& ws) const;
  // The block's diagonal block of ∂ẋ/∂x into J_full (zeroed by the caller).
  void CalcJacobian(const Eigen::Ref<const Eigen::VectorXd>& x_full, Eigen::Ref<Eigen::MatrixXd> J_full,
                    RoverWorkspace& ws) const;
  void AppendJacobianPattern(std::vector<Eigen::Triplet<double>>& pattern) const;
  // The observer's RoverModel::kRootCount witness functions into g.
  void CalcRoots(const Eigen::Ref<const Eigen::VectorXd>& x_full, Eigen::Ref<Eigen::VectorXd> g) const;
  // "observer.<rover state>", then "monitor.<monitor state>".
  void AppendStateNames(std::vector<std::string>& names) const;
  // The rover's natural sizes × scale, then `scale` for every monitor state (health ~1, residual
  // tolerances ~1e-2 rad, m/s: docs/numerics.md §3).
  void AppendAbsoluteTolerances(double scale, std::vector<double>& atol) const;

  // Sample k of the observer: `forced` (open loop) replaces its control's voltages;
  // follow_target_index ≥ 0 makes its guidance follow that active waypoint.
  const AgentSample& SampleObserver(long k, double t, const Eigen::Ref<const Eigen::VectorXd>& x_full,
                                    RoverWorkspace& ws, const RoverInputs* forced, int follow_target_index);
  // The observer's monitored signals at its last sample.
  MonitoredSignals ObserverSignals() const;
  // Sample k of the monitor (after SampleObserver at the same k): inputs from `real` and the
  // observer, its discrete update and, at k = 0, its initial state in x_full. No-op without a
  // monitor.
  void SampleMonitor(long k, double t, Eigen::Ref<Eigen::VectorXd> x_full, const MonitoredSignals& real);
  // The held-input jump f(x; inputs after the last sample) − f(x; inputs before) on the block's
  // segment of jump_full: the observer's voltage jump (RoverAgent::CalcHeldInputJump) and the
  // monitor filters' rate difference at the same state (recorded by SampleMonitor).
  void CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump_full) const;
  // Value of an observer- or monitor-block signal at the last sample (ObserverOrMonitorSignalValue).
  double SignalValue(Signal signal, int wheel, bool real_complete) const;

 private:
  MissionSpec mission_;
  RoverAgent observer_;
  std::optional<HealthMonitor> monitor_;
  HealthMonitorData monitor_data_;
  MonitorSample monitor_sample_;
  MonitorInputs monitor_inputs_;  // inputs of the last sample (logged: commands)
  Eigen::MatrixXd monitor_jacobian_;  // constant
  Eigen::VectorXd monitor_rate_before_, monitor_jump_;  // the monitor's held-input jump
  int size_ = 0;
};

}  // namespace roverhm
