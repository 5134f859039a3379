// ReadTelemetryLog (core/sim/telemetry_log.h): every untidy-log class is either handled as
// documented (gaps, a period other than T_s, units, a column mapping) or rejected with an
// error that names the row and the column.
#include "core/sim/telemetry_log.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace roverhm {
namespace {

using ::testing::HasSubstr;

constexpr double kTs = 0.02;

// A log of `n` rows of the rover block (the contract's columns and more), period `period_s`.
TimeSeries MakeLog(int n, double period_s = kTs) {
  TimeSeries s;
  for (const SignalColumn& c : SignalColumns(false, false)) s.AddColumn(c.name, c.unit);
  for (int r = 0; r < n; ++r) {
    double* row = s.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) row[c] = 0.1 * c;
    row[s.Find(Signal::kTime)] = r * period_s;
    row[s.Find(Signal::kTargetIndex)] = 0;
  }
  return s;
}

// The same log with one cell changed (rows count from 1, as in the messages).
TimeSeries WithCell(TimeSeries s, long row, const std::string& column, double v) {
  TimeSeries out;
  for (int c = 0; c < s.ColumnCount(); ++c) out.AddColumn(s.names()[c], s.units()[c]);
  for (long r = 0; r < s.RowCount(); ++r) {
    double* p = out.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) p[c] = s.At(r, c);
    if (r == row - 1) p[out.Find(column)] = v;
  }
  return out;
}

TelemetryLogOptions Options(int waypoints = -1) {
  TelemetryLogOptions o;
  o.nominal_period_s = kTs;
  o.waypoint_count = waypoints;
  return o;
}

std::string ErrorOf(const TimeSeries& s, const TelemetryColumnMap& map = {}, const TelemetryLogOptions& o = Options()) {
  try {
    ReadTelemetryLog(s, map, o, "log.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TelemetryLog, TimeSeriesOfRunIsValid) {
  const TelemetryLog log = ReadTelemetryLog(MakeLog(50), {}, Options(), "log.csv");
  EXPECT_EQ(log.t_s.size(), 50u);
  EXPECT_DOUBLE_EQ(log.period_s, kTs);
  EXPECT_EQ(log.grid.dropped_samples, 0);
  EXPECT_TRUE(log.grid.gaps.empty());
  EXPECT_TRUE(log.warnings.empty());
  EXPECT_EQ(log.k.back(), 49);
}

TEST(TelemetryLog, NonMonotonicTimeNamesRowAndColumn) {
  const std::string e = ErrorOf(WithCell(MakeLog(20), 7, "t", 0.05));
  EXPECT_THAT(e, HasSubstr("row 7, column 't'"));
  EXPECT_THAT(e, HasSubstr("not after"));
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 7, "t", 5 * kTs)), HasSubstr("row 7, column 't'"));  // repeated
}

TEST(TelemetryLog, NanCellNamesRowAndColumn) {
  const std::string e = ErrorOf(WithCell(MakeLog(20), 4, "heading_meas", NAN));
  EXPECT_THAT(e, HasSubstr("row 4, column 'heading_meas'"));
  EXPECT_THAT(e, HasSubstr("NaN"));
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 12, "current_meas_rear-right", INFINITY)),
              HasSubstr("row 12, column 'current_meas_rear-right'"));
  // A NaN in a column the monitor does not read is no error.
  EXPECT_EQ(ErrorOf(WithCell(MakeLog(20), 4, "roll", NAN)), "(accepted)");
}

TEST(TelemetryLog, TwoRowsOnOneInstantNameTheRow) {
  // Row 9 0.3 T after row 8: both would be sample 7 (jitter beyond ±25 % of the period).
  const std::string e = ErrorOf(WithCell(MakeLog(20), 9, "t", 7 * kTs + 0.3 * kTs));
  EXPECT_THAT(e, HasSubstr("row 9, column 't'"));
  EXPECT_THAT(e, HasSubstr("one sample instant"));
}

TEST(TelemetryLog, MissingColumnAndBadUnitAreNamed) {
  TimeSeries s;
  s.AddColumn("t", "s");
  s.AppendRow()[0] = 0;
  s.AppendRow()[0] = kTs;
  EXPECT_THAT(ErrorOf(s), HasSubstr("no column 'heading_meas'"));
  TelemetryColumnMap map;
  map.units["speed_meas"] = "mph";
  EXPECT_THAT(ErrorOf(MakeLog(5), map), HasSubstr("'speed_meas'"));
  EXPECT_THAT(ErrorOf(MakeLog(5), map), HasSubstr("expected m/s or km/h"));
  TelemetryColumnMap unknown;
  unknown.columns["heading"] = "h";
  EXPECT_THAT(ErrorOf(MakeLog(5), unknown), HasSubstr("log.columns.heading"));
}

