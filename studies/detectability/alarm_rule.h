// The alarm rule of `roverhm detectability`: which samples of a mission's TimeSeries count as
// "the monitor alarms", independent of which residuals the monitor has.
//
//   alarm(t_i) = monitor_active(t_i) = 1  and  ∃ column c with c(t_i) = 1, where c ranges over
//                every column of a monitor-block row of the signal schema (core/sim/signals.h,
//                kSignals) whose schema name begins with the family's prefix:
//                  adaptive family  "alarm_"          (alarm_psi, alarm_V, and any added later,
//                                                      per-wheel rows in all six columns)
//                  static family    "static_alarm_"   (static_alarm_psi, static_alarm_V, …)
// A new residual with its alarm columns enters the rule by being added to the schema: nothing
// here names a residual. A sample > 0.5 is an alarm (of an alarm column and of monitor_active).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/monitor/detection_metrics.h"
#include "core/sim/time_series.h"

namespace roverhm {

enum class AlarmFamily { kAdaptive, kStatic };
constexpr AlarmFamily kAlarmFamilies[] = {AlarmFamily::kAdaptive, AlarmFamily::kStatic};
const char* ToString(AlarmFamily f);     // "adaptive" | "static"
const char* AlarmPrefix(AlarmFamily f);  // "alarm_" | "static_alarm_"

// Column names of the family in schema (CSV) order: the rule above, from the schema alone.
std::vector<std::string> AlarmColumnNames(AlarmFamily family);

// The alarm series a(t_i) of `series` (one entry per row). Throws std::invalid_argument when
// the series has no monitor block (no monitor_active column, or none of the family's columns).
std::vector<bool> AnyAlarm(const TimeSeries& series, AlarmFamily family);

// The alarm facts of one run under the alarm rule, for the toolkit's scoring rule
// (core/monitor/detection_metrics.h: ScoreRun, DetectedWithin — a run with an alarm before
// `onset_s` is a false alarm, never a detection). A fault-free run is scored at the onset its
// faulty counterparts have (fault_present is then true: its "detection" is a chance detection).
AlarmOutcome EvaluateRule(const TimeSeries& series, AlarmFamily family, double onset_s);

}  // namespace roverhm
