// What `calibrate` and `tune` changed: every parameter they set, old → new, where "old" is the
// value in force before the command — the built-in default, or what the study file or the
// --config overlay set — and "new" the value the written file holds.
#pragma once

#include <string>
#include <vector>

#include "core/monitor/health_monitor.h"
#include "studies/montecarlo/study_options.h"

namespace roverhm {

struct ParameterChange {
  std::string name, unit;    // "vitals.sigma_accel", "m/s^2"
  double old_value = 0.0;    // in force before the command
  double new_value = 0.0;    // in the written file
  std::string note;          // why new = old, flags ("kept: estimate 0.52 at bound (k)"), or ""
};

// Where the old values come from: "--config FILE" when given, else "built-in defaults" when
// `start` equals HealthMonitorParams{}, else "study file FILE".
std::string MonitorSource(const StudySelection& selection, const HealthMonitorParams& start);

// "<title>\n" then one line per change, "  name  old → new unit  note".
std::string FormatParameterChanges(const std::string& title, const std::vector<ParameterChange>& changes);

}  // namespace roverhm
