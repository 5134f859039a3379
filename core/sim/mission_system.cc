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
    const int min_target = options_.observer_follows_waypoints ? rs.guidance.target_index : 0;
    observer_->OnSample(k, t, x, open ? &forced : nullptr, min_target);
  }
  if (monitor_) {
    const AgentSample& os = observer_->last_sample();
    MonitorInputs in;
    in.forward_accel_m_s2 = rs.measurement.forward_accel_m_s2;
    in.x_m = rs.measurement.x_m;
    in.y_m = rs.measurement.y_m;
    in.target_x_m = rs.guidance.target.x_m;
    in.target_y_m = rs.guidance.target.y_m;
    in.target_index = rs.guidance.target_index;
    in.heading_rad = rs.measurement.heading_rad;
    in.yaw_rate_rad_s = rs.measurement.yaw_rate_rad_s;
    in.v_left_V = real_.inputs().LeftVoltage_V();
    in.v_right_V = real_.inputs().RightVoltage_V();
    in.heading_residual_rad = WrapAngle(rs.measurement.heading_rad - os.measurement.heading_rad);
    in.velocity_residual_m_s = rs.measurement.speed_m_s - os.measurement.speed_m_s;
    in.heading_command_rad = rs.control.heading_cmd_filtered_rad;
    in.velocity_command_m_s = rs.guidance.speed_ref_m_s;
    in.observer.forward_accel_m_s2 = os.measurement.forward_accel_m_s2;
    in.observer.x_m = os.measurement.x_m;
    in.observer.y_m = os.measurement.y_m;
    in.observer.target_x_m = os.guidance.target.x_m;
    in.observer.target_y_m = os.guidance.target.y_m;
    in.observer.target_index = os.guidance.target_index;
    in.observer.heading_rad = os.measurement.heading_rad;
    in.observer.yaw_rate_rad_s = os.measurement.yaw_rate_rad_s;
    in.observer.v_left_V = observer_->inputs().LeftVoltage_V();
    in.observer.v_right_V = observer_->inputs().RightVoltage_V();
    // Actuator-level residuals (docs/model.md §7a): encoder and current sensor against the
    // observer's own wheel speeds and currents (its ideal measurements), effort per side.
    ActuatorSignals real_act, observer_act;
    for (int w = 0; w < kWheelCount; ++w) {
      real_act.wheel_speed_rad_s[w] = rs.measurement.wheel_speed_rad_s[w];
      real_act.motor_current_A[w] = rs.measurement.motor_current_A[w];
      observer_act.wheel_speed_rad_s[w] = os.measurement.wheel_speed_rad_s[w];
      observer_act.motor_current_A[w] = os.measurement.motor_current_A[w];
    }
    real_act.voltage_V[0] = in.v_left_V;
    real_act.voltage_V[1] = in.v_right_V;
    observer_act.voltage_V[0] = in.observer.v_left_V;
    observer_act.voltage_V[1] = in.observer.v_right_V;
    CalcActuatorResiduals(real_act, observer_act, in.actuator_residual.data(),
                          in.actuator_expected.data());
    const int m = monitor_->StateSize();
    auto xm = x.segment(monitor_offset_, m);
    if (k == 0) {
      monitor_->Reset();
      monitor_->CalcInitialState(in, xm);
    }
    monitor_sample_ = monitor_->OnSample(k, t, xm, in);
    monitor_inputs_ = in;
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

void MissionSystem::DeclareColumns() {
  columns_ = SignalColumns(observer_ != nullptr, monitor_ != nullptr);
  for (const SignalColumn& c : columns_) series_.AddColumn(c.name, c.unit);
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
  const MonitorSample& m = monitor_sample_;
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
    case Signal::kObserverX: return o->truth.x_m;
    case Signal::kObserverY: return o->truth.y_m;
    case Signal::kObserverYaw: return o->truth.heading_rad;
    case Signal::kObserverU: return o->truth.speed_m_s;
    case Signal::kObserverLeftVoltage: return observer_->inputs().LeftVoltage_V();
    case Signal::kObserverRightVoltage: return observer_->inputs().RightVoltage_V();
    case Signal::kObserverTargetIndex: return o->guidance.target_index;
    case Signal::kObserverWheelSpeed: return o->truth.wheel_speed_rad_s[static_cast<size_t>(wheel)];
    case Signal::kObserverMotorCurrent: return o->truth.motor_current_A[static_cast<size_t>(wheel)];
    case Signal::kSignalAccel: return m.signals.forward_accel_m_s2;
    case Signal::kSignalDistanceRate: return m.signals.distance_rate_m_s;
    case Signal::kSignalHeadingRate: return m.signals.heading_rate_rad_s;
    case Signal::kSignalVoltageRate: return m.signals.voltage_rate_V_s;
    case Signal::kHeadingCommand: return monitor_inputs_.heading_command_rad;
    case Signal::kVelocityCommand: return monitor_inputs_.velocity_command_m_s;
    case Signal::kVitalAccel: return m.vitals.forward_accel;
    case Signal::kVitalDistanceRate: return m.vitals.distance_rate;
    case Signal::kVitalHeadingRate: return m.vitals.heading_rate;
    case Signal::kVitalVoltageRate: return m.vitals.voltage_rate;
    case Signal::kProbability: return m.probability;
    case Signal::kHealthRaw: return m.health_raw;
    case Signal::kHealth: return m.health_filtered;
    case Signal::kHeadingResidual: return m.heading.adaptive.residual;
    case Signal::kHeadingThreshold: return m.heading.adaptive.tolerance;
    case Signal::kHeadingThresholdDemand: return m.heading.adaptive.th_d;
    case Signal::kHeadingThresholdLevel: return m.heading.adaptive.th_l;
    case Signal::kHeadingStaticThreshold: return m.heading.static_threshold;
    case Signal::kHeadingAlarm: return flag(m.heading.adaptive.alarm);
    case Signal::kHeadingStaticAlarm: return flag(m.heading.static_alarm);
    case Signal::kVelocityResidual: return m.velocity.adaptive.residual;
    case Signal::kVelocityThreshold: return m.velocity.adaptive.tolerance;
    case Signal::kVelocityThresholdDemand: return m.velocity.adaptive.th_d;
    case Signal::kVelocityThresholdLevel: return m.velocity.adaptive.th_l;
    case Signal::kVelocityStaticThreshold: return m.velocity.static_threshold;
    case Signal::kVelocityAlarm: return flag(m.velocity.adaptive.alarm);
    case Signal::kVelocityStaticAlarm: return flag(m.velocity.static_alarm);
    case Signal::kWheelSpeedResidual: return Actuator(ResidualFamily::kWheelSpeed, wheel).adaptive.residual;
    case Signal::kWheelSpeedThreshold: return Actuator(ResidualFamily::kWheelSpeed, wheel).adaptive.tolerance;
    case Signal::kWheelSpeedAlarm: return flag(Actuator(ResidualFamily::kWheelSpeed, wheel).adaptive.alarm);
    case Signal::kWheelSpeedStaticAlarm: return flag(Actuator(ResidualFamily::kWheelSpeed, wheel).static_alarm);
    case Signal::kMotorCurrentResidual: return Actuator(ResidualFamily::kMotorCurrent, wheel).adaptive.residual;
    case Signal::kMotorCurrentThreshold: return Actuator(ResidualFamily::kMotorCurrent, wheel).adaptive.tolerance;
    case Signal::kMotorCurrentAlarm: return flag(Actuator(ResidualFamily::kMotorCurrent, wheel).adaptive.alarm);
    case Signal::kMotorCurrentStaticAlarm: return flag(Actuator(ResidualFamily::kMotorCurrent, wheel).static_alarm);
    case Signal::kEffortResidualLeft: return Actuator(ResidualFamily::kEffort, 0).adaptive.residual;
    case Signal::kEffortThresholdLeft: return Actuator(ResidualFamily::kEffort, 0).adaptive.tolerance;
    case Signal::kEffortAlarmLeft: return flag(Actuator(ResidualFamily::kEffort, 0).adaptive.alarm);
    case Signal::kEffortStaticAlarmLeft: return flag(Actuator(ResidualFamily::kEffort, 0).static_alarm);
    case Signal::kEffortResidualRight: return Actuator(ResidualFamily::kEffort, 1).adaptive.residual;
    case Signal::kEffortThresholdRight: return Actuator(ResidualFamily::kEffort, 1).adaptive.tolerance;
    case Signal::kEffortAlarmRight: return flag(Actuator(ResidualFamily::kEffort, 1).adaptive.alarm);
    case Signal::kEffortStaticAlarmRight: return flag(Actuator(ResidualFamily::kEffort, 1).static_alarm);
    // Residuals compare against the observer's mission: once either rover has collected its
    // last waypoint (and stops) there is no common reference left, so detection is scored
    // only while both are still under way.
    case Signal::kMonitorActive: return flag(!o->guidance.complete && !a.guidance.complete);
    case Signal::kCount: break;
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
