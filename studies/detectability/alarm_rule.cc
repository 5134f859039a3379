#include "studies/detectability/alarm_rule.h"

#include <cmath>
#include <stdexcept>

namespace roverhm {

const char* ToString(AlarmFamily f) { return f == AlarmFamily::kAdaptive ? "adaptive" : "static"; }
const char* AlarmPrefix(AlarmFamily f) { return f == AlarmFamily::kAdaptive ? "alarm_" : "static_alarm_"; }

std::vector<std::string> AlarmColumnNames(AlarmFamily family) {
  const std::string prefix = AlarmPrefix(family);
  std::vector<std::string> names;
  for (const SignalColumn& c : SignalColumns(/*observer=*/true, /*monitor=*/true)) {
    const SignalSpec& spec = Spec(c.signal);
    if (spec.block == SignalBlock::kMonitor && std::string(spec.name).rfind(prefix, 0) == 0)
      names.push_back(c.name);
  }
  return names;
}

std::vector<bool> AnyAlarm(const TimeSeries& series, AlarmFamily family) {
  const int active = series.Find(Signal::kMonitorActive);
  if (active < 0)
    throw std::invalid_argument("alarm rule: the series has no monitor block (no monitor_active column)");
  std::vector<int> cols;
  for (const std::string& name : AlarmColumnNames(family)) {
    const int c = series.Find(name);
    if (c >= 0) cols.push_back(c);
  }
  if (cols.empty())
    throw std::invalid_argument(std::string("alarm rule: the series has no ") + AlarmPrefix(family) + "* column");
  std::vector<bool> alarm(static_cast<size_t>(series.RowCount()), false);
  for (long i = 0; i < series.RowCount(); ++i) {
    if (!(series.At(i, active) > 0.5)) continue;
    for (int c : cols)
      if (series.At(i, c) > 0.5) {
        alarm[static_cast<size_t>(i)] = true;
        break;
      }
  }
  return alarm;
}

AlarmOutcome EvaluateRule(const TimeSeries& series, AlarmFamily family, double onset_s) {
  const std::vector<double> active_column = series.Column(Signal::kMonitorActive);
  std::vector<bool> active(active_column.size());
  for (size_t i = 0; i < active.size(); ++i) active[i] = active_column[i] > 0.5;
  DetectionParams p;  // the window is the caller's (DetectedWithin), not the run's verdict
  return EvaluateDetection(series.Column(Signal::kTime), AnyAlarm(series, family), active, onset_s, p).alarms;
}

}  // namespace roverhm
