#include "core/config/number_text.h"

#include <charconv>
#include <limits>

namespace roverhm {

std::string RoundTripText(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::optional<uint64_t> ParseUint64(const std::string& text) {
  if (text.empty()) return std::nullopt;
  for (char ch : text)
    if (ch < '0' || ch > '9') return std::nullopt;
  uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;  // overflow
  return v;
}

std::string Uint64RangeText() {
  return "an integer in 0 .. " + std::to_string(std::numeric_limits<uint64_t>::max());
}

}  // namespace roverhm
