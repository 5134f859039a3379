// YAML form of HealthMonitorParams (the `monitor:` section of a mission or study file).
//
// Every key is optional (absent = the default in the C++ struct) and documented here; the
// reader is strict: ranges are checked with file:line:col in the message, unknown keys inside
// the sub-mappings are rejected here, unknown keys of `node` itself by the caller's Finish().
//
//   preset: default                    # default | paper: resets every monitor key to the preset
//                                      # (read first); paper = the paper's literal monitor:
//                                      # HPF fed R (Fig. 5), κ = 1, no actuator residuals
//   actuator_residuals: true           # the actuator-level residuals (docs/model.md §7a)
//   vitals:
//     reference: observer              # observer | raw (the paper preset); a change resets the
//                                      # five constants, gaussian_form and heading_rate_source
//                                      # to that reference's values (vitals.h SetReference)
//     sigma_accel: 0.0721              # σ_a > 0 [m/s²]        (raw: 0.4)
//     sigma_heading_rate: 0.1955       # σ_ψ̇ > 0 [rad/s]       (raw: 0.4)
//     sigma_voltage_rate: 0.952        # σ_V̇ > 0 [V/s]         (raw: 0.4)
//     k_distance_rate: 77              # k > 0 [s/m]           (raw: 20)
//     x0_distance_rate_m_s: 0.06       # x0 [m/s]              (raw: 0.1)
//     gaussian_form: normalised        # paper | normalised    (raw: paper)
//     voltage_signal: common-mode      # common-mode | max-abs-side | left | right
//     heading_rate_source: differenced-heading  # gyro | differenced-heading (raw: gyro)
//     accel_smoothing_s: 0.2           # τ ≥ 0 [s] of each discrete signal's smoothing (0 = none)
//     distance_rate_smoothing_s: 0.5
//     heading_rate_smoothing_s: 0.2
//     voltage_rate_smoothing_s: 0.5
//   health:
//     eta: 0.25                        # η in (0, 1]
//     mode: paper                      # paper | monotone
//     filter_natural_frequency_hz: 0.5 # f_n > 0 of the 2nd-order health low-pass
//     filter_damping: 1.0              # ζ > 0
//   heading_threshold:                 # and velocity_, wheel_speed_, motor_current_,
//                                      # effort_threshold: (same keys; defaults in
//                                      # ThresholdParams, adaptive_threshold.h)
//     c: 0.01745                       # th_c ≥ 0, the residual's unit (rad, m/s, rad/s, A, V)
//     kappa: 0.3                       # κ ≥ 0
//     demand_gain: 1                   # g ≥ 0: th_d = g·|HPF(U)| (heading default 0.1)
//     input: command                   # residual | command (HPF input U)
//     unwrap_angle: true               # unwrap the HPF input (heading only by default)
//     hpf: {order: 1, cutoff_hz: 0.5, damping: 0.7071}   # order 1|2, f > 0, ζ > 0
//     lpf: {order: 1, cutoff_hz: 1.0, damping: 0.7071}
//   static_thresholds:
//     heading_rad: 0.0873              # ≥ 0
//     velocity_m_s: 0.05               # ≥ 0
//     wheel_speed_rad_s: 0.5           # ≥ 0
//     motor_current_A: 0.15            # ≥ 0
//     effort_V: 0.8                    # ≥ 0
//   initial_state: steady-state        # steady-state | zero
//   detection:
//     window_s: 10                     # > 0, missed-detection window after onset
//     recovery_epsilon: 0.05           # ≥ 0, health band for recovery
//     prefault_window_s: 2             # > 0
//     recovery_hold_s: 1               # ≥ 0
//   isolation:                         # the fault signature table (fault_isolation.h)
//     window_s: 1                      # > 0, evidence window after the first alarm
//     locked_fraction: 0.5             # (0, 1]: R_ω < −f·ω_obs reads as a stopped wheel
//     step_fraction: 0.5               # (0, 1]: heading step (offset) vs ramp (drift)
#pragma once

#include <string>

#include "core/config/yaml_reader.h"
#include "core/monitor/health_monitor.h"

namespace roverhm {

// Reads the keys above from `node` into p (keys absent keep p's values), then validates p;
// errors are ConfigError with file:line:col and the dotted key.
void ReadHealthMonitorParams(YamlMap& node, HealthMonitorParams& p);

// YAML text of p with every key above, each line prefixed by `indent` spaces (to nest it under
// `monitor:`). Numbers are written in shortest round-trip form, so reading the text back gives
// p exactly.
std::string WriteHealthMonitorParams(const HealthMonitorParams& p, int indent = 0);

}  // namespace roverhm
