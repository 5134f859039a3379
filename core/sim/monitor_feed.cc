#include "core/sim/monitor_feed.h"

#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

MonitoredSignals MonitoredSignalsOf(const AgentSample& s, const RoverInputs& inputs) {
  MonitoredSignals m;
  m.measurement = s.measurement;
  m.v_left_V = inputs.LeftVoltage_V();
  m.v_right_V = inputs.RightVoltage_V();
  m.target_index = s.guidance.target_index;
  m.target = s.guidance.target;
  m.complete = s.guidance.complete;
  m.heading_command_rad = s.control.heading_cmd_filtered_rad;
  m.velocity_command_m_s = s.guidance.speed_ref_m_s;
  return m;
}

MonitorInputs MakeMonitorInputs(const MonitoredSignals& rs, const MonitoredSignals& os) {
  MonitorInputs in;
  in.forward_accel_m_s2 = rs.measurement.forward_accel_m_s2;
  in.x_m = rs.measurement.x_m;
  in.y_m = rs.measurement.y_m;
  in.target_x_m = rs.target.x_m;
  in.target_y_m = rs.target.y_m;
  in.target_index = rs.target_index;
  in.heading_rad = rs.measurement.heading_rad;
  in.yaw_rate_rad_s = rs.measurement.yaw_rate_rad_s;
  in.v_left_V = rs.v_left_V;
  in.v_right_V = rs.v_right_V;
  in.heading_residual_rad = WrapAngle(rs.measurement.heading_rad - os.measurement.heading_rad);
  in.velocity_residual_m_s = rs.measurement.speed_m_s - os.measurement.speed_m_s;
  in.heading_command_rad = rs.heading_command_rad;
  in.velocity_command_m_s = rs.velocity_command_m_s;
  in.observer.forward_accel_m_s2 = os.measurement.forward_accel_m_s2;
  in.observer.x_m = os.measurement.x_m;
  in.observer.y_m = os.measurement.y_m;
  in.observer.target_x_m = os.target.x_m;
  in.observer.target_y_m = os.target.y_m;
  in.observer.target_index = os.target_index;
  in.observer.heading_rad = os.measurement.heading_rad;
  in.observer.yaw_rate_rad_s = os.measurement.yaw_rate_rad_s;
  in.observer.v_left_V = os.v_left_V;
  in.observer.v_right_V = os.v_right_V;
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
  return in;
}