TEST(TelemetryLog, DroppedSamplesAreBridged) {
  // Rows 0..29 at T_s with rows 10, 11, 12 and 20 removed: four dropped samples in two runs,
  // both no longer than log.gap_s (0.1 s): bridged, no gap.
  const TimeSeries full = MakeLog(30);
  TimeSeries s;
  for (int c = 0; c < full.ColumnCount(); ++c) s.AddColumn(full.names()[c], full.units()[c]);
  for (long r = 0; r < full.RowCount(); ++r) {
    if (r == 10 || r == 11 || r == 12 || r == 20) continue;
    double* p = s.AppendRow();
    for (int c = 0; c < full.ColumnCount(); ++c) p[c] = full.At(r, c);
  }
  const TelemetryLog log = ReadTelemetryLog(s, {}, Options(), "log.csv");
  EXPECT_EQ(log.grid.dropped_samples, 4);
  EXPECT_TRUE(log.grid.gaps.empty());
  EXPECT_EQ(log.k[10], 13);
  EXPECT_EQ(log.k.back(), 29);
  // Dropped samples do not blank the monitor.
  EXPECT_EQ(std::count(log.grid.instants.begin(), log.grid.instants.end(), LogInstant::kMonitored), 30);
  EXPECT_TRUE(log.grid.blanks.empty());
}

TEST(TelemetryLog, OtherPeriodWarnsAndIsUsed) {
  const TelemetryLog log = ReadTelemetryLog(MakeLog(40, 0.05), {}, Options(), "log.csv");
  EXPECT_NEAR(log.period_s, 0.05, 1e-12);
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_THAT(log.warnings[0], HasSubstr("0.05"));
}

TEST(TelemetryLog, MappedColumnsAndDegrees) {
  TimeSeries s = MakeLog(5);
  TimeSeries renamed;
  for (int c = 0; c < s.ColumnCount(); ++c)
    renamed.AddColumn(s.names()[c] == "heading_meas" ? "psi_deg" : s.names()[c],
                      s.names()[c] == "heading_meas" ? "deg" : s.units()[c]);
  for (long r = 0; r < s.RowCount(); ++r) {
    double* p = renamed.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) p[c] = s.At(r, c);
    p[renamed.Find("psi_deg")] = 90.0;
  }
  TelemetryColumnMap map;
  map.columns["heading_meas"] = "psi_deg";
  const TelemetryLog log = ReadTelemetryLog(renamed, map, Options(), "log.csv");
  EXPECT_NEAR(log.real[2].measurement.heading_rad, M_PI / 2, 1e-12);  // header unit deg
  map.units["heading_meas"] = "rad";  // the map's unit overrides the header's
  EXPECT_NEAR(ReadTelemetryLog(renamed, map, Options(), "log.csv").real[2].measurement.heading_rad, 90.0, 1e-12);
}

// The times of MakeLog(n) with row r moved by offset(r) and the rows in `drop` left out.
TimeSeries Retimed(int n, const std::function<double(int)>& offset, const std::vector<int>& drop = {}) {
  const TimeSeries full = MakeLog(n);
  TimeSeries s;
  for (int c = 0; c < full.ColumnCount(); ++c) s.AddColumn(full.names()[c], full.units()[c]);
  const int t = full.Find(Signal::kTime);
  for (long r = 0; r < full.RowCount(); ++r) {
    if (std::find(drop.begin(), drop.end(), static_cast<int>(r)) != drop.end()) continue;
    double* p = s.AppendRow();
    for (int c = 0; c < full.ColumnCount(); ++c) p[c] = full.At(r, c);
    p[t] += offset(static_cast<int>(r));
  }
  return s;
}

TEST(TelemetryLog, TenPercentJitterIsSnappedToTheGrid) {
  // ±10 % of T on every row but the first, alternating: every row on its own instant, the
  // monitor at the configured period, no warning.
  const TelemetryLog log =
      ReadTelemetryLog(Retimed(200, [](int r) { return r == 0 ? 0.0 : (r % 2 ? 0.1 : -0.1) * kTs; }), {}, Options(), "j.csv");
  EXPECT_DOUBLE_EQ(log.period_s, kTs);
  EXPECT_TRUE(log.warnings.empty());
  for (size_t r = 0; r < log.k.size(); ++r) EXPECT_EQ(log.k[r], static_cast<long>(r));
  // Measured on the fitted clock, which the alternating jitter shifts by ~1e-9 s a period.
  EXPECT_NEAR(log.grid.max_offset_s, 0.1 * kTs, 1e-6);
}

