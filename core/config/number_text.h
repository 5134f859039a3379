// Numbers in config and study YAML and on the command line.
//
// RoundTripText: the shortest decimal text that reads back to the same double (std::to_chars),
// so a resolved configuration round-trips bit for bit.
// ParseUint64: strict reading of a seed or index: decimal digits only (no sign, no fraction,
// no exponent, no spaces), 0 … 2^64 − 1 = 18446744073709551615.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace roverhm {

std::string RoundTripText(double value);

// The value of `text`, or nullopt when it is not an integer in 0 … 2^64 − 1.
std::optional<uint64_t> ParseUint64(const std::string& text);
// "an integer in 0 .. 18446744073709551615" (for messages).
std::string Uint64RangeText();

}  // namespace roverhm