double ObserverOrMonitorSignalValue(Signal signal, int wheel, const AgentSample& o,
                                    const RoverInputs& observer_inputs, const SoilContact& observer_soil,
                                    const MonitorSample& m,
                                    const MonitorInputs& in, bool real_complete) {
  auto flag = [](bool b) { return b ? 1.0 : 0.0; };
  auto actuator = [&](ResidualFamily f, int index) -> const ResidualSample& {
    return m.channel(ChannelIndex(f, index));
  };
  const size_t w = static_cast<size_t>(wheel);
  switch (signal) {
    case Signal::kObserverX: return o.truth.x_m;
    case Signal::kObserverY: return o.truth.y_m;
    case Signal::kObserverYaw: return o.truth.heading_rad;
    case Signal::kObserverU: return o.truth.speed_m_s;
    case Signal::kObserverLeftVoltage: return observer_inputs.LeftVoltage_V();
    case Signal::kObserverRightVoltage: return observer_inputs.RightVoltage_V();
    case Signal::kObserverTargetIndex: return o.guidance.target_index;
    case Signal::kObserverWheelSpeed: return o.truth.wheel_speed_rad_s[w];
    case Signal::kObserverMotorCurrent: return o.truth.motor_current_A[w];
    case Signal::kObserverPeakFriction: return observer_soil.peak_friction_coefficient;
    case Signal::kObserverRollingResistance: return observer_soil.rolling_resistance_coefficient;
    case Signal::kSignalAccel: return m.signals.forward_accel_m_s2;
    case Signal::kSignalDistanceRate: return m.signals.distance_rate_m_s;
    case Signal::kSignalHeadingRate: return m.signals.heading_rate_rad_s;
    case Signal::kSignalVoltageRate: return m.signals.voltage_rate_V_s;
    case Signal::kHeadingCommand: return in.heading_command_rad;
    case Signal::kVelocityCommand: return in.velocity_command_m_s;
    case Signal::kMapSlope: return in.map.slope;
    case Signal::kMapRoughness: return in.map.roughness_m;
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
    case Signal::kHeadingAlarm: return flag(m.heading.alarm);
    case Signal::kHeadingStaticAlarm: return flag(m.heading.static_alarm);
    case Signal::kVelocityResidual: return m.velocity.adaptive.residual;
    case Signal::kVelocityThreshold: return m.velocity.adaptive.tolerance;
    case Signal::kVelocityThresholdDemand: return m.velocity.adaptive.th_d;
    case Signal::kVelocityThresholdLevel: return m.velocity.adaptive.th_l;
    case Signal::kVelocityStaticThreshold: return m.velocity.static_threshold;
    case Signal::kVelocityAlarm: return flag(m.velocity.alarm);
    case Signal::kVelocityStaticAlarm: return flag(m.velocity.static_alarm);
    case Signal::kWheelSpeedResidual: return actuator(ResidualFamily::kWheelSpeed, wheel).adaptive.residual;
    case Signal::kWheelSpeedThreshold: return actuator(ResidualFamily::kWheelSpeed, wheel).adaptive.tolerance;
    case Signal::kWheelSpeedAlarm: return flag(actuator(ResidualFamily::kWheelSpeed, wheel).alarm);
    case Signal::kWheelSpeedStaticAlarm: return flag(actuator(ResidualFamily::kWheelSpeed, wheel).static_alarm);
    case Signal::kMotorCurrentResidual: return actuator(ResidualFamily::kMotorCurrent, wheel).adaptive.residual;
    case Signal::kMotorCurrentThreshold: return actuator(ResidualFamily::kMotorCurrent, wheel).adaptive.tolerance;
    case Signal::kMotorCurrentAlarm: return flag(actuator(ResidualFamily::kMotorCurrent, wheel).alarm);
    case Signal::kMotorCurrentStaticAlarm: return flag(actuator(ResidualFamily::kMotorCurrent, wheel).static_alarm);
    case Signal::kEffortResidualLeft: return actuator(ResidualFamily::kEffort, 0).adaptive.residual;
    case Signal::kEffortThresholdLeft: return actuator(ResidualFamily::kEffort, 0).adaptive.tolerance;
    case Signal::kEffortAlarmLeft: return flag(actuator(ResidualFamily::kEffort, 0).alarm);
    case Signal::kEffortStaticAlarmLeft: return flag(actuator(ResidualFamily::kEffort, 0).static_alarm);
    case Signal::kEffortResidualRight: return actuator(ResidualFamily::kEffort, 1).adaptive.residual;
    case Signal::kEffortThresholdRight: return actuator(ResidualFamily::kEffort, 1).adaptive.tolerance;
    case Signal::kEffortAlarmRight: return flag(actuator(ResidualFamily::kEffort, 1).alarm);
    case Signal::kEffortStaticAlarmRight: return flag(actuator(ResidualFamily::kEffort, 1).static_alarm);
    // Residuals compare against the observer's mission: once either rover has collected its
    // last waypoint (and stops) there is no common reference left, so detection is scored
    // only while both are still under way.
    case Signal::kMonitorActive: return flag(!o.guidance.complete && !real_complete);
    default: break;
  }
  throw std::logic_error(std::string("ObserverOrMonitorSignalValue: ") + Spec(signal).name +
                         " is not an observer- or monitor-block signal");
}

}  // namespace roverhm
