// The one message format for invalid parameters:
//   "<prefix>.<field> = <value> is invalid (allowed: <allowed>)"
// e.g. "guidance.acceptance_radius_m = -1 is invalid (allowed: finite > 0)".
#pragma once

#include <string>

namespace roverhm {

// The message in the format above.
std::string InvalidFieldText(const std::string& prefix, const std::string& field, double value,
                             const std::string& allowed);
// Throws std::invalid_argument in the format above (no "<prefix>." when prefix is empty).
[[noreturn]] void ThrowInvalidField(const std::string& prefix, const std::string& field,
                                    double value, const std::string& allowed);

}  // namespace roverhm
