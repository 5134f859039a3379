// MonitorFeed: what the health monitor reads at one sample, and what a monitored series
// records of the observer and the monitor — one definition for the simulated mission
// (MissionSystem: the real rover is a RoverAgent) and for recorded telemetry
// (TelemetrySystem: the real rover is a row of a log).
//
// The monitor compares the real rover with the fault-free observer (docs/model.md §7a):
//     R_ψ = wrap(ψ_m − ψ_obs),  R_V = V_m − V_obs,
//     R_ω,w = ω_meas,w − ω_obs,w,  R_i,w = i_meas,w − i_obs,w,  R_e,s = v_s − v_obs,s,
// its vitals read the real rover's measured signals, with the observer's as the fault-free
// expectation, and its command-input thresholds high-pass the real rover's heading and speed
// commands. Everything it needs of either rover is a MonitoredSignals.
#pragma once

#include "core/monitor/health_monitor.h"
#include "core/sensors/sensor_model.h"
#include "core/sim/rover_agent.h"
#include "core/sim/signals.h"

namespace roverhm {

// The signals of one rover at one sample that the monitor reads (SI units).
struct MonitoredSignals {
  Measurement measurement;           // heading, rates, a_x, position, wheel speeds, currents
  double v_left_V = 0.0, v_right_V = 0.0;  // held drive voltages of the left/right side
  int target_index = 0;              // active waypoint (= count collected)
  Waypoint target;                   // active waypoint (last one when complete)
  bool complete = false;             // every waypoint collected
  double heading_command_rad = 0.0;  // filtered heading command ψ_f
  double velocity_command_m_s = 0.0; // speed reference of the guidance
};

// A RoverAgent's sample and held voltages as MonitoredSignals.
MonitoredSignals MonitoredSignalsOf(const AgentSample& sample, const RoverInputs& inputs);

// The monitor's inputs from the real rover's and the observer's signals at the same sample:
// residuals (real − observer), the real rover's vital inputs and commands, the observer's raw
// sample, and the actuator residuals (CalcActuatorResiduals).
MonitorInputs MakeMonitorInputs(const MonitoredSignals& real, const MonitoredSignals& observer);

// Value of an observer-block or monitor-block signal (core/sim/signals.h) at a sample:
// `observer` is the observer's sample with its held voltages `observer_inputs` and the soil it
// runs on over the next interval `observer_soil`, `m` the
// monitor's sample computed from `in`, `real_complete` whether the real rover has collected
// its last waypoint. Throws std::logic_error for a rover-block signal.
double ObserverOrMonitorSignalValue(Signal signal, int wheel, const AgentSample& observer,
                                    const RoverInputs& observer_inputs, const SoilContact& observer_soil,
                                    const MonitorSample& m,
                                    const MonitorInputs& in, bool real_complete);

}  // namespace roverhm
