#include "core/monitor/residuals.h"

#include <stdexcept>

#include "core/plant/rover_state.h"

namespace roverhm {

const char* ToString(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return "heading";
    case ResidualFamily::kVelocity: return "velocity";
    case ResidualFamily::kWheelSpeed: return "wheel_speed";
    case ResidualFamily::kMotorCurrent: return "motor_current";
    case ResidualFamily::kEffort: return "effort";
  }
  return "?";
}

const char* UnitOf(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return "rad";
    case ResidualFamily::kVelocity: return "m/s";
    case ResidualFamily::kWheelSpeed: return "rad/s";
    case ResidualFamily::kMotorCurrent: return "A";
    case ResidualFamily::kEffort: return "V";
  }
  return "?";
}

const char* SideName(int side) { return side == 0 ? "left" : "right"; }

std::string ChannelName(int c) {
  if (c < 0 || c >= kResidualChannelCount)
    throw std::out_of_range("ChannelName: residual channel " + std::to_string(c) +
                            " is outside 0.." + std::to_string(kResidualChannelCount - 1));
  const ResidualChannel ch = ChannelAt(c);
  std::string name = ToString(ch.family);
  if (ch.family == ResidualFamily::kWheelSpeed || ch.family == ResidualFamily::kMotorCurrent)
    name += std::string(".") + WheelName(ch.index);
  else if (ch.family == ResidualFamily::kEffort)
    name += std::string(".") + SideName(ch.index);
  return name;
}

void CalcActuatorResiduals(const ActuatorSignals& real, const ActuatorSignals& observer,
                           double* residual, double* expected) {
  auto per_wheel = [&](ResidualFamily f, const double* r, const double* o) {
    double d[6];
    for (int w = 0; w < 6; ++w) d[w] = r[w] - o[w];
    for (int w = 0; w < 6; ++w) {
      const int side = w / 3 * 3;
      double others = 0.0;
      for (int j = side; j < side + 3; ++j)
        if (j != w) others += d[j];
      const int c = ChannelIndex(f, w) - kPaperChannelCount;
      residual[c] = d[w] - 0.5 * others;
      expected[c] = o[w];
    }
  };
  per_wheel(ResidualFamily::kWheelSpeed, real.wheel_speed_rad_s, observer.wheel_speed_rad_s);
  per_wheel(ResidualFamily::kMotorCurrent, real.motor_current_A, observer.motor_current_A);
  for (int side = 0; side < 2; ++side) {
    const int c = ChannelIndex(ResidualFamily::kEffort, side) - kPaperChannelCount;
    residual[c] = real.voltage_V[side] - observer.voltage_V[side];
    expected[c] = observer.voltage_V[side];
  }
}

}  // namespace roverhm
