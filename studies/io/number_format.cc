#include "studies/io/number_format.h"

#include <cmath>
#include <cstdio>

namespace roverhm {

std::string FormatNumber(double value, const char* format) {
  if (std::isnan(value)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

nlohmann::json JsonNumber(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

std::string FormatSeconds(double t_s) { return FormatNumber(t_s, "%.2f") + " s"; }

}  // namespace roverhm
