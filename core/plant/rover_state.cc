#include "core/plant/rover_state.h"

#include <stdexcept>

namespace roverhm {

namespace {
constexpr std::array<const char*, kWheelCount> kWheelNames = {
    "front-left", "middle-left", "rear-left", "front-right", "middle-right", "rear-right"};
}  // namespace

const char* WheelName(Wheel wheel) { return kWheelNames[static_cast<std::size_t>(Index(wheel))]; }

const char* WheelName(int wheel_index) {
  if (wheel_index < 0 || wheel_index >= kWheelCount)
    throw std::out_of_range("WheelName: wheel index " + std::to_string(wheel_index) +
                            " outside 0.." + std::to_string(kWheelCount - 1));
  return kWheelNames[static_cast<std::size_t>(wheel_index)];
}

Wheel ParseWheel(const std::string& name) {
  for (int i = 0; i < kWheelCount; ++i)
    if (name == kWheelNames[static_cast<std::size_t>(i)]) return static_cast<Wheel>(i);
  std::string allowed;
  for (const char* n : kWheelNames) allowed += std::string(allowed.empty() ? "" : "|") + n;
  throw std::invalid_argument("unknown wheel '" + name + "': expected one of " + allowed);
}

std::vector<std::string> RoverState::StateNames(const std::string& prefix) {
  std::vector<std::string> names = {"x", "y", "z", "roll", "pitch", "yaw",
                                    "u", "v", "w", "p",    "q",     "r"};
  for (const char* w : kWheelNames) names.push_back(std::string("omega_") + w);
  for (const char* w : kWheelNames) names.push_back(std::string("current_") + w);
  for (auto& n : names) n = prefix + n;
  return names;
}

std::vector<std::string> RoverState::StateUnits() {
  std::vector<std::string> units = {"m",   "m",   "m",   "rad",   "rad",   "rad",
                                    "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"};
  for (int i = 0; i < kWheelCount; ++i) units.push_back("rad/s");
  for (int i = 0; i < kWheelCount; ++i) units.push_back("A");
  return units;
}

std::vector<double> RoverState::AbsoluteTolerances(double scale) {
  std::vector<double> atol(kSize, scale);
  for (int w = 0; w < 6; ++w) atol[WheelSpeed(w)] = atol[MotorCurrent(w)] = 10 * scale;
  return atol;
}

}  // namespace roverhm