TEST(TelemetryLog, JitterAndDroppedRowsDoNotDriftOverALongLog) {
  // ±3 ms (±15 % of T) pseudo-random jitter and 3 % dropped rows over 9000 rows (3 minutes):
  // the median interval is biased by the dropped rows, the fitted clock is not, and every row
  // keeps its instant (the log that was refused with "interval ... less than half the period").
  std::vector<int> drop;
  for (int r = 1; r < 8999; ++r)
    if ((r * 7919) % 100 < 3) drop.push_back(r);
  auto jitter = [](int r) { return r == 0 ? 0.0 : 0.003 * std::sin(12.9898 * r); };
  const TelemetryLog log = ReadTelemetryLog(Retimed(9000, jitter, drop), {}, Options(), "long.csv");
  EXPECT_DOUBLE_EQ(log.period_s, kTs);
  EXPECT_EQ(log.LastSample(), 8999);
  EXPECT_EQ(log.grid.dropped_samples, static_cast<long>(drop.size()));
  for (size_t r = 0; r < log.k.size(); ++r)
    ASSERT_NEAR(log.t_s[r], log.grid.TimeOf(log.k[r]), 0.003 + 1e-9) << "row " << r + 1;
}

TEST(TelemetryLog, EpochClockIsTheReference) {
  const TelemetryLog log = ReadTelemetryLog(Retimed(50, [](int) { return 1.7e9; }), {}, Options(), "e.csv");
  EXPECT_DOUBLE_EQ(log.t0_s, 1.7e9);
  EXPECT_DOUBLE_EQ(log.period_s, kTs);
  EXPECT_EQ(log.LastSample(), 49);
}

TEST(TelemetryLog, LongGapsAreListedAndBlankTheMonitor) {
  // Rows 20..29 missing: a 0.22 s interval, longer than log.gap_s = 0.1 s.
  std::vector<int> drop;
  for (int r = 20; r < 30; ++r) drop.push_back(r);
  const TelemetryLog log = ReadTelemetryLog(Retimed(200, [](int) { return 0.0; }, drop), {}, Options(), "g.csv");
  ASSERT_EQ(log.grid.gaps.size(), 1u);
  const LogGap& g = log.grid.gaps[0];
  EXPECT_EQ(g.first_sample, 20);
  EXPECT_EQ(g.samples, 10);
  EXPECT_EQ(g.row_before, 20);
  EXPECT_NEAR(g.DurationS(), 11 * kTs, 1e-12);
  EXPECT_EQ(log.grid.dropped_samples, 0);
  // Instants 20..29 the gap, 30 (the row after it) the restart, then N = ceil(2 s / 0.02 s) = 100
  // samples from the restart the monitor is blanked: it resumes at instant 130, t = 2.6 s.
  for (long k = 0; k < log.grid.Samples(); ++k) {
    const LogInstant expected = k < 20    ? LogInstant::kMonitored
                                : k < 30  ? LogInstant::kGap
                                : k == 30 ? LogInstant::kRestart
                                : k < 130 ? LogInstant::kReconverging
                                          : LogInstant::kMonitored;
    ASSERT_EQ(log.grid.instants[k], expected) << k;
  }
  ASSERT_EQ(log.grid.blanks.size(), 1u);
  const LogBlank& b = log.grid.blanks[0];
  EXPECT_EQ(b.first_sample, 20);
  EXPECT_EQ(b.resume_sample, 130);
  EXPECT_EQ(b.gaps, 1);
  EXPECT_TRUE(b.resumed);
  EXPECT_NEAR(b.t_start_s, 20 * kTs, 1e-12);
  EXPECT_NEAR(b.t_resume_s, 130 * kTs, 1e-12);
  EXPECT_EQ(log.grid.BlankedSamples(), 110);
  // With log.gap_s raised, the same rows are dropped samples, bridged.
  TelemetryLogOptions wide = Options();
  wide.gap_s = 0.5;
  EXPECT_TRUE(ReadTelemetryLog(Retimed(60, [](int) { return 0.0; }, drop), {}, wide, "g.csv").grid.gaps.empty());
}

