// Signals: the one schema of the per-sample signals of a mission — the columns of the
// TimeSeries a MissionSystem records and of timeseries.csv (header "name [unit]").
//
// Every signal is one row of kSignals below: its typed id (Signal), its column name, its SI
// unit ("" = dimensionless, a count or a 0/1 flag), the block it belongs to and a one-line
// meaning. The CSV columns are the rows in table order, with
//   * a per-wheel row expanded into six columns "<name>_<wheel>" (WheelName order:
//     front-left, middle-left, rear-left, front-right, middle-right, rear-right);
//   * the observer block present only when the mission has an observer, the monitor block
//     only when it runs the health monitor.
// Rows that are a component of a rover's continuous state carry its RoverState index, and
// their names are RoverState::StateNames() (with the "observer." prefix for the observer
// block): one spelling for the state layout and the CSV.
//
// Writers and readers use the ids: `series.Column(Signal::kHeadingResidual)` reads "R_psi";
// no column name is spelled anywhere else. Adding a signal is one enumerator with its row
// here (the static_assert below keeps the two in step), and its value in
// MissionSystem::SignalValue (a switch over Signal: the compiler rejects a missing case).
// README.md's "Time series columns" table is SignalTableMarkdown() (a test compares them).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/monitor/residuals.h"
#include "core/plant/rover_state.h"

