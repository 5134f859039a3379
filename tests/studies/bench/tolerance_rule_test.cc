// The tolerance rule of `roverhm bench --tolerance` and its scoring helpers, on synthetic
// tables and series (no mission is simulated here; tests/studies/runs/ runs a small ensemble):
//   * RecommendRtol picks the loosest candidate that meets both the identical-share and the
//     health-error bounds, at and around the bounds, whatever the row order;
//   * AlarmColumns finds every alarm_* / static_alarm_* column of the monitor block from the
//     schema (no list of names here), and FirstAlarmSamples scores only active samples;
//   * the README section is replaced in place, or appended;
//   * restart-policy candidates ("on-jump:10") parse, print back and refuse bad spellings.
#include "studies/bench/tolerance_study.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/signals.h"

namespace roverhm {
namespace {

ToleranceRow Row(double rtol, long identical, long runs, double h_error) {
  ToleranceRow r;
  r.rtol = rtol;
  r.identical = identical;
  r.runs = runs;
  r.max_error_H = h_error;
  return r;
}

TEST(BenchToleranceRule, PicksTheLoosestPassingCandidate) {
  // 1e-3 fails on first alarms (199/200 = 99.0 %), 3e-4 passes both, 1e-4 passes both.
  const std::vector<ToleranceRow> rows = {Row(1e-3, 198, 200, 1e-4), Row(3e-4, 200, 200, 5e-4),
                                          Row(1e-4, 200, 200, 1e-5), Row(1e-6, 200, 200, 1e-7)};
  ASSERT_TRUE(RecommendRtol(rows).has_value());
  EXPECT_EQ(*RecommendRtol(rows), 3e-4);
}

TEST(BenchToleranceRule, HealthErrorBoundDecides) {
  const std::vector<ToleranceRow> rows = {Row(1e-3, 200, 200, 2e-3), Row(1e-4, 200, 200, 1e-3),
                                          Row(1e-5, 200, 200, 1e-6)};
  EXPECT_EQ(*RecommendRtol(rows), 1e-4);  // 1e-3 exactly at the bound passes
  ToleranceRule strict;
  strict.max_health_error = 1e-4;
  EXPECT_EQ(*RecommendRtol(rows, strict), 1e-5);
}

TEST(BenchToleranceRule, ShareBoundIsInclusiveAndOrderFree) {
  // 199/200 = 99.5 % exactly passes; 398/400 = 99.5 % too; 397/400 = 99.25 % does not.
  EXPECT_EQ(*RecommendRtol({Row(1e-5, 200, 200, 0), Row(1e-3, 199, 200, 0)}), 1e-3);
  EXPECT_EQ(*RecommendRtol({Row(1e-5, 400, 400, 0), Row(3e-4, 398, 400, 0)}), 3e-4);
  EXPECT_EQ(*RecommendRtol({Row(3e-4, 397, 400, 0), Row(1e-5, 400, 400, 0)}), 1e-5);
}

TEST(BenchToleranceRule, NothingQualifies) {
  EXPECT_FALSE(RecommendRtol({}).has_value());
  EXPECT_FALSE(RecommendRtol({Row(1e-3, 150, 200, 0), Row(1e-4, 200, 200, 0.5)}).has_value());
  EXPECT_FALSE(RecommendRtol({Row(1e-4, 200, 200, NAN)}).has_value());  // a NaN error fails
  EXPECT_FALSE(RecommendRtol({Row(1e-4, 0, 0, 0)}).has_value());        // no runs: no evidence
}

// A series with every column of the rover + observer + monitor layout: zeros, the monitor
// active, except `cells` = {(sample, column name, value)}.
struct Cell {
  long sample;
  const char* column;
  double value;
};
TimeSeries FullSeries(long rows, const std::vector<Cell>& cells = {}) {
  TimeSeries s;
  for (const SignalColumn& c : SignalColumns(true, true)) s.AddColumn(c.name, c.unit);
  const int active = s.Find(Signal::kMonitorActive);
  for (long k = 0; k < rows; ++k) {
    double* row = s.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) row[c] = 0.0;
    row[active] = 1.0;
    for (const Cell& cell : cells)
      if (cell.sample == k) row[s.Find(cell.column)] = cell.value;
  }
  return s;
}

TEST(BenchToleranceAlarms, EveryMonitorAlarmColumnOfTheSchema) {
  const TimeSeries s = FullSeries(1);
  const std::vector<std::string> cols = AlarmColumns(s);
  // Independent count from the schema table: monitor rows named alarm_* / static_alarm_*.
  size_t expected = 0;
  for (const SignalSpec& spec : kSignals) {
    const std::string n = spec.name;
    if (spec.block == SignalBlock::kMonitor && (n.rfind("alarm_", 0) == 0 || n.rfind("static_alarm_", 0) == 0))
      expected += spec.per_wheel ? kWheelCount : 1;
  }
  EXPECT_EQ(cols.size(), expected);
  for (const char* n : {"alarm_psi", "static_alarm_psi", "alarm_V", "static_alarm_V"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), n), cols.end()) << n;
  for (const std::string& c : cols)
    EXPECT_TRUE(c.rfind("alarm_", 0) == 0 || c.rfind("static_alarm_", 0) == 0) << c;
  // Thresholds and residuals are not alarms.
  EXPECT_EQ(std::find(cols.begin(), cols.end(), "threshold_psi"), cols.end());
}

