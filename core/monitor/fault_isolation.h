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
// wheel-level signature cannot tell a weakened motor from a dragging wheel. A row's answer
// carries `time_s`, the first alarm of the residual that decided it, and its strength
// s = |z| at the deciding channel's signed peak (row 1: z_ω,w; row 2: z_i,w; row 3: z_ω,w;
// row 4: z_ψ; row 5: z_u,s; row 6: z_V).
//
// Accumulated evidence and revisions. The first decision is the table over
// W_0 = [t_a, t_a + window_s], made at t_a + window_s (the last sample in W_0 when the run ends
// sooner). The evidence then keeps accumulating over the growing window W_k = [t_a, t_k]: every
// channel's alarms since t_a and its signed peak since t_a (the largest |z| seen, so evidence
// is never forgotten: an early false alarm stays on the record, and a later real signature has
// to out-rank it). At every later active sample k the table is applied to W_k; its answer A_k
// (fault, wheel, side; row r_k, strength s_k) replaces the current decision D (row r_D,
// strength s_D) when A_k differs from D and
//
//   r_k ≤ r_D and s_k ≥ revision_ratio · s_D:
//
// a row at least as specific (the table's order is its specificity: a stopped wheel, a per-wheel
// current, a per-wheel speed, the heading, a side, the velocity) on a deciding peak ρ times as
// strong. Less specific evidence never revises (a gyro step after a wheel-level decision does
// not make it a gyro fault), and a more specific row is a more precise answer, not stronger
// evidence: it too needs the peak to grow by ρ. On the development set (15 runs per group), a
// rule that let a more specific row revise on any peak made 5 revisions in 300 runs, all 5 from
// a right decision to a wrong one on a peak 1.1–6x weaker (a motor-current peak of |z| = 8
// replaced by a slowly turning neighbour's "stopped" speed at |z| = 2.1); asking only s_k ≥ s_D
// still made 2, both from right to wrong (docs/model.md §7a).
//
// No flip-flop: each revision needs the deciding peak to grow by ρ, and peaks over a growing
// window never shrink, so going A → B → A needs A's peak to grow by ρ² over the one it was first
// decided on. ρ = 1.5 by default: the structured residuals put −½ of a wheel's fault on its two
// neighbours, so a wheel the decision names only because its neighbour's fault reflects on it is
// overtaken by the faulty wheel's own, at least twice as large, peak; and alarm-level noise
// peaks (|z| just above 1) do not replace a decision made on one two thirds of it. Every decision
// is recorded with the sample time it was made (`decided_s`) and the evidence that made it; the
// final decision is the last.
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
  double revision_ratio = 1.5;   // ρ: a revision needs a deciding peak ≥ ρ·the current one's
  // Throws std::invalid_argument naming "<name>.<field>" and its value.
  void Validate(const std::string& name = "isolation") const;
  bool operator==(const IsolationParams& o) const {
    return window_s == o.window_s && locked_fraction == o.locked_fraction &&
           step_fraction == o.step_fraction && revision_ratio == o.revision_ratio;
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

// One decision of the signature table.
struct IsolationDecision {
  std::string fault = "none";  // a --fault name, an ambiguity group "a|b", or "none"
  int wheel = -1;              // wheel index 0..5, −1 where it does not apply
  int side = -1;               // 0 left, 1 right, −1 where it does not apply
  double time_s = NAN;         // first alarm of the deciding residual (NaN for "none")
  double decided_s = NAN;      // when the decision was made: t_a + window_s, or the revising sample
  int row = 0;                 // the table's row that matched, 1 … 6 (0 for "none")
  double strength = 0.0;       // s: |z| at the deciding channel's signed peak
  std::string evidence;        // the deciding channel and its peak, e.g. "wheel_speed.rear-left z = -4.1 …"
};

struct IsolationResult {
  // Every decision in time order: empty without an alarm, else the first decision and each
  // revision. The final decision is the last.
  std::vector<IsolationDecision> decisions;
  // The first and the final decision ("none", row 0, when there is no decision).
  const IsolationDecision& First() const;
  const IsolationDecision& Final() const;
  int Revisions() const { return decisions.empty() ? 0 : static_cast<int>(decisions.size()) - 1; }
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
// Score the final decision (targets' wheel_isolated) with ScoreIsolation(result.Final(), …) and
// the first with ScoreIsolation(result.First(), …): both under the same rule.
IsolationScore ScoreIsolation(const IsolationDecision& isolated, const std::string& fault_type, int wheel,
                              const AlarmOutcome& alarms);

}  // namespace roverhm
