// The alarm rule of `roverhm detectability` (studies/detectability/alarm_rule.h): every
// monitor-block schema column named alarm_* (static_alarm_*), only where monitor_active = 1.
#include "studies/detectability/alarm_rule.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/sim/signals.h"

namespace roverhm {
namespace {

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(AlarmRule, ColumnsComeFromTheSchemaByPrefix) {
  const std::vector<std::string> adaptive = AlarmColumnNames(AlarmFamily::kAdaptive);
  const std::vector<std::string> fixed = AlarmColumnNames(AlarmFamily::kStatic);
  EXPECT_TRUE(Contains(adaptive, "alarm_psi"));
  EXPECT_TRUE(Contains(adaptive, "alarm_V"));
  EXPECT_FALSE(Contains(adaptive, "static_alarm_psi"));
  EXPECT_TRUE(Contains(fixed, "static_alarm_psi"));
  EXPECT_TRUE(Contains(fixed, "static_alarm_V"));
  EXPECT_FALSE(Contains(fixed, "alarm_V"));
  // Every monitor column of the schema whose row name has the prefix is in, nothing else.
  size_t expected_adaptive = 0, expected_static = 0;
  for (const SignalColumn& c : SignalColumns(true, true)) {
    const std::string name = Spec(c.signal).name;
    if (Spec(c.signal).block != SignalBlock::kMonitor) continue;
    expected_adaptive += name.rfind("alarm_", 0) == 0;
    expected_static += name.rfind("static_alarm_", 0) == 0;
  }
  EXPECT_EQ(adaptive.size(), expected_adaptive);
  EXPECT_EQ(fixed.size(), expected_static);
  for (const std::string& n : adaptive) EXPECT_EQ(n.rfind("alarm_", 0), 0u) << n;
}

// A mission-shaped series (every schema column), zero everywhere, t = 0, 0.1, …
TimeSeries ZeroSeries(int rows) {
  TimeSeries s;
  for (const SignalColumn& c : SignalColumns(true, true)) s.AddColumn(c.name, c.unit);
  for (int i = 0; i < rows; ++i) {
    double* row = s.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) row[c] = 0.0;
    row[s.Find(Signal::kTime)] = 0.1 * i;
    row[s.Find(Signal::kMonitorActive)] = 1.0;
  }
  return s;
}

void Set(TimeSeries& s, long row, const std::string& column, double v) {
  // TimeSeries has no setter: rebuild the series with the one value changed.
  TimeSeries out;
  for (int c = 0; c < s.ColumnCount(); ++c) out.AddColumn(s.names()[c], s.units()[c]);
  const int col = s.Find(column);
  for (long i = 0; i < s.RowCount(); ++i) {
    double* r = out.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) r[c] = s.At(i, c);
    if (i == row) r[col] = v;
  }
  s = out;
}

TEST(AlarmRule, AnyAlarmColumnCountsOnlyWhileTheMonitorIsActive) {
  TimeSeries s = ZeroSeries(10);
  Set(s, 2, "alarm_V", 1);
  Set(s, 4, "static_alarm_psi", 1);
  Set(s, 6, "alarm_psi", 1);
  Set(s, 6, "monitor_active", 0);  // not scored
  const std::vector<bool> a = AnyAlarm(s, AlarmFamily::kAdaptive);
  const std::vector<bool> st = AnyAlarm(s, AlarmFamily::kStatic);
  for (long i = 0; i < 10; ++i) {
    EXPECT_EQ(a[static_cast<size_t>(i)], i == 2) << i;
    EXPECT_EQ(st[static_cast<size_t>(i)], i == 4) << i;
  }
}

TEST(AlarmRule, ScoresFalseAlarmsBeforeTheOnsetAndTheDelayAfterIt) {
  TimeSeries s = ZeroSeries(20);
  Set(s, 12, "alarm_psi", 1);  // t = 1.2
  AlarmOutcome d = EvaluateRule(s, AlarmFamily::kAdaptive, 1.0);
  EXPECT_FALSE(IsFalseAlarm(d));
  EXPECT_NEAR(d.delay_s, 0.2, 1e-9);
  EXPECT_TRUE(DetectedWithin(d, 0.2));  // the window's end is included
  EXPECT_FALSE(DetectedWithin(d, 0.1));
  Set(s, 3, "alarm_V", 1);  // t = 0.3 < onset: a false alarm, so never "detected"
  d = EvaluateRule(s, AlarmFamily::kAdaptive, 1.0);
  EXPECT_TRUE(IsFalseAlarm(d));
  EXPECT_FALSE(DetectedWithin(d, 5));
  d = EvaluateRule(s, AlarmFamily::kStatic, 1.0);
  EXPECT_FALSE(IsFalseAlarm(d));
  EXPECT_TRUE(std::isnan(d.delay_s));
}

// The detectability study reports the same numbers as the toolkit's rule on the same series:
// EvaluateRule is EvaluateDetection of the family's alarm series, for every window.
TEST(AlarmRule, SameVerdictAsEvaluateDetectionOnTheSameSeries) {
  TimeSeries s = ZeroSeries(30);
  Set(s, 15, "static_alarm_psi", 1);  // t = 1.5, onset 1.0: δ = 0.5
  Set(s, 25, "alarm_psi", 1);         // t = 2.5: δ = 1.5
  Set(s, 5, "alarm_V", 1);
  Set(s, 5, "monitor_active", 0);     // an alarm where the monitor is off: not a false alarm
  std::vector<bool> active;
  for (double a : s.Column(Signal::kMonitorActive)) active.push_back(a > 0.5);
  for (AlarmFamily fam : kAlarmFamilies) {
    const AlarmOutcome rule = EvaluateRule(s, fam, 1.0);
    const DetectionResult direct =
        EvaluateDetection(s.Column(Signal::kTime), AnyAlarm(s, fam), active, 1.0, DetectionParams{});
    EXPECT_EQ(rule.alarm_before_onset, direct.alarms.alarm_before_onset) << ToString(fam);
    EXPECT_NEAR(rule.delay_s, direct.detection_delay_s, 1e-12) << ToString(fam);
    for (double w : {0.4, 0.5, 1.0, 1.5, 5.0})
      EXPECT_EQ(DetectedWithin(rule, w), ScoreRun(direct.alarms, w) == RunVerdict::kDetected) << w;
  }
  EXPECT_TRUE(DetectedWithin(EvaluateRule(s, AlarmFamily::kStatic, 1.0), 0.5));
  EXPECT_FALSE(DetectedWithin(EvaluateRule(s, AlarmFamily::kAdaptive, 1.0), 1.0));
  EXPECT_TRUE(DetectedWithin(EvaluateRule(s, AlarmFamily::kAdaptive, 1.0), 1.5));
}

TEST(AlarmRule, RefusesASeriesWithoutTheMonitorBlock) {
  TimeSeries s;
  for (const SignalColumn& c : SignalColumns(true, false)) s.AddColumn(c.name, c.unit);
  s.AppendRow();
  EXPECT_THROW(AnyAlarm(s, AlarmFamily::kAdaptive), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
