// Fault isolation (docs/model.md §7a): which fault, and where, from the pattern of alarming
// residuals — the paper's stated future work ("help observers diagnose specific faults").
//
// Evidence. t_a is the first adaptive alarm of any residual channel at an active sample
// (none: the run is isolated as "none"). Over the window [t_a, t_a + window_s] each channel c
// contributes whether it alarmed and the sample where its normalised residual
// z_c = R_c / ΔR_tol,c is largest in magnitude (its signed peak; R_c there, and the observer's
// value U_c of the quantity there).
//
// Signature table (first matching row wins; wheel channels use the structured per-wheel
// residuals of residuals.h, in which a fault on wheel w is largest on w):
//
//   evidence in the window                                       fault              location
//   a wheel_speed alarm whose peak R_ω,w < −locked_fraction·|U_ω,w|  motor-failure      wheel w
//     (the wheel stopped: R ≈ −ω_obs); w = the most negative z_ω on the alarming side
//   a motor_current alarm with peak R_i,w > 0 (more current than      motor-degradation  wheel w
//     expected), w = the largest z_i; z_ω,w > −0.5 (the weakened wheel
//     is dragged along, not braked)
//   the same with z_ω,w ≤ −0.5 (the wheel is braked: more current AND  friction           wheel w
//     less speed), or a wheel_speed alarm with R_ω,w < 0 short of the
//     locked level
//   a heading alarm, no wheel alarm; the step of R_ψ into its first   gyro-offset        —
//     alarm sample |R_ψ,k − mean(R_ψ,k−5…k−1)| ≥ step_fraction·|R_ψ,k|
//   the same without the step (a ramp)                               gyro-drift         —
//   an effort alarm only (no wheel, no heading alarm)                motor-degradation|friction  side
//   a velocity alarm only                                            motor-degradation|friction  —
//
// The last two rows are ambiguity groups: extra effort or lost speed on a side without a
// wheel-level signature cannot tell a weakened motor from a dragging wheel. `time_s` is the
// first alarm time of the residual that decided the row.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config/field_table.h"
#include "core/monitor/detection_metrics.h"
#include "core/monitor/residuals.h"

namespace roverhm {

// The signature table's parameters (the `scoring.isolation` section of a run configuration).
// Ranges: IsolationFields().
struct IsolationParams {
  double window_s = 1.0;         // evidence window after the first alarm [s]
  double locked_fraction = 0.5;  // f: R_ω < −f·|ω_obs| reads as a stopped wheel
  double step_fraction = 0.5;    // a heading step vs a ramp
  // Throws std::invalid_argument naming "<name>.<field>" and its value.
  void Validate(const std::string& name = "isolation") const;
  bool operator==(const IsolationParams& o) const {
    return window_s == o.window_s && locked_fraction == o.locked_fraction &&
           step_fraction == o.step_fraction;
  }
};

// The YAML keys of IsolationParams.
const FieldTable<IsolationParams>& IsolationFields();

// Per-sample traces of one run: t ascending, every vector of the same length n.
struct IsolationTraces {
  std::vector<double> t_s;
  std::vector<std::uint8_t> active;  // 1 where the monitor is active
  std::array<std::vector<double>, kResidualChannelCount> residual, threshold, expected;
  std::array<std::vector<std::uint8_t>, kResidualChannelCount> alarm;  // adaptive alarms
};

struct IsolationResult {
  std::string fault = "none";  // a --fault name, an ambiguity group "a|b", or "none"
  int wheel = -1;              // wheel index 0..5, −1 where it does not apply
  int side = -1;               // 0 left, 1 right, −1 where it does not apply
  double time_s = NAN;         // first alarm of the deciding residual (NaN for "none")
};

// Throws std::invalid_argument when the vectors' lengths differ.
IsolationResult IsolateFault(const IsolationTraces& traces, const IsolationParams& p);

// How an isolation answer compares with the injected fault (fault_type a --fault name, wheel its
// wheel index or −1 for sensor faults and fault-free runs). `alarms`: the run's adaptive alarms
// of any channel — the alarms IsolateFault reads — under the scoring rule
// (detection_metrics.h): a run that false-alarmed (an alarm before the onset; a fault-free run:
// any alarm) has its answer decided by that false alarm and is scored wrong on every count,
// whatever the answer says.
struct IsolationScore {
  bool fault = false;  // same class (an ambiguity group matches each of its members)
  bool wheel = false;  // and the same wheel (wheel faults; true for the others when fault is)
  bool side = false;   // and the same side: the wheel's, or a side-level answer's
};
IsolationScore ScoreIsolation(const IsolationResult& isolated, const std::string& fault_type, int wheel,
                              const AlarmOutcome& alarms);

}  // namespace roverhm
