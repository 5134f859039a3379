// ReadTelemetryLog (core/sim/telemetry_log.h): every untidy-log class is either handled as
// documented (gaps, a period other than T_s, units, a column mapping) or rejected with an
// error that names the row and the column.
#include "core/sim/telemetry_log.h"

#include <cmath>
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

std::string ErrorOf(const TimeSeries& s, const TelemetryColumnMap& map = {}) {
  try {
    ReadTelemetryLog(s, map, kTs, "log.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(TelemetryLog, TimeSeriesOfRunIsValid) {
  const TelemetryLog log = ReadTelemetryLog(MakeLog(50), {}, kTs, "log.csv");
  EXPECT_EQ(log.t_s.size(), 50u);
  EXPECT_DOUBLE_EQ(log.period_s, kTs);
  EXPECT_EQ(log.dropped_samples, 0);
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

TEST(TelemetryLog, IrregularPeriodNamesRow) {
  const std::string e = ErrorOf(WithCell(MakeLog(20), 9, "t", 7 * kTs + 0.3 * kTs));
  EXPECT_THAT(e, HasSubstr("row 9, column 't'"));
  EXPECT_THAT(e, HasSubstr("50 %"));
}

TEST(TelemetryLog, MissingColumnAndBadUnitAreNamed) {
  TimeSeries s;
  s.AddColumn("t", "s");
  s.AppendRow()[0] = 0;
  s.AppendRow()[0] = kTs;
  EXPECT_THAT(ErrorOf(s), HasSubstr("no column 'heading_meas'"));
  TelemetryColumnMap map;
  map.units["speed_meas"] = "km/h";
  EXPECT_THAT(ErrorOf(MakeLog(5), map), HasSubstr("'speed_meas'"));
  EXPECT_THAT(ErrorOf(MakeLog(5), map), HasSubstr("km/h"));
  TelemetryColumnMap unknown;
  unknown.columns["heading"] = "h";
  EXPECT_THAT(ErrorOf(MakeLog(5), unknown), HasSubstr("log.columns.heading"));
}

TEST(TelemetryLog, DroppedSamplesAreGaps) {
  // Rows 0..29 at T_s with rows 10, 11, 12 and 20 removed: two gaps, four dropped samples.
  const TimeSeries full = MakeLog(30);
  TimeSeries s;
  for (int c = 0; c < full.ColumnCount(); ++c) s.AddColumn(full.names()[c], full.units()[c]);
  for (long r = 0; r < full.RowCount(); ++r) {
    if (r == 10 || r == 11 || r == 12 || r == 20) continue;
    double* p = s.AppendRow();
    for (int c = 0; c < full.ColumnCount(); ++c) p[c] = full.At(r, c);
  }
  const TelemetryLog log = ReadTelemetryLog(s, {}, kTs, "log.csv");
  EXPECT_EQ(log.dropped_samples, 4);
  EXPECT_EQ(log.gaps, 2);
  EXPECT_NEAR(log.longest_gap_s, 3 * kTs, 1e-12);
  EXPECT_EQ(log.k[10], 13);
  EXPECT_EQ(log.k.back(), 29);
}

TEST(TelemetryLog, OtherPeriodWarnsAndIsUsed) {
  const TelemetryLog log = ReadTelemetryLog(MakeLog(40, 0.05), {}, kTs, "log.csv");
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
  const TelemetryLog log = ReadTelemetryLog(renamed, map, kTs, "log.csv");
  EXPECT_NEAR(log.real[2].measurement.heading_rad, M_PI / 2, 1e-12);  // header unit deg
  map.units["heading_meas"] = "rad";  // the map's unit overrides the header's
  EXPECT_NEAR(ReadTelemetryLog(renamed, map, kTs, "log.csv").real[2].measurement.heading_rad, 90.0, 1e-12);
}

}  // namespace
}  // namespace roverhm
