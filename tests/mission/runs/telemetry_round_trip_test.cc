// The run → log → monitor round trip (issue 13): the timeseries.csv of a simulated mission,
// read back as a telemetry log and monitored by MonitorTelemetry, gives the same first alarm
// per residual family (within one sample: the observer is integrated without the real rover,
// so CVODE takes other steps) and the same isolation as the run itself — for the closed-loop
// and the open-loop observer, and with 2 % of the rows dropped. The observer is the realistic
// one (onboard map, nominal soil, start from the first row's navigation) in both.
#include "mission/telemetry_runner.h"
#include "tests/mission/runs/shared_terrain.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

constexpr double kOneSample = 0.02 + 1e-9;  // T_s, the agreement asked for

using runs_test::SharedTerrain;
RunConfig FaultyStraight(ObserverMode observer) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kStraight);
  c.mission.duration_s = 20;
  c.observer = observer;
  FaultSpec f;
  f.type = FaultType::kMotorDegradation;
  f.wheel = Wheel::kMiddleLeft;
  f.magnitude = 0.5;
  f.onset_s = 8;
  c.faults.push_back(f);
  return c;
}

TelemetryLogOptions LogOptions(const RunConfig& c) {
  TelemetryLogOptions o;
  o.nominal_period_s = c.sample_period_s;
  o.waypoint_count = static_cast<int>(c.mission.waypoints.size());
  return o;
}

TimeSeries DropRows(const TimeSeries& s, double fraction, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution drop(fraction);
  TimeSeries out;
  for (int c = 0; c < s.ColumnCount(); ++c) out.AddColumn(s.names()[c], s.units()[c]);
  for (long r = 0; r < s.RowCount(); ++r) {
    if (r > 0 && r + 1 < s.RowCount() && drop(rng)) continue;
    double* p = out.AppendRow();
    for (int c = 0; c < s.ColumnCount(); ++c) p[c] = s.At(r, c);
  }
  return out;
}

void ExpectSameVerdict(const RunResult& run, const RunResult& mon, double tolerance_s) {
  for (ResidualFamily f : kResidualFamilies) {
    const DetectionResult& a = run.detection.of(f).adaptive;
    const DetectionResult& b = mon.detection.of(f).adaptive;
    EXPECT_EQ(a.any_alarm, b.any_alarm) << ToString(f);
    if (a.any_alarm && b.any_alarm) {
      EXPECT_NEAR(a.first_alarm_s, b.first_alarm_s, tolerance_s) << ToString(f);
    }
  }
  EXPECT_EQ(run.isolation.Final().fault, mon.isolation.Final().fault);
  EXPECT_EQ(run.isolation.Final().wheel, mon.isolation.Final().wheel);
  EXPECT_EQ(run.isolation.Final().side, mon.isolation.Final().side);
}

class TelemetryRoundTrip : public ::testing::TestWithParam<ObserverMode> {};

TEST_P(TelemetryRoundTrip, SameAlarmsAndIsolationAsTheRun) {
  const RunConfig c = FaultyStraight(GetParam());
  RunOptions o;
  o.terrain = SharedTerrain();
  const RunResult run = RunMission(c, o);
  ASSERT_TRUE(run.ok()) << run.BriefReport();
  ASSERT_TRUE(run.detection.any.adaptive.detected);  // the test compares a detected fault
  ASSERT_EQ(run.isolation.Final().fault, "motor-degradation");

  const TimeSeries csv = TimeSeries::FromCsv(run.series.ToCsv(), "timeseries.csv");
  const TelemetryLog log = ReadTelemetryLog(csv, {}, LogOptions(c), "timeseries.csv");
  const TelemetryRunResult mon = MonitorTelemetry(c, log, o);
  ASSERT_TRUE(mon.run.ok()) << mon.run.BriefReport();
  EXPECT_EQ(mon.run.series.RowCount(), run.series.RowCount());
  EXPECT_EQ(mon.held_samples, 0);
  // The realistic observer starts from the rover's navigation at the first row, as in the run
  // (to the log's 9 significant digits, TimeSeries::ToCsv).
  for (Signal s : {Signal::kObserverX, Signal::kObserverY, Signal::kObserverYaw}) {
    const double a = mon.run.series.Column(s)[0], b = run.series.Column(s)[0];
    EXPECT_NEAR(a, b, 1e-8 * std::abs(b)) << ColumnName(s);
  }
  ExpectSameVerdict(run, mon.run, kOneSample);
}