TEST(TelemetryLog, BlanksMergeAndMayRunToTheEnd) {
  // Gaps at rows 20..29 and 60..69 of 150 with log.reconverge_s = 0.5 s (N = 25): the first
  // blank would end at instant 55, so the second gap (from instant 60) is a blank of its own,
  // 60 .. 70 + 25 = 95. With reconverge_s = 1 s (N = 50) the first reaches instant 80, past the
  // second gap's start: one merged blank 20 .. 120 over two gaps. A gap 10 rows before the end
  // blanks to the end of the log (resumed false).
  std::vector<int> drop;
  for (int r = 20; r < 30; ++r) drop.push_back(r);
  for (int r = 60; r < 70; ++r) drop.push_back(r);
  TelemetryLogOptions o = Options();
  o.reconverge_s = 0.5;
  LogGrid g = ReadTelemetryLog(Retimed(150, [](int) { return 0.0; }, drop), {}, o, "g.csv").grid;
  ASSERT_EQ(g.blanks.size(), 2u);
  EXPECT_EQ(g.blanks[0].first_sample, 20);
  EXPECT_EQ(g.blanks[0].resume_sample, 55);
  EXPECT_EQ(g.blanks[1].first_sample, 60);
  EXPECT_EQ(g.blanks[1].resume_sample, 95);
  o.reconverge_s = 1.0;
  g = ReadTelemetryLog(Retimed(150, [](int) { return 0.0; }, drop), {}, o, "g.csv").grid;
  ASSERT_EQ(g.blanks.size(), 1u);
  EXPECT_EQ(g.blanks[0].first_sample, 20);
  EXPECT_EQ(g.blanks[0].resume_sample, 120);
  EXPECT_EQ(g.blanks[0].gaps, 2);
  EXPECT_EQ(g.instants[70], LogInstant::kRestart);  // the second gap restarts the monitor again
  EXPECT_EQ(g.instants[69], LogInstant::kGap);      // its gap overwrote the first re-convergence
  std::vector<int> late;
  for (int r = 130; r < 140; ++r) late.push_back(r);
  g = ReadTelemetryLog(Retimed(150, [](int) { return 0.0; }, late), {}, Options(), "g.csv").grid;
  ASSERT_EQ(g.blanks.size(), 1u);
  EXPECT_EQ(g.blanks[0].resume_sample, g.Samples());
  EXPECT_FALSE(g.blanks[0].resumed);
  // The re-convergence time is a positive time.
  o.reconverge_s = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("log.reconverge_s"));
  }
}

TEST(TelemetryLog, AGapCannotExpandIntoMillionsOfSamples) {
  // The last row 5·10^4 s after the others: beyond log.max_gap_s, an error naming the row,
  // before any instant is allocated.
  const std::string e = ErrorOf(WithCell(MakeLog(20), 20, "t", 5e4));
  EXPECT_THAT(e, HasSubstr("row 20, column 't'"));
  EXPECT_THAT(e, HasSubstr("log.max_gap_s"));
  // With max_gap_s raised, the span is bounded by kMaxLogSamples.
  TelemetryLogOptions o = Options();
  o.max_gap_s = 86400;
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 20, "t", 5e4), {}, o), HasSubstr("more than the limit of 1000000"));
}

TEST(TelemetryLog, TargetIndexIsRangeCheckedBeforeTheCast) {
  // 2^31 used to wrap to a negative int (and segfault); an index beyond the mission's
  // waypoints used to switch the monitor off. Both name the row.
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 5, "target_index", 2147483648.0)),
              HasSubstr("row 5, column 'target_index': target_index = 2147483648 is not an integer"));
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 6, "target_index", 4), {}, Options(3)),
              HasSubstr("row 6, column 'target_index': target_index = 4 is not an integer in 0 .. 3"));
  EXPECT_EQ(ErrorOf(WithCell(MakeLog(20), 6, "target_index", 3), {}, Options(3)), "(accepted)");  // complete
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 7, "target_index", 1.5)), HasSubstr("row 7"));
  EXPECT_THAT(ErrorOf(WithCell(MakeLog(20), 8, "target_index", -1)), HasSubstr("row 8"));
}

TEST(TelemetryLog, SpeedInKilometresPerHourIsConverted) {
  TimeSeries s = MakeLog(5);
  TimeSeries kmh;
  for (int c = 0; c < s.ColumnCount(); ++c)
    kmh.AddColumn(s.names()[c], s.names()[c] == "speed_meas" ? "km/h" : s.units()[c]);
  for (long r = 0; r < s.RowCount(); ++r) {
    double* p = kmh.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) p[c] = s.At(r, c);
    p[kmh.Find("speed_meas")] = 3.6;
  }
  EXPECT_NEAR(ReadTelemetryLog(kmh, {}, Options(), "k.csv").real[1].measurement.speed_m_s, 1.0, 1e-15);
}

TEST(TelemetryLog, OnlyRegularFilesOfBoundedSizeAreRead) {
  EXPECT_THAT([] { LoadTelemetryCsv("/dev/zero"); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not a regular file")));
  EXPECT_THAT([] { LoadTelemetryCsv("/"); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("is a directory")));
  EXPECT_THAT([] { LoadTelemetryCsv("/no/such/log.csv"); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("no such file")));
}

TEST(TelemetryLog, GapOptionsAreValidated) {
  TelemetryLogOptions o = Options();
  o.gap_s = -1;
  EXPECT_THAT(ErrorOf(MakeLog(5), {}, o), HasSubstr("log.gap_s"));
  o = Options();
  o.max_gap_s = 0.01;
  EXPECT_THAT(ErrorOf(MakeLog(5), {}, o), HasSubstr("log.max_gap_s"));
}

}  // namespace
}  // namespace roverhm
