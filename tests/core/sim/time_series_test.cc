// TimeSeries CSV: round trip, and every malformed input named by source, line and column.
#include "core/sim/time_series.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace roverhm {
namespace {

// The message of the std::invalid_argument FromCsv throws for `text` ("" if none).
std::string CsvError(const std::string& text) {
  try {
    TimeSeries::FromCsv(text, "log.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TimeSeriesCsv, RoundTripsNamesUnitsAndNonFiniteValues) {
  TimeSeries s;
  s.AddColumn("t", "s");
  s.AddColumn("flag", "");
  double* row = s.AppendRow();
  row[0] = 0.02;
  row[1] = NAN;
  const TimeSeries back = TimeSeries::FromCsv(s.ToCsv(), "mem.csv");
  EXPECT_EQ(back.names(), s.names());
  EXPECT_EQ(back.units(), s.units());
  ASSERT_EQ(back.RowCount(), 1);
  EXPECT_EQ(back.At(0, 0), 0.02);
  EXPECT_TRUE(std::isnan(back.At(0, 1)));
  EXPECT_EQ(s.ToCsv(), "t [s],flag\n0.02,nan\n");
}

TEST(TimeSeriesCsv, WritesEachValueAsPrintfPercentNineG) {
  // The committed timeseries.csv files and the tests' reference values are %.9g text.
  const double values[] = {0.0, -0.0, 1e-5, -2.5e-300, 5e-324, 123456789.0, 1234567890.0,
                           0.1, 1.0 / 3.0, -7.25e12, INFINITY, -INFINITY, NAN};
  TimeSeries s;
  s.AddColumn("v", "");
  s.ReserveRows(3);  // fewer than appended: reserving is only a capacity hint
  std::string expected = "v\n";
  for (double v : values) {
    s.AppendRow()[0] = v;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    expected += std::string(buf) + "\n";
  }
  EXPECT_EQ(s.ToCsv(), expected);
}

TEST(TimeSeriesCsv, ReadsSchemaSignalsByIdAndToleratesSpaces) {
  const TimeSeries s = TimeSeries::FromCsv("t [s], R_psi [rad]\r\n0, 0.5\r\n\r\n0.02 ,-0.25\n", "x.csv");
  EXPECT_EQ(s.Column(Signal::kHeadingResidual), (std::vector<double>{0.5, -0.25}));
  EXPECT_EQ(s.units()[1], "rad");
  EXPECT_LT(s.Find(Signal::kHealth), 0);
  EXPECT_THROW(s.Column(Signal::kHealth), std::invalid_argument);
}

TEST(TimeSeriesCsv, EmptyCellIsNamedAsSuch) {
  const std::string m = CsvError("t [s],v_left [V]\n0,1\n0.02,\n");
  EXPECT_EQ(m, "log.csv: line 3, column 'v_left': empty cell (expected a number; nan marks a "
               "missing value)");
}

TEST(TimeSeriesCsv, NonNumericCellQuotesTheText) {
  const std::string m = CsvError("t [s],v_left [V]\n0,1\n0.02,12 V\n");
  EXPECT_EQ(m, "log.csv: line 3, column 'v_left': '12 V' is not a number");
}

TEST(TimeSeriesCsv, WrongFieldCountNamesTheLineAndTheColumn) {
  EXPECT_EQ(CsvError("t [s],a,b\n0,1\n"),
            "log.csv: line 2: 2 fields, the header has 3 (missing from column 'b' on)");
  EXPECT_EQ(CsvError("t [s],a\n0,1,2\n"),
            "log.csv: line 2: 3 fields, the header has 2 (extra after the last column 'a')");
}

TEST(TimeSeriesCsv, MalformedHeaderIsNamed) {
  EXPECT_EQ(CsvError(""), "log.csv: empty file (expected a CSV header \"name [unit],...\")");
  EXPECT_EQ(CsvError("t [s],,x\n"),
            "log.csv: line 1, column 2: empty column name (expected \"name [unit]\" or \"name\")");
  EXPECT_EQ(CsvError("t [s],x,x [m]\n"), "log.csv: line 1: duplicate column 'x'");
}

}  // namespace
}  // namespace roverhm
