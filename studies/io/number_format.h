// Numbers in reports: printf-formatted text with "–" for a missing value (NaN), and JSON
// numbers with null for a non-finite value (JSON has no NaN or infinity).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace roverhm {

// printf format `format` (one double conversion), or "–" for NaN.
std::string FormatNumber(double value, const char* format = "%.4g");
// A time in reports and figure labels: "12.34 s" (two decimals), "– s" for NaN.
std::string FormatSeconds(double t_s);
// value, or null for NaN and ±infinity.
nlohmann::json JsonNumber(double value);

}  // namespace roverhm