namespace roverhm {

enum class Signal : int {
  // Rover block (always present): the real rover.
  kTime,
  kX,
  kY,
  kZ,
  kRoll,
  kPitch,
  kYaw,
  kU,
  kV,
  kR,
  kHeadingMeasured,
  kSpeedMeasured,
  kYawRateMeasured,
  kAccelMeasured,
  kXMeasured,
  kYMeasured,
  kHeadingEstimate,
  kSpeedEstimate,
  kLeftVoltage,
  kRightVoltage,
  kHeadingCommandFiltered,
  kTargetIndex,
  kDistanceToTarget,
  kWheelSpeed,    // per wheel
  kMotorCurrent,  // per wheel
  kWheelSpeedMeasured,    // per wheel
  kMotorCurrentMeasured,  // per wheel
  kContactsValid,
  // Observer block: the fault-free observer rover.
  kObserverX,
  kObserverY,
  kObserverYaw,
  kObserverU,
  kObserverLeftVoltage,
  kObserverRightVoltage,
  kObserverTargetIndex,
  kObserverWheelSpeed,    // per wheel
  kObserverMotorCurrent,  // per wheel
  kObserverPeakFriction,
  kObserverRollingResistance,
  // Monitor block: vital inputs, vitals, health, residuals and thresholds.
  kSignalAccel,
  kSignalDistanceRate,
  kSignalHeadingRate,
  kSignalVoltageRate,
  kHeadingCommand,
  kVelocityCommand,
  kMapSlope,
  kMapRoughness,
  kVitalAccel,
  kVitalDistanceRate,
  kVitalHeadingRate,
  kVitalVoltageRate,
  kProbability,
  kHealthRaw,
  kHealth,
  kHeadingResidual,
  kHeadingThreshold,
  kHeadingThresholdDemand,
  kHeadingThresholdLevel,
  kHeadingStaticThreshold,
  kHeadingAlarm,
  kHeadingStaticAlarm,
  kVelocityResidual,
  kVelocityThreshold,
  kVelocityThresholdDemand,
  kVelocityThresholdLevel,
  kVelocityStaticThreshold,
  kVelocityAlarm,
  kVelocityStaticAlarm,
  kWheelSpeedResidual,       // per wheel
  kWheelSpeedThreshold,      // per wheel
  kWheelSpeedAlarm,          // per wheel
  kWheelSpeedStaticAlarm,    // per wheel
  kMotorCurrentResidual,     // per wheel
  kMotorCurrentThreshold,    // per wheel
  kMotorCurrentAlarm,        // per wheel
  kMotorCurrentStaticAlarm,  // per wheel
  kEffortResidualLeft,
  kEffortThresholdLeft,
  kEffortAlarmLeft,
  kEffortStaticAlarmLeft,
  kEffortResidualRight,
  kEffortThresholdRight,
  kEffortAlarmRight,
  kEffortStaticAlarmRight,
  kMonitorActive,
  kCount  // number of signals, not a signal
};
constexpr int kSignalCount = static_cast<int>(Signal::kCount);

enum class SignalBlock : int { kRover, kObserver, kMonitor };
const char* ToString(SignalBlock block);  // "rover" | "observer" | "monitor"

struct SignalSpec {
  Signal id;
  const char* name;   // column name; per-wheel rows: the prefix of "<name>_<wheel>"
  const char* unit;   // SI unit, "" for dimensionless values, counts and 0/1 flags
  SignalBlock block;
  bool per_wheel;
  int state_index;    // RoverState index of the (first) component, −1 if not a state
  const char* meaning;
};

namespace signal_schema {
constexpr SignalBlock kRover = SignalBlock::kRover;
constexpr SignalBlock kObserver = SignalBlock::kObserver;
constexpr SignalBlock kMonitor = SignalBlock::kMonitor;
constexpr bool kScalar = false, kPerWheel = true;
constexpr int kNoState = -1;
}  // namespace signal_schema

// The schema, in CSV column order.
inline constexpr std::array<SignalSpec, kSignalCount> kSignals = [] {
  using namespace signal_schema;
  using S = Signal;
  using RS = RoverState;
  return std::array<SignalSpec, kSignalCount>{{
      {S::kTime, "t", "s", kRover, kScalar, kNoState, "sample time t_k = k·T_s"},
      {S::kX, "x", "m", kRover, kScalar, RS::kX, "true position north (NED) of the centre of mass"},
      {S::kY, "y", "m", kRover, kScalar, RS::kY, "true position east (NED)"},
      {S::kZ, "z", "m", kRover, kScalar, RS::kZ, "true position down (NED)"},
      {S::kRoll, "roll", "rad", kRover, kScalar, RS::kRoll, "roll angle φ"},
      {S::kPitch, "pitch", "rad", kRover, kScalar, RS::kPitch, "pitch angle θ"},
      {S::kYaw, "yaw", "rad", kRover, kScalar, RS::kYaw, "true heading ψ, wrapped to (−π, π]"},
      {S::kU, "u", "m/s", kRover, kScalar, RS::kU, "body forward velocity"},
      {S::kV, "v", "m/s", kRover, kScalar, RS::kV, "body lateral velocity"},
      {S::kR, "r", "rad/s", kRover, kScalar, RS::kR, "body yaw rate"},
      {S::kHeadingMeasured, "heading_meas", "rad", kRover, kScalar, kNoState,
       "measured heading ψ_m (noise and sensor faults)"},
      {S::kSpeedMeasured, "speed_meas", "m/s", kRover, kScalar, kNoState, "measured forward speed"},
      {S::kYawRateMeasured, "yaw_rate_meas", "rad/s", kRover, kScalar, kNoState,
       "measured yaw rate (gyro)"},
      {S::kAccelMeasured, "accel_meas", "m/s^2", kRover, kScalar, kNoState,
       "measured forward acceleration a_x (gravity-compensated)"},
      {S::kXMeasured, "x_meas", "m", kRover, kScalar, kNoState, "measured position north"},
      {S::kYMeasured, "y_meas", "m", kRover, kScalar, kNoState, "measured position east"},
      {S::kHeadingEstimate, "heading_est", "rad", kRover, kScalar, kNoState,
       "navigation heading estimate ψ̂ the controllers read (= heading_meas when raw)"},
      {S::kSpeedEstimate, "speed_est", "m/s", kRover, kScalar, kNoState,
       "navigation speed estimate v̂ the controllers read (= speed_meas when raw)"},
      {S::kLeftVoltage, "v_left", "V", kRover, kScalar, kNoState,
       "left drive voltage, held over the sample interval"},
      {S::kRightVoltage, "v_right", "V", kRover, kScalar, kNoState,
       "right drive voltage, held over the sample interval"},
      {S::kHeadingCommandFiltered, "heading_cmd", "rad", kRover, kScalar, kNoState,
       "filtered heading command ψ_f of the controller"},
      {S::kTargetIndex, "target_index", "", kRover, kScalar, kNoState,
       "index of the active waypoint (= count collected)"},
      {S::kDistanceToTarget, "distance_to_target", "m", kRover, kScalar, kNoState,
       "distance from the measured position to the active waypoint"},
      {S::kWheelSpeed, "omega", "rad/s", kRover, kPerWheel, RS::kWheelSpeedBegin,
       "wheel speed relative to the body (0 for a locked wheel)"},
      {S::kMotorCurrent, "current", "A", kRover, kPerWheel, RS::kMotorCurrentBegin,
       "motor current, positive driving forward"},
      {S::kWheelSpeedMeasured, "omega_meas", "rad/s", kRover, kPerWheel, kNoState,
       "wheel-encoder speed (measured)"},
      {S::kMotorCurrentMeasured, "current_meas", "A", kRover, kPerWheel, kNoState,
       "motor current (measured, one current sensor per motor)"},
      {S::kContactsValid, "contacts_valid", "", kRover, kScalar, kNoState,
       "1 while every wheel has valid terrain data"},
      {S::kObserverX, "observer.x", "m", kObserver, kScalar, RS::kX, "observer position north"},
      {S::kObserverY, "observer.y", "m", kObserver, kScalar, RS::kY, "observer position east"},
      {S::kObserverYaw, "observer.yaw", "rad", kObserver, kScalar, RS::kYaw,
       "observer heading ψ_obs, wrapped to (−π, π]"},
      {S::kObserverU, "observer.u", "m/s", kObserver, kScalar, RS::kU,
       "observer body forward velocity"},
      {S::kObserverLeftVoltage, "observer.v_left", "V", kObserver, kScalar, kNoState,
       "observer left drive voltage"},
      {S::kObserverRightVoltage, "observer.v_right", "V", kObserver, kScalar, kNoState,
       "observer right drive voltage"},
      {S::kObserverTargetIndex, "observer.target_index", "", kObserver, kScalar, kNoState,
       "observer's active waypoint"},
      {S::kObserverWheelSpeed, "observer.omega", "rad/s", kObserver, kPerWheel, RS::kWheelSpeedBegin,
       "observer wheel speed ω_obs (the expected encoder reading)"},
      {S::kObserverMotorCurrent, "observer.current", "A", kObserver, kPerWheel, RS::kMotorCurrentBegin,
       "observer motor current i_obs (the expected current)"},
      {S::kObserverPeakFriction, "observer.peak_friction", "", kObserver, kScalar, kNoState,
       "peak wheel-soil friction μ̂_max the observer runs on until the next sample: its online estimate "
       "(observer.soil.estimate) or its fixed soil"},
      {S::kObserverRollingResistance, "observer.rolling_resistance", "", kObserver, kScalar, kNoState,
       "rolling-resistance coefficient Ĉ_rr the observer runs on (its online estimate or its fixed value)"},
      {S::kSignalAccel, "signal_accel", "m/s^2", kMonitor, kScalar, kNoState,
       "vital input a_x (smoothed)"},
      {S::kSignalDistanceRate, "signal_distance_rate", "m/s", kMonitor, kScalar, kNoState,
       "vital input ḋ_t, rate of the distance to the target"},
      {S::kSignalHeadingRate, "signal_heading_rate", "rad/s", kMonitor, kScalar, kNoState,
       "vital input ψ̇"},
      {S::kSignalVoltageRate, "signal_voltage_rate", "V/s", kMonitor, kScalar, kNoState,
       "vital input V̇_c, rate of the commanded voltage"},
      {S::kHeadingCommand, "heading_command", "rad", kMonitor, kScalar, kNoState,
       "U_ψ, high-pass input of the heading threshold (command input)"},
      {S::kVelocityCommand, "velocity_command", "m/s", kMonitor, kScalar, kNoState,
       "U_V, high-pass input of the velocity threshold (command input)"},
      {S::kMapSlope, "map_slope", "", kMonitor, kScalar, kNoState,
       "S, slope of the observer's map under the rover (terrain factor of the thresholds)"},
      {S::kMapRoughness, "map_roughness", "m", kMonitor, kScalar, kNoState,
       "Q, roughness of the observer's map under the rover (terrain factor of the thresholds)"},
      {S::kVitalAccel, "vital_accel", "", kMonitor, kScalar, kNoState, "vital of a_x, in [0, 1]"},
      {S::kVitalDistanceRate, "vital_distance_rate", "", kMonitor, kScalar, kNoState,
       "vital of ḋ_t, in [0, 1]"},
      {S::kVitalHeadingRate, "vital_heading_rate", "", kMonitor, kScalar, kNoState,
       "vital of ψ̇, in [0, 1]"},
      {S::kVitalVoltageRate, "vital_voltage_rate", "", kMonitor, kScalar, kNoState,
       "vital of V̇_c, in [0, 1]"},
      {S::kProbability, "P", "", kMonitor, kScalar, kNoState, "probability P from the vitals"},
      {S::kHealthRaw, "H_raw", "", kMonitor, kScalar, kNoState, "entropy-based health H_raw"},
      {S::kHealth, "H", "", kMonitor, kScalar, kNoState, "filtered health H_f"},
      {S::kHeadingResidual, "R_psi", "rad", kMonitor, kScalar, kNoState,
       "heading residual R_ψ = wrap(ψ_m − ψ_obs)"},
      {S::kHeadingThreshold, "threshold_psi", "rad", kMonitor, kScalar, kNoState,
       "adaptive heading threshold ΔR_tol"},
      {S::kHeadingThresholdDemand, "th_d_psi", "rad", kMonitor, kScalar, kNoState,
       "th_d = |HPF(U_ψ)| term of the heading threshold"},
      {S::kHeadingThresholdLevel, "th_l_psi", "rad", kMonitor, kScalar, kNoState,
       "th_l = κ·H·|R_ψ| term of the heading threshold"},
      {S::kHeadingStaticThreshold, "static_threshold_psi", "rad", kMonitor, kScalar, kNoState,
       "static heading threshold"},
      {S::kHeadingAlarm, "alarm_psi", "", kMonitor, kScalar, kNoState,
       "1 when the detector alarms (monitor.detector; adaptive: |R_ψ| > threshold_psi)"},
      {S::kHeadingStaticAlarm, "static_alarm_psi", "", kMonitor, kScalar, kNoState,
       "1 when |R_ψ| > static_threshold_psi"},
      {S::kVelocityResidual, "R_V", "m/s", kMonitor, kScalar, kNoState,
       "velocity residual R_V = V_m − V_obs"},
      {S::kVelocityThreshold, "threshold_V", "m/s", kMonitor, kScalar, kNoState,
       "adaptive velocity threshold ΔR_tol"},
      {S::kVelocityThresholdDemand, "th_d_V", "m/s", kMonitor, kScalar, kNoState,
       "th_d = |HPF(U_V)| term of the velocity threshold"},
      {S::kVelocityThresholdLevel, "th_l_V", "m/s", kMonitor, kScalar, kNoState,
       "th_l = κ·H·|R_V| term of the velocity threshold"},
      {S::kVelocityStaticThreshold, "static_threshold_V", "m/s", kMonitor, kScalar, kNoState,
       "static velocity threshold"},
      {S::kVelocityAlarm, "alarm_V", "", kMonitor, kScalar, kNoState,
       "1 when the detector alarms (adaptive: |R_V| > threshold_V)"},
      {S::kVelocityStaticAlarm, "static_alarm_V", "", kMonitor, kScalar, kNoState,
       "1 when |R_V| > static_threshold_V"},
      {S::kWheelSpeedResidual, "R_omega", "rad/s", kMonitor, kPerWheel, kNoState,
       "wheel-speed residual ω_meas − ω_obs (0 when monitor.actuator_residuals is off)"},
      {S::kWheelSpeedThreshold, "threshold_omega", "rad/s", kMonitor, kPerWheel, kNoState,
       "adaptive threshold of R_omega"},
      {S::kWheelSpeedAlarm, "alarm_omega", "", kMonitor, kPerWheel, kNoState,
       "1 when the detector alarms (adaptive: |R_omega| > threshold_omega)"},
      {S::kWheelSpeedStaticAlarm, "static_alarm_omega", "", kMonitor, kPerWheel, kNoState,
       "1 when |R_omega| > the static wheel-speed level"},
      {S::kMotorCurrentResidual, "R_current", "A", kMonitor, kPerWheel, kNoState,
       "motor-current residual i_meas − i_obs"},
      {S::kMotorCurrentThreshold, "threshold_current", "A", kMonitor, kPerWheel, kNoState,
       "adaptive threshold of R_current"},
      {S::kMotorCurrentAlarm, "alarm_current", "", kMonitor, kPerWheel, kNoState,
       "1 when the detector alarms (adaptive: |R_current| > threshold_current)"},
      {S::kMotorCurrentStaticAlarm, "static_alarm_current", "", kMonitor, kPerWheel, kNoState,
       "1 when |R_current| > the static motor-current level"},
      {S::kEffortResidualLeft, "R_effort_left", "V", kMonitor, kScalar, kNoState,
       "control-effort residual v_left − observer.v_left"},
      {S::kEffortThresholdLeft, "threshold_effort_left", "V", kMonitor, kScalar, kNoState,
       "adaptive threshold of R_effort_left"},
      {S::kEffortAlarmLeft, "alarm_effort_left", "", kMonitor, kScalar, kNoState,
       "1 when the detector alarms (adaptive: |R_effort_left| > threshold_effort_left)"},
      {S::kEffortStaticAlarmLeft, "static_alarm_effort_left", "", kMonitor, kScalar, kNoState,
       "1 when |R_effort_left| > the static effort level"},
      {S::kEffortResidualRight, "R_effort_right", "V", kMonitor, kScalar, kNoState,
       "control-effort residual v_right − observer.v_right"},
      {S::kEffortThresholdRight, "threshold_effort_right", "V", kMonitor, kScalar, kNoState,
       "adaptive threshold of R_effort_right"},
      {S::kEffortAlarmRight, "alarm_effort_right", "", kMonitor, kScalar, kNoState,
       "1 when the detector alarms (adaptive: |R_effort_right| > threshold_effort_right)"},
      {S::kEffortStaticAlarmRight, "static_alarm_effort_right", "", kMonitor, kScalar, kNoState,
       "1 when |R_effort_right| > the static effort level"},
      {S::kMonitorActive, "monitor_active", "", kMonitor, kScalar, kNoState,
       "1 while both rovers are on their missions: detection is scored there only"},
  }};
}();

namespace signal_schema {
constexpr bool RowsFollowTheEnum() {
  for (int i = 0; i < kSignalCount; ++i)
    if (static_cast<int>(kSignals[static_cast<std::size_t>(i)].id) != i) return false;
  return true;
}
}  // namespace signal_schema
static_assert(signal_schema::RowsFollowTheEnum(),
              "kSignals: one row per Signal enumerator, in enumerator order");

constexpr const SignalSpec& Spec(Signal s) { return kSignals[static_cast<std::size_t>(s)]; }

// Column name of a scalar signal ("R_psi"); throws std::logic_error for a per-wheel one.
std::string ColumnName(Signal s);
// Column name of a per-wheel signal ("omega_front-left"); throws std::logic_error for a
// scalar one, std::out_of_range for a wheel index outside 0..5.
std::string ColumnName(Signal s, int wheel_index);
inline std::string ColumnName(Signal s, Wheel w) { return ColumnName(s, Index(w)); }

// The columns of residual channel c (core/monitor/residuals.h): residual, adaptive threshold,
// adaptive alarm, static alarm, and the wheel of per-wheel signals (−1 otherwise).
struct ResidualSignals {
  Signal residual, threshold, alarm, static_alarm;
  int wheel = -1;
};
// Throws std::out_of_range for c outside 0..kResidualChannelCount−1.
ResidualSignals ResidualSignalsOf(int channel);

// One column of the layout: signal, wheel (−1 for scalar signals), name and unit.
struct SignalColumn {
  Signal signal;
  int wheel;
  std::string name;
  std::string unit;
};
// The columns, in CSV order, of a series with the rover block and the optional blocks.
std::vector<SignalColumn> SignalColumns(bool observer, bool monitor);

// The README "Time series columns" table: | column | unit | block | meaning |, one line per
// schema row (per-wheel rows as "<name>_<wheel>").
std::string SignalTableMarkdown();

}  // namespace roverhm
