#include "core/config/number_text.h"

#include <charconv>

namespace roverhm {

std::string RoundTripText(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

}  // namespace roverhm
