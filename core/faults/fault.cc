#include "core/faults/fault.h"

#include "core/config/validation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/guidance/angles.h"

namespace roverhm {

namespace {
constexpr FaultType kAllTypes[] = {FaultType::kNone, FaultType::kGyroOffset, FaultType::kGyroDrift,
                                   FaultType::kMotorFailure, FaultType::kMotorDegradation,
                                   FaultType::kFriction};
}

const char* ToString(FaultType t) {
  switch (t) {
    case FaultType::kNone: return "none";
    case FaultType::kGyroOffset: return "gyro-offset";
    case FaultType::kGyroDrift: return "gyro-drift";
    case FaultType::kMotorFailure: return "motor-failure";
    case FaultType::kMotorDegradation: return "motor-degradation";
    case FaultType::kFriction: return "friction";
  }
  return "?";
}

std::string FaultTypeList() {
  std::string s;
  for (FaultType t : kAllTypes) s += (s.empty() ? "" : "|") + std::string(ToString(t));
  return s;
}

FaultType ParseFaultType(const std::string& s, const std::string& option) {
  for (FaultType t : kAllTypes)
    if (s == ToString(t)) return t;
  throw std::invalid_argument(option + ": unknown fault '" + s + "' (allowed: " + FaultTypeList() + ")");
}

bool IsSensorFault(FaultType t) { return t == FaultType::kGyroOffset || t == FaultType::kGyroDrift; }
bool IsWheelFault(FaultType t) {
  return t == FaultType::kMotorFailure || t == FaultType::kMotorDegradation || t == FaultType::kFriction;
}

std::optional<FieldProblem> FaultSpec::Check(const std::string& prefix) const {
  auto problem = [&](const char* field, double value, const std::string& allowed) {
    return std::optional<FieldProblem>(FieldProblem{field, InvalidFieldText(prefix, field, value, allowed)});
  };
  if (type == FaultType::kNone) return std::nullopt;
  if (!(onset_s >= 0) || !std::isfinite(onset_s)) return problem("onset_s", onset_s, "finite >= 0");
  if (!std::isfinite(magnitude)) return problem("magnitude", magnitude, "finite");
  if (type == FaultType::kMotorDegradation && !(magnitude >= 0 && magnitude < 1))
    return problem("magnitude", magnitude, "[0, 1) for motor-degradation (fraction of torque lost)");
  if (type == FaultType::kFriction && !(magnitude >= 0))
    return problem("magnitude", magnitude, ">= 0 for friction (fractional increase of wheel friction)");
  return std::nullopt;
}

void FaultSpec::Validate() const {
  if (const auto p = Check()) throw std::invalid_argument(p->message);
}

void ApplySensorFaults(const std::vector<FaultSpec>& faults, double t, Measurement& m) {
  for (const FaultSpec& f : faults) {
    if (!f.active(t)) continue;
    if (f.type == FaultType::kGyroOffset) m.heading_rad = WrapAngle(m.heading_rad + f.magnitude);
    if (f.type == FaultType::kGyroDrift) {
      m.heading_rad = WrapAngle(m.heading_rad + f.magnitude * (t - f.onset_s));
      m.yaw_rate_rad_s += f.magnitude;
    }
  }
}

}  // namespace roverhm
