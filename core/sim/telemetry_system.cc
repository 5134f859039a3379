#include "core/sim/telemetry_system.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace roverhm {

namespace {
RoverAgentConfig ObserverConfig(RoverAgentConfig c, const TelemetryLog& log) {
  c.faults.clear();  // the observer is fault-free by definition
  c.sample_period_s = log.period_s;
  return c;
}
}  // namespace

TelemetrySystem::TelemetrySystem(std::shared_ptr<const RoverModel> observer_model,
                                 const MissionSpec& mission, const RoverAgentConfig& observer,
                                 const TelemetryLog& log, const TelemetrySystemOptions& options)
    : mission_(mission),
      log_(log),
      options_(options),
      observer_(std::move(observer_model), mission, ObserverConfig(observer, log), 0),
      monitor_(options.monitor_params) {
  if (options_.observer == ObserverMode::kNone)
    throw std::invalid_argument("TelemetrySystem: the monitor needs an observer (closed_loop or open_loop)");
  if (log_.t_s.empty()) throw std::invalid_argument("TelemetrySystem: empty log");
  if (mission_.waypoints.empty()) throw std::invalid_argument("TelemetrySystem: mission without waypoints");
  monitor_offset_ = RoverState::kSize;
  n_ = monitor_offset_ + monitor_.StateSize();
  monitor_jacobian_ = Eigen::MatrixXd::Zero(monitor_.StateSize(), monitor_.StateSize());
  monitor_.CalcJacobian(monitor_jacobian_);
  monitor_rate_before_ = monitor_jump_ = Eigen::VectorXd::Zero(monitor_.StateSize());
  columns_ = SignalColumns(true, true);
  for (const SignalColumn& c : columns_) series_.AddColumn(c.name, c.unit);
  series_.ReserveRows(log_.LastSample() + 1);  // one row per sample instant of the log
}

Eigen::VectorXd TelemetrySystem::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
  observer_.InitialiseState(x);
  return x;
}

void TelemetrySystem::CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      Eigen::Ref<Eigen::VectorXd> xdot) const {
  observer_.CalcDerivatives(x, xdot);
  const int m = monitor_.StateSize();
  monitor_.CalcDerivatives(0.0, x.segment(monitor_offset_, m), xdot.segment(monitor_offset_, m));
}

void TelemetrySystem::CalcDenseJacobian(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                        Eigen::Ref<Eigen::MatrixXd> J) const {
  observer_.CalcJacobian(x, J);
  const int m = monitor_.StateSize();
  J.block(monitor_offset_, monitor_offset_, m, m) = monitor_jacobian_;
}

std::vector<Eigen::Triplet<double>> TelemetrySystem::JacobianPattern() const {
  auto p = RoverModel::JacobianPattern(observer_.offset());
  monitor_.AppendJacobianTriplets(monitor_offset_, p);
  return p;
}

void TelemetrySystem::CalcRoots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::Ref<Eigen::VectorXd> g) const {
  observer_.model().CalcRoots(x.segment<RoverState::kSize>(observer_.offset()),
                              g.segment<RoverModel::kRootCount>(0));
}

std::vector<RootDirection> TelemetrySystem::RootDirections() const {
  return std::vector<RootDirection>(RootCount(), RootDirection::kFalling);
}

std::string TelemetrySystem::RootName(int i) const { return "observer " + RoverModel::RootName(i); }

DiscreteOutcome TelemetrySystem::Stop(RunStatus status, std::string reason) {
  outcome_.stop_status = status;
  outcome_.stop_reason = std::move(reason);
  return DiscreteOutcome::Stop(outcome_.stop_reason);
}

DiscreteOutcome TelemetrySystem::OnRoot(const std::vector<int>& roots, double,
                                        Eigen::Ref<Eigen::VectorXd>) {
  for (size_t i = 0; i < roots.size(); ++i)
    if (roots[i] != 0) return Stop(RoverModel::RootStatus(static_cast<int>(i)), RootName(static_cast<int>(i)));
  return DiscreteOutcome::Continue();
}

DiscreteOutcome TelemetrySystem::OnSample(long k, double t, Eigen::Ref<Eigen::VectorXd> x) {
  // The row of instant k, or the last one before it (held over a gap).
  while (row_ + 1 < log_.k.size() && log_.k[row_ + 1] <= k) ++row_;
  if (log_.k[row_] != k) ++held_samples_;
  MonitoredSignals real = log_.real[row_];
  const int n_wp = static_cast<int>(mission_.waypoints.size());
  real.complete = real.target_index >= n_wp;
  real.target = mission_.waypoints[static_cast<size_t>(std::min(real.target_index, n_wp - 1))];

  const RoverInputs forced = RoverInputs::Sides(real.v_left_V, real.v_right_V);
  const bool open = options_.observer == ObserverMode::kOpenLoop;
  const int follow = options_.observer_follows_waypoints && !open ? real.target_index : -1;
  const AgentSample& os = observer_.OnSample(k, t, x, open ? &forced : nullptr, follow);
  const MonitoredSignals obs = MonitoredSignalsOf(os, observer_.inputs());
  // Without logged commands the observer's stand in (open loop: its guidance's reference).
  if (!log_.has_heading_command)
    real.heading_command_rad = open ? os.guidance.heading_ref_rad : obs.heading_command_rad;
  if (!log_.has_velocity_command) real.velocity_command_m_s = obs.velocity_command_m_s;

  const MonitorInputs in = MakeMonitorInputs(real, obs);
  auto xm = x.segment(monitor_offset_, monitor_.StateSize());
  monitor_.CalcDerivatives(t, xm, monitor_rate_before_);
  monitor_sample_ = monitor_.Step(k, t, xm, in);
  monitor_inputs_ = in;
  monitor_.CalcDerivatives(t, xm, monitor_jump_);
  monitor_jump_ -= monitor_rate_before_;
  Record(t, real, row_);
  if (real.complete && !outcome_.completed) {
    outcome_.completed = true;
    outcome_.completion_time_s = t;
  }
  if (k >= log_.LastSample()) {
    std::ostringstream msg;
    msg << "end of the log at t = " << t << " s";
    return Stop(outcome_.completed ? RunStatus::kCompleted : RunStatus::kTimeLimit, msg.str());
  }
  return DiscreteOutcome::Continue();
}

bool TelemetrySystem::CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump) const {
  jump.setZero();
  observer_.CalcHeldInputJump(jump);
  jump.segment(monitor_offset_, monitor_.StateSize()) = monitor_jump_;
  return true;
}

void TelemetrySystem::Record(double t, const MonitoredSignals& real, size_t row) {
  double* out = series_.AppendRow();
  const AgentSample& os = observer_.last_sample();
  for (size_t i = 0; i < columns_.size(); ++i) {
    const SignalColumn& c = columns_[i];
    if (Spec(c.signal).block != SignalBlock::kRover) {
      out[i] = ObserverOrMonitorSignalValue(c.signal, c.wheel, os, observer_.inputs(), monitor_sample_,
                                            monitor_inputs_, real.complete);
    } else if (c.signal == Signal::kTime) {
      out[i] = t;
    } else {
      const auto it = log_.rover_columns.find(static_cast<int>(i));
      if (it != log_.rover_columns.end()) out[i] = it->second[row];  // else NaN: not logged
    }
  }
}

std::vector<double> TelemetrySystem::AbsoluteTolerances(double scale) const {
  std::vector<double> atol = RoverState::AbsoluteTolerances(scale);
  atol.resize(static_cast<size_t>(n_), scale);
  return atol;
}

}  // namespace roverhm
