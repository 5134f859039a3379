#include "core/sim/telemetry_system.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace roverhm {

namespace {
RoverAgentConfig ObserverConfig(RoverAgentConfig c, const TelemetryLog& log) {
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
      block_(std::move(observer_model), mission, ObserverConfig(observer, log), 0, options.monitor_params) {
  if (options_.observer == ObserverMode::kNone)
    throw std::invalid_argument("TelemetrySystem: the monitor needs an observer (closed_loop or open_loop)");
  if (log_.t_s.empty()) throw std::invalid_argument("TelemetrySystem: empty log");
  if (mission_.waypoints.empty()) throw std::invalid_argument("TelemetrySystem: mission without waypoints");
  // An index beyond the mission would silently mark it complete (and switch the monitor off).
  const int n_wp = static_cast<int>(mission_.waypoints.size());
  for (size_t r = 0; r < log_.real.size(); ++r)
    if (log_.real[r].target_index < 0 || log_.real[r].target_index > n_wp)
      throw std::invalid_argument(log_.source + ": row " + std::to_string(r + 1) + ", column 'target_index': " +
                                  std::to_string(log_.real[r].target_index) + " is not in 0 .. " +
                                  std::to_string(n_wp) + " (the mission's waypoint count)");
  n_ = block_.StateSize();
  columns_ = SignalColumns(true, true);
  for (const SignalColumn& c : columns_) series_.AddColumn(c.name, c.unit);
  series_.ReserveRows(log_.LastSample() + 1);  // one row per sample instant of the log
}

Eigen::VectorXd TelemetrySystem::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
  block_.InitialiseState(x, observer_workspace_);
  return x;
}

void TelemetrySystem::CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      Eigen::Ref<Eigen::VectorXd> xdot) const {
  block_.CalcDerivatives(x, xdot, observer_workspace_);
}

void TelemetrySystem::CalcDenseJacobian(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                        Eigen::Ref<Eigen::MatrixXd> J) const {
  block_.CalcJacobian(x, J, observer_workspace_);
}

std::vector<Eigen::Triplet<double>> TelemetrySystem::JacobianPattern() const {
  std::vector<Eigen::Triplet<double>> p;
  block_.AppendJacobianPattern(p);
  return p;
}

void TelemetrySystem::CalcRoots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                Eigen::Ref<Eigen::VectorXd> g) const {
  block_.CalcRoots(x, g);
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
  const AgentSample& os = block_.SampleObserver(k, t, x, observer_workspace_, open ? &forced : nullptr, follow);
  const MonitoredSignals obs = block_.ObserverSignals();
  // Without logged commands the observer's stand in (open loop: its guidance's reference).
  if (!log_.has_heading_command)
    real.heading_command_rad = open ? os.guidance.heading_ref_rad : obs.heading_command_rad;
  if (!log_.has_velocity_command) real.velocity_command_m_s = obs.velocity_command_m_s;

  block_.SampleMonitor(k, t, x, real);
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
  block_.CalcHeldInputJump(jump);
  return true;
}

void TelemetrySystem::Record(double t, const MonitoredSignals& real, size_t row) {
  double* out = series_.AppendRow();
  for (size_t i = 0; i < columns_.size(); ++i) {
    const SignalColumn& c = columns_[i];
    if (Spec(c.signal).block != SignalBlock::kRover) {
      out[i] = block_.SignalValue(c.signal, c.wheel, real.complete);
    } else if (c.signal == Signal::kTime) {
      out[i] = t;
    } else {
      const auto it = log_.rover_columns.find(static_cast<int>(i));
      if (it != log_.rover_columns.end()) out[i] = it->second[row];  // else NaN: not logged
    }
  }
}

std::vector<double> TelemetrySystem::AbsoluteTolerances(double scale) const {
  std::vector<double> atol;
  block_.AppendAbsoluteTolerances(scale, atol);
  return atol;
}

}  // namespace roverhm
