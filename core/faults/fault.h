// Faults injected into the "real" rover (paper §II-C; docs/model.md §5).
//
//   type               effect from t ≥ onset                              magnitude means
//   none               —                                                  —
//   gyro-offset        ψ_m += m (step on the IMU heading output)          radians (CLI: degrees)
//   gyro-drift         ψ_m += m (t − onset) (ramp)                        rad/s (CLI: deg/s)
//   motor-failure      wheel's motor gives no torque, wheel locks, drags  —
//   motor-degradation  wheel's motor torque × (1 − m)                     fraction in [0, 1)
//   friction           wheel's viscous friction b × (1 + m)               fraction ≥ 0 (1 = doubled)
// A fault is a value (FaultSpec); its onset is a scheduled event of the hybrid driver, so it
// lands exactly on its time. Several faults may be active at once.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/plant/rover_state.h"
#include "core/sensors/sensor_model.h"

namespace roverhm {

enum class FaultType { kNone, kGyroOffset, kGyroDrift, kMotorFailure, kMotorDegradation, kFriction };
const char* ToString(FaultType t);
// "none|gyro-offset|gyro-drift|motor-failure|motor-degradation|friction".
FaultType ParseFaultType(const std::string& s, const std::string& option);
std::string FaultTypeList();
bool IsSensorFault(FaultType t);
bool IsWheelFault(FaultType t);

// A field of a value that is out of its range: which one (its key) and why.
struct FieldProblem {
  std::string field;    // "onset_s", "magnitude"
  std::string message;  // "fault.magnitude = 1.5 is invalid (allowed: ...)"
};

struct FaultSpec {
  FaultType type = FaultType::kNone;
  double onset_s = 5.0;   // ≥ 0
  double magnitude = 0.0; // SI, see table above
  Wheel wheel = Wheel::kFrontLeft;  // wheel faults only
  // The first out-of-range field, or nullopt (type none is always valid); the message names
  // the field as "<prefix>.<field>".
  std::optional<FieldProblem> Check(const std::string& prefix = "fault") const;
  void Validate() const;  // throws std::invalid_argument with Check()'s message
  bool active(double t) const { return type != FaultType::kNone && t >= onset_s; }
};

// Applies the sensor faults of `faults` active at time t to a measurement.
void ApplySensorFaults(const std::vector<FaultSpec>& faults, double t, Measurement& m);

}  // namespace roverhm
