#include "core/sim/mission_system.h"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

const char* ToString(ObserverMode m) {
  switch (m) {
    case ObserverMode::kNone: return "none";
    case ObserverMode::kClosedLoop: return "closed_loop";
    case ObserverMode::kOpenLoop: return "open_loop";
  }
  return "?";
}

ObserverMode ParseObserverMode(const std::string& s, const std::string& option) {
  if (s == "none") return ObserverMode::kNone;
  if (s == "closed_loop") return ObserverMode::kClosedLoop;
  if (s == "open_loop") return ObserverMode::kOpenLoop;
  throw std::invalid_argument(option + ": unknown observer mode '" + s +
                              "' (allowed: none|closed_loop|open_loop)");
}

MissionSystem::MissionSystem(std::shared_ptr<const RoverModel> real_model,
                             std::shared_ptr<const RoverModel> observer_model,
                             const MissionSpec& mission, const RoverAgentConfig& real,
                             const RoverAgentConfig& observer, const MissionSystemOptions& options)
    : mission_(mission),
      options_(options),
      real_(std::move(real_model), mission, real, 0) {
  n_ = RoverState::kSize;
  if (options_.monitor && options_.observer == ObserverMode::kNone)
    throw std::invalid_argument("MissionSystem: the health monitor needs an observer "
                                "(observer mode none is only valid with monitor off)");
  if (options_.observer != ObserverMode::kNone) {
    if (!observer_model) throw std::invalid_argument("MissionSystem: observer model is null");
    RoverAgentConfig oc = observer;
    oc.sample_period_s = real.sample_period_s;
    block_ = std::make_unique<ObserverMonitorBlock>(
        std::move(observer_model), mission, oc, n_,
        options_.monitor ? std::optional<HealthMonitorParams>(options_.monitor_params) : std::nullopt);
    n_ += block_->StateSize();
  }
  // Scheduled events: onsets of the real rover's faults, ascending.
  std::vector<int> order(real_.config().faults.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return real_.config().faults[a].onset_s < real_.config().faults[b].onset_s;
  });
  for (int i : order)
    if (real_.config().faults[i].type != FaultType::kNone) event_fault_index_.push_back(i);
  DeclareColumns();
}

Eigen::VectorXd MissionSystem::InitialState() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
  real_.InitialiseState(x, workspaces_.real);
  if (block_) block_->InitialiseState(x, workspaces_.observer);
  return x;
}

void MissionSystem::CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> xdot) const {
  real_.CalcDerivatives(x, xdot, workspaces_.real);
  if (block_) block_->CalcDerivatives(x, xdot, workspaces_.observer);
}

void MissionSystem::CalcDenseJacobian(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      Eigen::Ref<Eigen::MatrixXd> J) const {
  real_.CalcJacobian(x, J, workspaces_.real);
  if (block_) block_->CalcJacobian(x, J, workspaces_.observer);
}

std::vector<Eigen::Triplet<double>> MissionSystem::JacobianPattern() const {
  auto p = RoverModel::JacobianPattern(real_.offset());
  if (block_) block_->AppendJacobianPattern(p);
  return p;
}

int MissionSystem::RootCount() const {
  return RoverModel::kRootCount * (block_ ? 2 : 1);
}

void MissionSystem::CalcRoots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::VectorXd> g) const {
  real_.model().CalcRoots(x.segment<RoverState::kSize>(real_.offset()),
                          g.segment<RoverModel::kRootCount>(0));
  if (block_) block_->CalcRoots(x, g.segment<RoverModel::kRootCount>(RoverModel::kRootCount));
}

std::vector<RootDirection> MissionSystem::RootDirections() const {
  return std::vector<RootDirection>(RootCount(), RootDirection::kFalling);
}

std::string MissionSystem::RootName(int i) const {
  const std::string who = i < RoverModel::kRootCount ? "rover" : "observer";
  return who + " " + RoverModel::RootName(i % RoverModel::kRootCount);
}

std::vector<double> MissionSystem::EventTimes() const {
  std::vector<double> t;
  for (int i : event_fault_index_) t.push_back(real_.config().faults[i].onset_s);
  return t;
}

DiscreteOutcome MissionSystem::OnEvent(int index, double, Eigen::Ref<Eigen::VectorXd> x) {
  real_.OnFaultOnset(event_fault_index_.at(index), x);
  return DiscreteOutcome::Continue();
}

DiscreteOutcome MissionSystem::Stop(RunStatus status, std::string reason) {
  outcome_.stop_status = status;
  outcome_.stop_reason = std::move(reason);
  return DiscreteOutcome::Stop(outcome_.stop_reason);
}

DiscreteOutcome MissionSystem::OnRoot(const std::vector<int>& roots, double,
                                      Eigen::Ref<Eigen::VectorXd>) {
  // The driver appends the time to the report's message.
  for (size_t i = 0; i < roots.size(); ++i) {
    if (roots[i] == 0) continue;
    const int root = static_cast<int>(i);
    return Stop(RoverModel::RootStatus(root % RoverModel::kRootCount), RootName(root));
  }
  return DiscreteOutcome::Continue();
}

