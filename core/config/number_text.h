// Numbers written into config and study YAML: the shortest decimal text that reads back to the
// same double (std::to_chars), so a resolved configuration round-trips bit for bit.
#pragma once

#include <string>

namespace roverhm {

std::string RoundTripText(double value);

}  // namespace roverhm
