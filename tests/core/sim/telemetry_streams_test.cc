// MergeTelemetryStreams (core/sim/telemetry_streams.h): timed streams at their own rates on the
// rows of the clock stream, by the CSV grid rule — held, decimated, started where every stream
// has published, gaps of a stream left as gaps of the log, and the errors naming the stream.
#include "core/sim/telemetry_streams.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace roverhm {
namespace {

using ::testing::HasSubstr;

// One column `name` whose value is the message's index, messages at t0 + i·period (+ jitter).
TelemetryStream Counter(const std::string& name, double t0, double period, int count,
                        const std::vector<double>& jitter = {}) {
  TelemetryStream s;
  s.label = "stream " + name;
  s.columns = {name};
  s.units = {""};
  for (int i = 0; i < count; ++i) {
    s.t_s.push_back(t0 + period * i + (jitter.empty() ? 0.0 : jitter[static_cast<size_t>(i) % jitter.size()]));
    s.values.push_back(i);
  }
  return s;
}

TelemetryLogOptions Grid() {
  TelemetryLogOptions o;
  o.nominal_period_s = 0.02;
  return o;
}

std::string Error(const std::vector<TelemetryStream>& streams, const TelemetryLogOptions& o = Grid()) {
  try {
    MergeTelemetryStreams(streams, 0, o, "b.bag");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(MergeTelemetryStreams, TheClockAloneIsItsOwnRows) {
  const MergedTelemetry m = MergeTelemetryStreams({Counter("a", 7.0, 0.02, 50)}, 0, Grid(), "b.bag");
  EXPECT_EQ(m.series.names(), (std::vector<std::string>{"t", "a"}));
  ASSERT_EQ(m.series.RowCount(), 50);
  for (long r = 0; r < 50; ++r) {
    EXPECT_DOUBLE_EQ(m.series.At(r, 0), 7.0 + 0.02 * static_cast<double>(r));
    EXPECT_EQ(m.series.At(r, 1), static_cast<double>(r));
  }
  EXPECT_EQ(m.skipped_leading_rows, 0);
  ASSERT_EQ(m.streams.size(), 1u);
  EXPECT_EQ(m.streams[0].messages, 50);
}

// A stream with ±4 ms latency jitter against the clock (less than T/2) gives the message of the
// row's own instant: nearest-instant snapping, as for CSV rows.
TEST(MergeTelemetryStreams, AJitteredStreamAtTheClocksRateGivesTheRowsMessage) {
  const MergedTelemetry m = MergeTelemetryStreams(
      {Counter("clock", 0.5, 0.02, 100), Counter("b", 0.5, 0.02, 100, {0.004, -0.004, 0.0, 0.003})}, 0, Grid(), "b.bag");
  ASSERT_EQ(m.series.RowCount(), 100);  // b's message i is on instant round(i + jitter/T) = i
  const auto b = m.series.Column("b");
  for (size_t r = 0; r < b.size(); ++r) EXPECT_EQ(b[r], static_cast<double>(r)) << "row " << r;
}

TEST(MergeTelemetryStreams, ASlowerStreamIsHeldAFasterOneGivesItsNewestMessageOfTheInstant) {
  const MergedTelemetry m = MergeTelemetryStreams(
      {Counter("clock", 0.0, 0.02, 60), Counter("slow", 0.0, 0.06, 20), Counter("fast", 0.0013, 0.005, 240)}, 0,
      Grid(), "b.bag");
  ASSERT_EQ(m.series.RowCount(), 60);
  const auto slow = m.series.Column("slow"), fast = m.series.Column("fast");
  for (size_t r = 0; r < 60; ++r) {
    EXPECT_EQ(slow[r], std::floor(static_cast<double>(r) / 3.0)) << "row " << r;  // message m on instant 3m
    // fast message j at 0.0013 + 0.005 j is on instant round(0.065 + j/4): the newest on or
    // before instant r is j = 4r + 1.
    EXPECT_EQ(fast[r], 4.0 * static_cast<double>(r) + 1) << "row " << r;
  }
}

TEST(MergeTelemetryStreams, TheLogStartsWhereEveryStreamHasPublished) {
  const MergedTelemetry m =
      MergeTelemetryStreams({Counter("clock", 10.0, 0.02, 100), Counter("late", 10.5, 0.02, 75)}, 0, Grid(), "b.bag");
  EXPECT_EQ(m.skipped_leading_rows, 25);
  EXPECT_DOUBLE_EQ(m.series.At(0, 0), 10.5);  // t_0: the first clock message used
  EXPECT_EQ(m.series.RowCount(), 75);
  EXPECT_EQ(m.series.Column("late")[0], 0.0);
}

TEST(MergeTelemetryStreams, AStreamDropoutWithinGapSIsHeldALongerOneIsAGap) {
  TelemetryStream imu = Counter("imu", 0.0, 0.02, 200);
  // Messages 50..53 missing (a dropout of 0.1 s = gap_s: held) and 100..109 (0.22 s: a gap).
  TelemetryStream sparse;
  sparse.label = imu.label;
  sparse.columns = imu.columns;
  sparse.units = imu.units;
  for (size_t i = 0; i < imu.t_s.size(); ++i) {
    if ((i >= 50 && i < 54) || (i >= 100 && i < 110)) continue;
    sparse.t_s.push_back(imu.t_s[i]);
    sparse.values.push_back(imu.values[i]);
  }
  const MergedTelemetry m = MergeTelemetryStreams({Counter("clock", 0.0, 0.02, 200), sparse}, 0, Grid(), "b.bag");
  ASSERT_EQ(m.stream_gaps.size(), 1u);
  EXPECT_EQ(m.stream_gaps[0].rows_removed, 10);
  EXPECT_DOUBLE_EQ(m.stream_gaps[0].t_before_s, 99 * 0.02);
  EXPECT_DOUBLE_EQ(m.stream_gaps[0].t_after_s, 110 * 0.02);
  EXPECT_EQ(m.series.RowCount(), 190);
  const auto v = m.series.Column("imu");
  EXPECT_EQ(v[52], 49.0);  // held over the short dropout
  const LogGrid g = MakeLogGrid(m.series.Column("t"), Grid(), "b.bag");
  ASSERT_EQ(g.gaps.size(), 1u);  // the log has the gap where the stream had it
  EXPECT_EQ(g.gaps[0].first_sample, 100);
  EXPECT_EQ(g.gaps[0].samples, 10);
  EXPECT_EQ(g.dropped_samples, 0);
}

TEST(MergeTelemetryStreams, AStreamThatEndsEarlyCutsTheLogWithAWarning) {
  const MergedTelemetry m =
      MergeTelemetryStreams({Counter("clock", 0.0, 0.02, 100), Counter("short", 0.0, 0.02, 60)}, 0, Grid(), "b.bag");
  EXPECT_EQ(m.series.RowCount(), 65);  // rows up to 0.1 s after its last message are held
  EXPECT_EQ(m.removed_trailing_rows, 35);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_THAT(m.warnings[0], HasSubstr("stream short ends at t = 1.18 s"));
}

TEST(MergeTelemetryStreams, BadStreamsAreNamedWithTheirMessage) {
  TelemetryStream back = Counter("b", 0.0, 0.02, 10);
  back.t_s[4] = back.t_s[3];
  EXPECT_THAT(Error({Counter("clock", 0.0, 0.02, 10), back}),
              HasSubstr("b.bag: stream b: message 5 (t = 0.06 s): time is not after the previous message's"));
  TelemetryStream nan = Counter("b", 0.0, 0.02, 10);
  nan.values[2] = std::nan("");
  EXPECT_THAT(Error({Counter("clock", 0.0, 0.02, 10), nan}), HasSubstr("stream b: message 3 (t = 0.04 s): b is NaN"));
  EXPECT_THAT(Error({Counter("clock", 0.0, 0.02, 10), Counter("b", 0.0, 0.02, 0)}), HasSubstr("stream b: no messages"));
  EXPECT_THAT(Error({Counter("clock", 0.0, 0.02, 10), Counter("b", 5.0, 0.02, 10)}),
              HasSubstr("stream b: its first message (t = 5 s) is after the last message of the clock"));
  EXPECT_THAT(Error({Counter("clock", 10.0, 0.02, 10), Counter("b", 0.0, 0.02, 10)}),
              HasSubstr("stream b: its last message (t = 0.18 s) is more than log.gap_s before"));
  TelemetryStream far = Counter("b", 0.0, 0.02, 10);
  far.t_s.push_back(100.0);
  far.values.push_back(10);
  TelemetryLogOptions o = Grid();
  o.max_gap_s = 50;
  EXPECT_THAT(Error({Counter("clock", 0.0, 0.02, 6000), far}, o),
              HasSubstr("stream b: message 11 (t = 100 s): gap of 99.82 s after the previous message is longer than "
                        "log.max_gap_s = 50 s"));
}

}  // namespace
}  // namespace roverhm
