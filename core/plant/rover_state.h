// RoverState: the named layout of one rover's 24 continuous states.
//
//     x = [ eta (6) | nu (6) | omega (6) | i (6) ]
//
//   eta   = [x y z phi theta psi]   pose: NED position of the centre of mass (m; x north,
//                                   y east, z down) and ZYX Euler angles roll, pitch, yaw (rad)
//   nu    = [u v w p q r]           body-frame linear (m/s) and angular (rad/s) velocities
//   omega = wheel speeds relative to the body, rad/s, positive = rolling forward
//   i     = motor currents, A, positive = driving forward
//
// Wheels are ordered left side front to rear, then right side front to rear (Wheel enum);
// "left" is -y in the body frame. Index constants are offsets inside one rover block; a
// coupled system that stacks several rovers (plant + observer) uses RoverStateLayout with its
// own offset so that no code ever writes a magic index.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace roverhm {

constexpr int kWheelCount = 6;

enum class Wheel : int {
  kFrontLeft = 0,
  kMiddleLeft = 1,
  kRearLeft = 2,
  kFrontRight = 3,
  kMiddleRight = 4,
  kRearRight = 5,
};

// "front-left", "middle-left", "rear-left", "front-right", "middle-right", "rear-right".
const char* WheelName(Wheel wheel);
const char* WheelName(int wheel_index);  // 0..5; throws std::out_of_range otherwise
// Inverse of WheelName; throws std::invalid_argument listing the allowed names.
Wheel ParseWheel(const std::string& name);
constexpr int Index(Wheel wheel) { return static_cast<int>(wheel); }
constexpr bool IsLeft(int wheel_index) { return wheel_index < 3; }
// Side index 0 = left, 1 = right; position 0 = front, 1 = middle, 2 = rear.
constexpr int SideOf(int wheel_index) { return wheel_index / 3; }
constexpr int PositionOf(int wheel_index) { return wheel_index % 3; }

struct RoverState {
  // Pose eta.
  static constexpr int kX = 0;
  static constexpr int kY = 1;
  static constexpr int kZ = 2;
  static constexpr int kRoll = 3;
  static constexpr int kPitch = 4;
  static constexpr int kYaw = 5;
  // Body velocities nu.
  static constexpr int kU = 6;
  static constexpr int kV = 7;
  static constexpr int kW = 8;
  static constexpr int kP = 9;
  static constexpr int kQ = 10;
  static constexpr int kR = 11;
  // Blocks.
  static constexpr int kPoseBegin = 0;
  static constexpr int kVelocityBegin = 6;
  static constexpr int kWheelSpeedBegin = 12;
  static constexpr int kMotorCurrentBegin = 18;
  static constexpr int kSize = 24;

  static constexpr int WheelSpeed(int wheel_index) { return kWheelSpeedBegin + wheel_index; }
  static constexpr int WheelSpeed(Wheel w) { return WheelSpeed(Index(w)); }
  static constexpr int MotorCurrent(int wheel_index) { return kMotorCurrentBegin + wheel_index; }
  static constexpr int MotorCurrent(Wheel w) { return MotorCurrent(Index(w)); }

  // Per-component absolute tolerances (dim kSize) for a scale: `scale` for pose and body
  // velocities (positions ~ m with mm errors that matter, angles ~ mrad, speeds ~ 0.25 m/s),
  // 10·scale for wheel speeds (~4 rad/s) and motor currents (~1 A).
  static std::vector<double> AbsoluteTolerances(double scale);

  // Component names (dim kSize), the timeseries.csv column names of the states it records
  // (core/sim/signals.h; the unit is in the CSV header, not the name): "x", "roll", "u",
  // "omega_front-left", "current_front-left"; `prefix` is prepended to each
  // ("observer." -> "observer.x").
  static std::vector<std::string> StateNames(const std::string& prefix = "");
  // SI unit of each state (dim kSize): "m", "rad", "m/s", "rad/s", "A".
  static std::vector<std::string> StateUnits();
};

// A rover block at `offset` inside a larger state vector.
struct RoverStateLayout {
  int offset = 0;
  constexpr int X() const { return offset + RoverState::kX; }
  constexpr int Y() const { return offset + RoverState::kY; }
  constexpr int Z() const { return offset + RoverState::kZ; }
  constexpr int Roll() const { return offset + RoverState::kRoll; }
  constexpr int Pitch() const { return offset + RoverState::kPitch; }
  constexpr int Yaw() const { return offset + RoverState::kYaw; }
  constexpr int U() const { return offset + RoverState::kU; }
  constexpr int V() const { return offset + RoverState::kV; }
  constexpr int W() const { return offset + RoverState::kW; }
  constexpr int P() const { return offset + RoverState::kP; }
  constexpr int Q() const { return offset + RoverState::kQ; }
  constexpr int R() const { return offset + RoverState::kR; }
  constexpr int WheelSpeed(int wheel_index) const {
    return offset + RoverState::WheelSpeed(wheel_index);
  }
  constexpr int MotorCurrent(int wheel_index) const {
    return offset + RoverState::MotorCurrent(wheel_index);
  }
  constexpr int Begin() const { return offset; }
  constexpr int End() const { return offset + RoverState::kSize; }  // one past the block
  static constexpr int Size() { return RoverState::kSize; }
};

}  // namespace roverhm