DiscreteOutcome MissionSystem::OnSample(long k, double t, Eigen::Ref<Eigen::VectorXd> x) {
  const AgentSample& rs = real_.OnSample(k, t, x, workspaces_.real);
  if (block_ && k == 0 && options_.observer_starts_from_navigation)
    block_->RestartObserverAt({rs.measurement.x_m, rs.measurement.y_m}, rs.navigation.heading_rad, x,
                              workspaces_.observer);
  if (block_) {
    const RoverInputs forced = real_.inputs();
    const bool open = options_.observer == ObserverMode::kOpenLoop;
    const int follow = options_.observer_follows_waypoints ? rs.guidance.target_index : -1;
    block_->SampleObserver(k, t, x, workspaces_.observer, open ? &forced : nullptr, follow);
    block_->SampleMonitor(k, t, x, MonitoredSignalsOf(rs, real_.inputs()));
  }
  Record(t, x);
  if (!rs.contacts_valid) {
    std::ostringstream os;
    os << "rover left the terrain (a wheel has no valid terrain data) at t = " << t << " s";
    return Stop(RunStatus::kLeftTerrain, os.str());
  }
  if (rs.guidance.complete && !outcome_.completed) {
    outcome_.completed = true;
    outcome_.completion_time_s = t;
    if (options_.stop_when_complete) {
      std::ostringstream os;
      os << "mission complete at t = " << t << " s";
      return Stop(RunStatus::kCompleted, os.str());
    }
  }
  return DiscreteOutcome::Continue();
}

bool MissionSystem::CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump) const {
  jump.setZero();
  real_.CalcHeldInputJump(jump);
  if (block_) block_->CalcHeldInputJump(jump);
  return true;
}

void MissionSystem::DeclareColumns() {
  columns_ = SignalColumns(block_ != nullptr, monitor() != nullptr);
  for (const SignalColumn& c : columns_) series_.AddColumn(c.name, c.unit);
  // One row per sample of the whole mission: no reallocation (and copy) while it runs.
  series_.ReserveRows(static_cast<long>(mission_.duration_s / real_.config().sample_period_s) + 2);
}

void MissionSystem::Record(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
  double* row = series_.AppendRow();
  for (size_t i = 0; i < columns_.size(); ++i)
    row[i] = SignalValue(columns_[i].signal, columns_[i].wheel, t, x);
}

double MissionSystem::SignalValue(Signal signal, int wheel, double t,
                                  const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const AgentSample& a = real_.last_sample();
  const RoverStateLayout rover{real_.offset()};
  auto flag = [](bool b) { return b ? 1.0 : 0.0; };
  switch (signal) {
    case Signal::kTime: return t;
    case Signal::kX: return a.truth.x_m;
    case Signal::kY: return a.truth.y_m;
    case Signal::kZ: return x[rover.Z()];
    case Signal::kRoll: return x[rover.Roll()];
    case Signal::kPitch: return x[rover.Pitch()];
    case Signal::kYaw: return a.truth.heading_rad;
    case Signal::kU: return a.truth.speed_m_s;
    case Signal::kV: return x[rover.V()];
    case Signal::kR: return x[rover.R()];
    case Signal::kHeadingMeasured: return a.measurement.heading_rad;
    case Signal::kSpeedMeasured: return a.measurement.speed_m_s;
    case Signal::kYawRateMeasured: return a.measurement.yaw_rate_rad_s;
    case Signal::kAccelMeasured: return a.measurement.forward_accel_m_s2;
    case Signal::kXMeasured: return a.measurement.x_m;
    case Signal::kYMeasured: return a.measurement.y_m;
    case Signal::kHeadingEstimate: return a.navigation.heading_rad;
    case Signal::kSpeedEstimate: return a.navigation.speed_m_s;
    case Signal::kLeftVoltage: return real_.inputs().LeftVoltage_V();
    case Signal::kRightVoltage: return real_.inputs().RightVoltage_V();
    case Signal::kHeadingCommandFiltered: return a.control.heading_cmd_filtered_rad;
    case Signal::kTargetIndex: return a.guidance.target_index;
    case Signal::kDistanceToTarget: return a.guidance.distance_to_target_m;
    case Signal::kWheelSpeed: return a.truth.wheel_speed_rad_s[static_cast<size_t>(wheel)];
    case Signal::kMotorCurrent: return x[rover.MotorCurrent(wheel)];
    case Signal::kWheelSpeedMeasured: return a.measurement.wheel_speed_rad_s[static_cast<size_t>(wheel)];
    case Signal::kMotorCurrentMeasured: return a.measurement.motor_current_A[static_cast<size_t>(wheel)];
    case Signal::kContactsValid: return flag(a.contacts_valid);
    case Signal::kCount: break;
    default:  // observer and monitor blocks (only declared when present: block_ is non-null)
      return block_->SignalValue(signal, wheel, a.guidance.complete);
  }
  throw std::logic_error("MissionSystem::SignalValue: Signal::kCount is not a signal");
}

std::vector<std::string> MissionSystem::StateNames() const {
  std::vector<std::string> names = RoverState::StateNames("");
  if (block_) block_->AppendStateNames(names);
  return names;
}

std::vector<double> MissionSystem::AbsoluteTolerances(double scale) const {
  std::vector<double> atol = RoverState::AbsoluteTolerances(scale);
  if (block_) block_->AppendAbsoluteTolerances(scale, atol);
  return atol;
}

}  // namespace roverhm