TEST(BenchToleranceAlarms, AbsentColumnsAreNotListed) {
  TimeSeries s;
  s.AddColumn("t", "s");
  s.AddColumn("alarm_psi", "");
  s.AddColumn("monitor_active", "");
  EXPECT_EQ(AlarmColumns(s), std::vector<std::string>{"alarm_psi"});
  TimeSeries plant;  // the rover block alone: no monitor, no alarm columns
  for (const SignalColumn& c : SignalColumns(false, false)) plant.AddColumn(c.name, c.unit);
  EXPECT_TRUE(AlarmColumns(plant).empty());
}

TEST(BenchToleranceAlarms, FirstAlarmCountsOnlyActiveSamples) {
  // Monitor inactive at samples 0-2; alarm_psi at 2 (inactive) and 5; static_alarm_V at 7.
  const TimeSeries s = FullSeries(10, {{0, "monitor_active", 0.0},
                                       {1, "monitor_active", 0.0},
                                       {2, "monitor_active", 0.0},
                                       {2, "alarm_psi", 1.0},
                                       {5, "alarm_psi", 1.0},
                                       {7, "static_alarm_V", 1.0}});
  const std::vector<long> first =
      FirstAlarmSamples(s, {"alarm_psi", "static_alarm_V", "alarm_V", "no_such_column"});
  EXPECT_EQ(first, (std::vector<long>{5, 7, -1, -1}));
}

TEST(BenchToleranceReadme, SectionReplacedInPlaceOrAppended) {
  const std::string a = std::string(kToleranceSectionBegin) + "\nold\n" + kToleranceSectionEnd + "\n";
  const std::string b = std::string(kToleranceSectionBegin) + "\nnew\n" + kToleranceSectionEnd + "\n";
  EXPECT_EQ(ReplaceToleranceSection("# Bench\n\nintro\n\n" + a + "\n## After\n", b),
            "# Bench\n\nintro\n\n" + b + "\n## After\n");
  EXPECT_EQ(ReplaceToleranceSection("# Bench\nintro", b), "# Bench\nintro\n\n" + b);
  EXPECT_EQ(ReplaceToleranceSection("", b), b);
  // Replacing twice is the same as once.
  const std::string once = ReplaceToleranceSection("# Bench\n", b);
  EXPECT_EQ(ReplaceToleranceSection(once, b), once);
}

TEST(BenchToleranceRestarts, CandidatesParseAndPrintBack) {
  EXPECT_EQ(ParseRestartCandidate("every-sample").policy, RestartPolicy::kEverySample);
  const RestartOptions d = ParseRestartCandidate("on-jump");
  EXPECT_EQ(d.policy, RestartPolicy::kOnJump);
  EXPECT_EQ(d.jump_bound, RestartOptions{}.jump_bound);
  const RestartOptions b = ParseRestartCandidate("on-jump:10");
  EXPECT_EQ(b.jump_bound, 10.0);
  EXPECT_EQ(RestartCandidateText(b), "on-jump:10");
  EXPECT_EQ(RestartCandidateText(RestartOptions{}), "every-sample");
  for (const char* bad : {"never", "on-jump:", "on-jump:x", "on-jump:-1", "every-sample:3", "on-jump:1e9x"})
    EXPECT_THROW(ParseRestartCandidate(bad), std::invalid_argument) << bad;
}

TEST(BenchToleranceOptions, ValidateNamesTheField) {
  ToleranceStudyOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.duration_s = 15.0;  // not after the latest onset
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = ToleranceStudyOptions{};
  o.rtols = {1e-3, 0.0};
  try {
    o.Validate();
    FAIL() << "rtol 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rtols"), std::string::npos) << e.what();
  }
  o = ToleranceStudyOptions{};
  o.restarts.clear();
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
