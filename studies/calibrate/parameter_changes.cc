#include "studies/calibrate/parameter_changes.h"

#include <algorithm>
#include <filesystem>

#include "studies/io/number_format.h"

namespace roverhm {

std::string MonitorSource(const StudySelection& s, const HealthMonitorParams& start) {
  if (!s.config_path.empty()) return "--config " + std::filesystem::path(s.config_path).filename().string();
  if (start == HealthMonitorParams{}) return "built-in defaults";
  return "study file " + std::filesystem::path(s.study_path).filename().string();
}

std::string FormatParameterChanges(const std::string& title, const std::vector<ParameterChange>& changes) {
  size_t width = 0;
  for (const ParameterChange& c : changes) width = std::max(width, c.name.size());
  std::string out = title + "\n";
  for (const ParameterChange& c : changes) {
    std::string line = "  " + c.name + std::string(width - c.name.size() + 2, ' ') +
                       FormatNumber(c.old_value) + " → " + FormatNumber(c.new_value);
    if (!c.unit.empty()) line += " " + c.unit;
    if (c.old_value == c.new_value && c.note.empty()) line += "  (unchanged)";
    if (!c.note.empty()) line += "  " + c.note;
    out += line + "\n";
  }
  return out;
}

}  // namespace roverhm
