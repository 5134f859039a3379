// The monitor's residuals (docs/model.md §7, §7a): the paper's two high-level residuals and the
// actuator-level ones this toolkit adds, each a "channel" with its own adaptive and static
// threshold.
//
//   family         channels                    residual R (real − observer)            unit  HPF command U
//   heading        1                           wrap(ψ_m − ψ_obs)                       rad   commanded heading
//   velocity       1                           V_m − V_obs                             m/s   speed reference
//   wheel_speed    6 (one per wheel)           d_i − mean_{j ∈ side(i), j≠i} d_j,      rad/s ω_obs,i
//                                              d_i = ω_enc,i − ω_obs,i (wheel encoder)
//   motor_current  6 (one per motor)           the same with d_i = i_m,i − i_obs,i     A     i_obs,i
//                                              (one current sensor per motor)
//   effort         2 (left, right side)        V_cmd,s − V_cmd,obs,s (control effort)  V     V_cmd,obs,s
//
// Why the per-wheel residuals subtract their side's other wheels. The three wheels of a side
// share one voltage and one body motion, so whatever moves a whole side — the real rover and the
// observer collecting a waypoint a few samples apart (their turns then start at different
// times: |d_i| reaches 0.7 rad/s on every wheel at the serpentine's switches), the real
// controller's reaction to its sensor noise, a slope — moves d_i on all three wheels alike,
// while a motor or wheel fault moves one. Subtracting the mean of the side's other two
// deviations cancels that common mode exactly and leaves a fault on wheel i at full size
// (a locked wheel: R_i ≈ −ω_obs,i), with its two neighbours at −½ of it: the largest |R| on a
// side points at the wheel (the signature table, core/monitor/fault_isolation.h). This is the
// classical structured-residual construction (decoupling a disturbance that enters several
// measurements through the same direction).
//
// The observer is the fault-free rover on the same mission, so its per-wheel states are the
// expectation of the real rover's; for the actuator families the HPF command U is that
// expectation (its transients — start, turns — widen the threshold as the commanded heading
// does for R_ψ). Channel order (the index used throughout): heading, velocity, wheel_speed
// front-left … rear-right (WheelName order), motor_current in the same order, effort left, right.
#pragma once

#include <string>

namespace roverhm {

enum class ResidualFamily : int { kHeading, kVelocity, kWheelSpeed, kMotorCurrent, kEffort };
inline constexpr ResidualFamily kResidualFamilies[] = {
    ResidualFamily::kHeading, ResidualFamily::kVelocity, ResidualFamily::kWheelSpeed,
    ResidualFamily::kMotorCurrent, ResidualFamily::kEffort};
constexpr int kResidualFamilyCount = 5;

// "heading" | "velocity" | "wheel_speed" | "motor_current" | "effort"
const char* ToString(ResidualFamily f);
// SI unit of the family's residual: "rad" | "m/s" | "rad/s" | "A" | "V".
const char* UnitOf(ResidualFamily f);
constexpr bool IsActuatorFamily(ResidualFamily f) {
  return f == ResidualFamily::kWheelSpeed || f == ResidualFamily::kMotorCurrent ||
         f == ResidualFamily::kEffort;
}
// Channels of a family: 1, 1, 6, 6, 2.
constexpr int ChannelCount(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kWheelSpeed:
    case ResidualFamily::kMotorCurrent: return 6;
    case ResidualFamily::kEffort: return 2;
    default: return 1;
  }
}
constexpr int FirstChannel(ResidualFamily f) {
  int c = 0;
  for (ResidualFamily g : kResidualFamilies) {
    if (g == f) return c;
    c += ChannelCount(g);
  }
  return c;
}
constexpr int kResidualChannelCount = 16;
constexpr int kPaperChannelCount = 2;  // heading, velocity
static_assert(FirstChannel(ResidualFamily::kEffort) + 2 == kResidualChannelCount);

struct ResidualChannel {
  ResidualFamily family = ResidualFamily::kHeading;
  int index = 0;  // wheel index (wheel_speed, motor_current), side 0 = left / 1 = right (effort)
};
constexpr ResidualChannel ChannelAt(int c) {
  for (ResidualFamily f : kResidualFamilies) {
    if (c < ChannelCount(f)) return {f, c};
    c -= ChannelCount(f);
  }
  return {ResidualFamily::kEffort, ChannelCount(ResidualFamily::kEffort)};  // out of range
}
constexpr int ChannelIndex(ResidualFamily f, int index) { return FirstChannel(f) + index; }

// Per-wheel and per-side signals of one rover at a sample, for the actuator residuals.
struct ActuatorSignals {
  double wheel_speed_rad_s[6] = {};  // encoder (real rover) or ideal (observer) wheel speeds
  double motor_current_A[6] = {};    // current sensor (real) or ideal (observer) currents
  double voltage_V[2] = {};          // commanded voltage of the left and right side
};
// Actuator residuals R (real − observer, as in the table above) and the observer's values U of
// channels kPaperChannelCount…kResidualChannelCount−1, in channel order, into residual[] and
// expected[] (each of kResidualChannelCount − kPaperChannelCount entries). Wheels 0–2 are the
// left side, 3–5 the right (WheelName order).
void CalcActuatorResiduals(const ActuatorSignals& real, const ActuatorSignals& observer,
                           double* residual, double* expected);

// "heading", "velocity", "wheel_speed.front-left", …, "effort.left", "effort.right"
// (the key of summary.json's detection object). Throws std::out_of_range outside 0..15.
std::string ChannelName(int c);
// "left" | "right" (effort sides; side 0 drives the left wheels).
const char* SideName(int side);

}  // namespace roverhm