// 2 % dropped rows, bridged by holding: the fault is still detected within a few samples of
// the run's alarm and isolated the same.
TEST_P(TelemetryRoundTrip, DroppedRowsAreBridged) {
  const RunConfig c = FaultyStraight(GetParam());
  RunOptions o;
  o.terrain = SharedTerrain();
  const RunResult run = RunMission(c, o);
  const TimeSeries csv = DropRows(TimeSeries::FromCsv(run.series.ToCsv(), "timeseries.csv"), 0.02, 7);
  const TelemetryLog log = ReadTelemetryLog(csv, {}, LogOptions(c), "timeseries.csv");
  ASSERT_GT(log.grid.dropped_samples, 0);
  const TelemetryRunResult mon = MonitorTelemetry(c, log, o);
  EXPECT_EQ(mon.held_samples, log.grid.dropped_samples + log.grid.GapSamples());
  EXPECT_EQ(mon.run.series.RowCount(), run.series.RowCount());  // one row per grid instant
  EXPECT_TRUE(mon.run.detection.any.adaptive.detected);
  EXPECT_NEAR(mon.run.detection.any.adaptive.first_alarm_s, run.detection.any.adaptive.first_alarm_s, 0.1);
  EXPECT_EQ(run.isolation.Final().fault, mon.run.isolation.Final().fault);
  EXPECT_EQ(run.isolation.Final().wheel, mon.run.isolation.Final().wheel);
}

// A log as untidy as a real one (issue 23): an epoch clock (t_0 = 1.7e9 s), ±3 ms timestamp
// jitter on every row and 3 % of the rows dropped. It is put on the grid from its own clock and
// gives the run's verdict: the fault detected within 0.1 s (5 samples: dropped rows delay an
// alarm by the samples they hide) of the run's first alarm, in the log's clock, and the same
// isolation. The onset is stated in the log's clock.
TEST_P(TelemetryRoundTrip, JitteredEpochLogWithDropsGivesTheRunsVerdict) {
  RunConfig c = FaultyStraight(GetParam());
  RunOptions o;
  o.terrain = SharedTerrain();
  const RunResult run = RunMission(c, o);
  const TimeSeries csv = DropRows(TimeSeries::FromCsv(run.series.ToCsv(), "timeseries.csv"), 0.03, 11);
  constexpr double kEpoch = 1.7e9, kJitter = 0.003;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-kJitter, kJitter);
  TimeSeries untidy;
  for (int col = 0; col < csv.ColumnCount(); ++col) untidy.AddColumn(csv.names()[col], csv.units()[col]);
  const int t_col = csv.Find(Signal::kTime);
  for (long r = 0; r < csv.RowCount(); ++r) {
    double* p = untidy.AppendRow();
    for (int col = 0; col < csv.ColumnCount(); ++col) p[col] = csv.At(r, col);
    p[t_col] += kEpoch + (r > 0 ? jitter(rng) : 0.0);
  }
  const TelemetryLog log = ReadTelemetryLog(untidy, {}, LogOptions(c), "untidy.csv");
  EXPECT_DOUBLE_EQ(log.t0_s, kEpoch);
  EXPECT_DOUBLE_EQ(log.period_s, c.sample_period_s);  // the log's clock is within 100 ppm of T_s
  EXPECT_GT(log.grid.dropped_samples, 0);
  // Every row within T/2 of its instant: the jitter, plus the fitted period's error summed from
  // t_0 over 20 s (a fraction of a millisecond).
  EXPECT_LE(log.grid.max_offset_s, kJitter + 0.001);
  EXPECT_EQ(log.LastSample() + 1, run.series.RowCount());
  c.faults[0].onset_s += kEpoch;  // in the log's clock
  const TelemetryRunResult mon = MonitorTelemetry(c, log, o);
  ASSERT_TRUE(mon.run.ok()) << mon.run.BriefReport();
  ASSERT_TRUE(mon.run.detection.any.adaptive.detected);
  EXPECT_NEAR(mon.run.detection.any.adaptive.first_alarm_s - kEpoch, run.detection.any.adaptive.first_alarm_s, 0.1);
  EXPECT_NEAR(mon.run.detection.any.adaptive.detection_delay_s, run.detection.any.adaptive.detection_delay_s, 0.1);
  EXPECT_EQ(run.isolation.Final().fault, mon.run.isolation.Final().fault);
  EXPECT_EQ(run.isolation.Final().wheel, mon.run.isolation.Final().wheel);
}

INSTANTIATE_TEST_SUITE_P(Observer, TelemetryRoundTrip,
                         ::testing::Values(ObserverMode::kClosedLoop, ObserverMode::kOpenLoop),
                         [](const auto& param_info) { return std::string(ToString(param_info.param)); });

}  // namespace
}  // namespace roverhm
