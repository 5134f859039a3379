// RunTrace: the per-sample signals of one monitored run that calibration and threshold tuning
// need, so that fits and candidate thresholds are evaluated by replay (core/monitor/
// monitor_replay.h) instead of by re-simulating. Everything the monitor computes downstream of
// these columns (vitals, P, H, thresholds, CUSUM, alarms) depends only on them and on the monitor
// parameters: the thresholds never feed back into the plant before an alarm, and the vital
// signals are the differentiator's output, which no calibrated parameter changes.
//
// Columns (one entry per sample, all of length n ≥ 1), with the signal (core/sim/signals.h)
// each is read from by RunTraceFromSeries:
//   t_s                 sample times t_k = t_0 + k·T [s]                          kTime
//   active              1 where the monitor is active (the observer is still on   kMonitorActive
//                       its mission), 0 elsewhere; detection is scored on active samples only
//   accel               a_x   [m/s²]  vital input signals (VitalInputs,           kSignalAccel
//   distance_rate       ḋ_t   [m/s]   after smoothing)                            kSignalDistanceRate
//   heading_rate        ψ̇     [rad/s]                                             kSignalHeadingRate
//   voltage_rate        V̇_c   [V/s]                                               kSignalVoltageRate
//   residual[c]         R of residual channel c (core/monitor/residuals.h order:   R_psi, R_V,
//                       heading, velocity, wheel_speed ×6, motor_current ×6,      R_omega_*, ...
//                       effort ×2), in the family's unit
//   command[c]          the HPF command U of channel c (ThresholdInput::kCommand): heading_command,
//                       heading and speed commands, the observer's wheel speed,   velocity_command,
//                       current and side voltage                                  observer.*
//   map_slope           S [1]   the observer's map under the rover                 kMapSlope
//   map_roughness_m     Q [m]   (core/monitor/map_features.h)                      kMapRoughness
// Scalars: onset_s, the first fault onset [s] (NaN: fault-free run); sample_period_s, T [s].
// A trace of the paper's channels only (actuator residuals off) has empty residual[c] and
// command[c] for c ≥ kPaperChannelCount; ChannelCount() says how many it holds.
//
// Nominal samples of a run are its active samples with t_k < onset_s (all active samples of a
// fault-free run): the population the vital σ and the threshold constants are calibrated on.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/monitor/detection_metrics.h"
#include "core/monitor/health_monitor.h"
#include "core/monitor/monitor_replay.h"
#include "core/monitor/vitals.h"
#include "core/sim/time_series.h"

namespace roverhm {

struct RunTrace {
  double onset_s = std::numeric_limits<double>::quiet_NaN();
  double sample_period_s = 0.02;
  std::vector<double> t_s;
  std::vector<std::uint8_t> active;
  std::vector<double> accel, distance_rate, heading_rate, voltage_rate;
  std::array<std::vector<double>, kResidualChannelCount> residual, command;
  std::vector<double> map_slope, map_roughness_m;

  long size() const { return static_cast<long>(t_s.size()); }
  // Channels held: kResidualChannelCount, or kPaperChannelCount when the actuator columns are empty.
  int ChannelCount() const { return residual[kPaperChannelCount].empty() ? kPaperChannelCount : kResidualChannelCount; }
  // The replay's view of channel c with the health H_f (dim size()).
  ChannelSeries Channel(int c, const std::vector<double>& health) const {
    return {residual[c], command[c], health, map_slope, map_roughness_m};
  }
  bool fault_free() const { return std::isnan(onset_s); }
  bool Nominal(long k) const { return active[k] != 0 && IsBeforeOnset(t_s[k], onset_s); }
  VitalInputs SignalsAt(long k) const {
    return {accel[k], distance_rate[k], heading_rate[k], voltage_rate[k]};
  }
  // Appends sample k of a monitored run: the monitor's inputs (all channels, map features) and
  // its vital signals at that sample.
  void Append(double t_s, bool active, const MonitorInputs& in, const VitalInputs& signals);

  // Throws std::invalid_argument naming `name` and the offending column/sample: n ≥ 1, equal
  // lengths (the actuator channels all present or all empty), sample_period_s finite > 0,
  // t_k = t_0 + k·T within 1e-6·T, finite values, onset_s NaN or finite.
  void Validate(const std::string& name = "trace") const;
};

// The vital input signals that calibration fits (VitalInputs fields).
enum class VitalChannel { kAccel, kDistanceRate, kHeadingRate, kVoltageRate };
// "accel" | "distance_rate" | "heading_rate" | "voltage_rate"
const char* ToString(VitalChannel c);

// Which samples of each run to take.
enum class SampleSelection {
  kNominal,     // active, before onset (every active sample of a fault-free run)
  kAfterOnset,  // active, at or after onset (none for a fault-free run)
};

// One vector per run (possibly empty) of the selected samples of `channel`.
std::vector<std::vector<double>> CollectSignal(const std::vector<RunTrace>& runs,
                                               VitalChannel channel, SampleSelection selection);

// The trace of a monitored run from its time series (the columns named above); onset_s NaN for
// a fault-free run. Throws std::invalid_argument naming a missing column, or as Validate.
RunTrace RunTraceFromSeries(const TimeSeries& series, double onset_s, double sample_period_s);

// Filtered health H_f,k of a run replayed from its vital signals with the monitor's vitals,
// health and initial_state (HealthReplay): recalibrated σ, k, x0 change it. (dim run.size())
std::vector<double> ReplayTraceHealth(const RunTrace& run, const HealthMonitorParams& monitor);

}  // namespace roverhm
