#include "core/sim/mission_system.h"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"
#include "core/sim/monitor_feed.h"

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
  if (options_.observer != ObserverMode::kNone) {
    if (!observer_model) throw std::invalid_argument("MissionSystem: observer model is null");
    RoverAgentConfig oc = observer;
    oc.faults.clear();  // the observer is fault-free by definition
    oc.sample_period_s = real.sample_period_s;
    observer_ = std::make_unique<RoverAgent>(std::move(observer_model), mission, oc, n_);
    n_ += RoverState::kSize;
  }
  if (options_.monitor) {
    if (!observer_)
      throw std::invalid_argument("MissionSystem: the health monitor needs an observer "
                                  "(observer mode none is only valid with monitor off)");
    monitor_ = std::make_unique<HealthMonitor>(options_.monitor_params);
    monitor_offset_ = n_;
    n_ += monitor_->StateSize();
    monitor_jacobian_ = Eigen::MatrixXd::Zero(monitor_->StateSize(), monitor_->StateSize());
    monitor_->CalcJacobian(monitor_jacobian_);
    monitor_rate_before_ = monitor_jump_ = Eigen::VectorXd::Zero(monitor_->StateSize());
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
  real_.InitialiseState(x);
  if (observer_) observer_->InitialiseState(x);
  return x;
}

void MissionSystem::CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::Ref<Eigen::VectorXd> xdot) const {
  real_.CalcDerivatives(x, xdot);
  if (observer_) observer_->CalcDerivatives(x, xdot);
  if (monitor_) {
    const int m = monitor_->StateSize();
    monitor_->CalcDerivatives(0.0, x.segment(monitor_offset_, m), xdot.segment(monitor_offset_, m));
  }
}

void MissionSystem::CalcDenseJacobian(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                                      Eigen::Ref<Eigen::MatrixXd> J) const {
  real_.CalcJacobian(x, J);
  if (observer_) observer_->CalcJacobian(x, J);
  if (monitor_) {
    const int m = monitor_->StateSize();
    J.block(monitor_offset_, monitor_offset_, m, m) = monitor_jacobian_;
  }
}

std::vector<Eigen::Triplet<double>> MissionSystem::JacobianPattern() const {
  auto p = RoverModel::JacobianPattern(real_.offset());
  if (observer_) {
    auto q = RoverModel::JacobianPattern(observer_->offset());
    p.insert(p.end(), q.begin(), q.end());
  }
  if (monitor_) monitor_->AppendJacobianTriplets(monitor_offset_, p);
  return p;
}

int MissionSystem::RootCount() const {
  return RoverModel::kRootCount * (observer_ ? 2 : 1);
}

void MissionSystem::CalcRoots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                              Eigen::Ref<Eigen::VectorXd> g) const {
  real_.model().CalcRoots(x.segment<RoverState::kSize>(real_.offset()),
                          g.segment<RoverModel::kRootCount>(0));
  if (observer_)
    observer_->model().CalcRoots(x.segment<RoverState::kSize>(observer_->offset()),
                                 g.segment<RoverModel::kRootCount>(RoverModel::kRootCount));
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
  const AgentSample& rs = real_.OnSample(k, t, x);
  if (observer_) {
    const RoverInputs forced = real_.inputs();
    const bool open = options_.observer == ObserverMode::kOpenLoop;
    const int follow = options_.observer_follows_waypoints ? rs.guidance.target_index : -1;
    observer_->OnSample(k, t, x, open ? &forced : nullptr, follow);
  }
  if (monitor_) {
    const MonitorInputs in =
        MakeMonitorInputs(MonitoredSignalsOf(rs, real_.inputs()),
                          MonitoredSignalsOf(observer_->last_sample(), observer_->inputs()));
    auto xm = x.segment(monitor_offset_, monitor_->StateSize());
    monitor_->CalcDerivatives(t, xm, monitor_rate_before_);
    monitor_sample_ = monitor_->Step(k, t, xm, in);
    monitor_inputs_ = in;
    monitor_->CalcDerivatives(t, xm, monitor_jump_);
    monitor_jump_ -= monitor_rate_before_;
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
  if (observer_) observer_->CalcHeldInputJump(jump);
  if (monitor_) jump.segment(monitor_offset_, monitor_->StateSize()) = monitor_jump_;
  return true;
}

void MissionSystem::DeclareColumns() {
  columns_ = SignalColumns(observer_ != nullptr, monitor_ != nullptr);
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
  // Only called for the blocks present: observer_ (monitor_) is non-null for their signals.
  const AgentSample* o = observer_ ? &observer_->last_sample() : nullptr;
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
    default:  // observer and monitor blocks: the same values as for telemetry (monitor_feed.h)
      return ObserverOrMonitorSignalValue(signal, wheel, *o, observer_->inputs(), monitor_sample_,
                                          monitor_inputs_, a.guidance.complete);
  }
  throw std::logic_error("MissionSystem::SignalValue: Signal::kCount is not a signal");
}

std::vector<std::string> MissionSystem::StateNames() const {
  std::vector<std::string> names = RoverState::StateNames("");
  if (observer_) {
    auto o = RoverState::StateNames("observer.");
    names.insert(names.end(), o.begin(), o.end());
  }
  if (monitor_) {
    auto m = monitor_->StateNames();
    for (auto& name : m) names.push_back("monitor." + name);
  }
  return names;
}

std::vector<double> MissionSystem::AbsoluteTolerances(double scale) const {
  const std::vector<double> per = RoverState::AbsoluteTolerances(scale);
  std::vector<double> atol;
  const int rovers = observer_ ? 2 : 1;
  for (int b = 0; b < rovers; ++b) atol.insert(atol.end(), per.begin(), per.end());
  // Monitor filters carry health (~1) and residual-sized signals (~1e-2 rad, m/s).
  if (monitor_) atol.resize(n_, scale);
  return atol;
}

}  // namespace roverhm
