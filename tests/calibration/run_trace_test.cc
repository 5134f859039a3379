// Run traces (calibration/run_trace.h): a trace logged from a whole-monitor replay gives back the
// monitor's health and alarms when replayed from its signals (the path every fit and the tuner
// take); reading a time series by column name; sample selection; validation messages.
#include "calibration/run_trace.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "calibration/threshold_scoring.h"
#include "core/monitor/monitor_replay.h"
#include "tests/calibration/calibration_test_util.h"

namespace roverhm {
namespace {

constexpr double kRounding = 1e-12;  // the same ZOH steps along two code paths

// Inputs of a rover driving toward (20, 0) with noise-like wiggles; a heading fault at 6 s.
MonitorInputs Inputs(double t) {
  MonitorInputs in;
  in.x_m = 0.25 * t;
  in.y_m = 0.01 * std::sin(1.7 * t);
  in.target_x_m = 20.0;
  in.forward_accel_m_s2 = 0.05 * std::sin(2.3 * t);
  in.v_left_V = 6.0 + 0.2 * std::sin(1.1 * t);
  in.v_right_V = 6.0 - 0.1 * std::cos(0.7 * t);
  in.yaw_rate_rad_s = 0.02 * std::sin(3.0 * t) + (t >= 6.0 ? 0.4 : 0.0);
  in.heading_residual_rad = 0.003 * std::sin(4.1 * t) + (t >= 6.0 ? 0.2 : 0.0);
  in.velocity_residual_m_s = 0.002 * std::cos(3.3 * t);
  in.heading_command_rad = 0.1 * std::sin(0.2 * t);
  in.velocity_command_m_s = 0.25;
  return in;
}

TEST(RunTrace, ReplayFromLoggedSignalsReproducesTheMonitor) {
  HealthMonitorParams p;
  p.health.mode = HealthMode::kMonotone;
  p.vitals.gaussian_form = GaussianForm::kNormalised;  // the form calibration fits
  // The trace's fault is on the gyro yaw rate (Inputs): read ψ̇ from the gyro, not from the
  // differenced heading (the observer-referenced default), so that σ_ψ̇ sees the fault.
  p.vitals.heading_rate_source = HeadingRateSource::kGyro;
  MonitorReplay monitor(p);
  RunTrace trace;
  trace.onset_s = 6.0;
  std::vector<MonitorSample> samples;
  for (int k = 0; k < 600; ++k) {
    const double t = 0.02 * k;
    samples.push_back(monitor.Step(t, Inputs(t)));
    trace.Append(t, t < 11.0, Inputs(t), samples.back().signals);
  }
  trace.Validate();
  const std::vector<double> h = ReplayTraceHealth(trace, p);
  ASSERT_EQ(h.size(), samples.size());
  for (size_t k = 0; k < h.size(); ++k) EXPECT_NEAR(h[k], samples[k].health_filtered, kRounding);
  // The scorer's first alarm after onset is the monitor's.
  double first = NAN;
  for (size_t k = 0; k < samples.size(); ++k)
    if (trace.t_s[k] >= 6.0 && samples[k].heading.adaptive.alarm) {
      first = trace.t_s[k];
      break;
    }
  ASSERT_FALSE(std::isnan(first));
  const std::vector<RunTrace> runs = {trace};
  ScoringWorkspace ws;
  const CandidateScore s = TraceScorer(runs, p).Score(p, DetectorKind::kAdaptive, ws);
  EXPECT_EQ(s.detected_runs, 1);
  EXPECT_NEAR(ws.delay_s[0], first - 6.0, 1e-12);
  // Recalibrated vitals change the replayed health: a wider σ reads the fault's yaw rate as
  // less degraded.
  HealthMonitorParams wide = p;
  wide.vitals.sigma_heading_rate = 2.0;
  EXPECT_GT(ReplayTraceHealth(trace, wide).back(), h.back() + 0.1);
}

TEST(RunTrace, ReadsTheMonitorColumnsOfATimeSeries) {
  TimeSeries ts;
  const Signal signals[] = {Signal::kTime,           Signal::kMonitorActive,
                            Signal::kSignalAccel,     Signal::kSignalDistanceRate,
                            Signal::kSignalHeadingRate, Signal::kSignalVoltageRate,
                            Signal::kHeadingResidual, Signal::kVelocityResidual,
                            Signal::kHeadingCommand,  Signal::kVelocityCommand,
                            Signal::kMapSlope,        Signal::kMapRoughness,
                            Signal::kX};
  for (Signal s : signals) ts.AddColumn(ColumnName(s), Spec(s).unit);
  for (int k = 0; k < 4; ++k) {
    double* row = ts.AppendRow();
    for (int c = 0; c < ts.ColumnCount(); ++c) row[c] = 10.0 * c + k;
    row[0] = 0.02 * k;
    row[1] = k < 3 ? 1.0 : 0.0;
  }
  const RunTrace r = RunTraceFromSeries(ts, 0.03, 0.02);
  EXPECT_EQ(r.size(), 4);
  EXPECT_EQ(r.active, (std::vector<std::uint8_t>{1, 1, 1, 0}));
  EXPECT_EQ(r.accel[2], 22.0);
  EXPECT_EQ(r.voltage_rate[1], 51.0);
  EXPECT_EQ(r.residual[0][3], 63.0);  // R_ψ
  EXPECT_EQ(r.command[1][0], 90.0);   // U_V
  EXPECT_EQ(r.map_slope[1], 101.0);
  EXPECT_EQ(r.map_roughness_m[2], 112.0);
  EXPECT_EQ(r.ChannelCount(), kPaperChannelCount);  // no actuator columns in this series
  EXPECT_EQ(r.onset_s, 0.03);
  // Nominal: active and before onset.
  EXPECT_TRUE(r.Nominal(1));
  EXPECT_FALSE(r.Nominal(2));  // t = 0.04 ≥ onset
  const auto nominal = CollectSignal({r}, VitalChannel::kHeadingRate, SampleSelection::kNominal);
  EXPECT_EQ(nominal[0], (std::vector<double>{40.0, 41.0}));
  const auto after = CollectSignal({r}, VitalChannel::kHeadingRate, SampleSelection::kAfterOnset);
  EXPECT_EQ(after[0], (std::vector<double>{42.0}));  // k = 3 is inactive
  ts.AppendRow()[0] = 0.08;  // NaN everywhere else
  ExpectInvalid([&] { RunTraceFromSeries(ts, NAN, 0.02); },
                "RunTraceFromSeries.accel[4]: nan is not finite");
  TimeSeries missing;
  missing.AddColumn(ColumnName(Signal::kTime), "s");
  missing.AddColumn(ColumnName(Signal::kMonitorActive), "");
  ExpectInvalid([&] { RunTraceFromSeries(missing, NAN, 0.02); }, "no column 'signal_accel'");
}

TEST(RunTrace, ValidateNamesTheProblem) {
  RunTrace r;
  ExpectInvalid([&] { r.Validate("run"); }, "run: no samples");
  r.Append(0.0, true, MonitorInputs{}, VitalInputs{});
  r.Append(0.02, true, MonitorInputs{}, VitalInputs{});
  r.Validate("run");
  r.sample_period_s = 0.0;
  ExpectInvalid([&] { r.Validate("run"); }, "run.sample_period_s = 0");
  r.sample_period_s = 0.01;
  ExpectInvalid([&] { r.Validate("run"); }, "run.t_s[1]: t = 0.02 is not t_0 + k·T = 0.01");
  r.sample_period_s = 0.02;
  r.onset_s = INFINITY;
  ExpectInvalid([&] { r.Validate("run"); }, "run.onset_s = inf");
  r.onset_s = NAN;
  r.active.push_back(1);
  ExpectInvalid([&] { r.Validate("run"); }, "run.active: 3 samples, t_s has 2");
}

}  // namespace
}  // namespace roverhm
