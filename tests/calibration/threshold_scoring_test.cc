// Candidate scoring on stored runs (calibration/threshold_scoring.h): per-run false alarms and
// delays equal EvaluateDetection (core/monitor/detection_metrics.h, the one scoring rule: a
// faulty run that false-alarms is not detected) on the alarm series of a sample-by-sample replay; the static detector by hand; the critical scale against scaled
// thresholds; no allocation per sample or per run; the benchmark hook.
#include "calibration/threshold_scoring.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "calibration/synthetic_traces.h"
#include "core/monitor/detection_metrics.h"
#include "core/monitor/monitor_replay.h"
#include "tests/calibration/calibration_test_util.h"

// Counts every malloc of the process (operator new and Eigen's allocator both end in malloc), so
// the allocation tests can see Eigen temporaries too. glibc only; under AddressSanitizer the
// sanitizer owns malloc, and the counting (and the tests that need it) are left out.
#if defined(__SANITIZE_ADDRESS__)
#define ROVERHM_COUNT_ALLOCATIONS 0
#else
#define ROVERHM_COUNT_ALLOCATIONS 1
extern "C" void* __libc_malloc(std::size_t);
namespace {
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* malloc(std::size_t n) {
  ++g_mallocs;
  return __libc_malloc(n);
}
#endif

namespace roverhm {
namespace {

// Fault-free and faulty runs (steps and ramps of several sizes on either residual), with
// correlated noise and an inactive tail on some.
std::vector<RunTrace> MixedRuns(int n, uint64_t seed) {
  std::vector<RunTrace> runs;
  for (int i = 0; i < n; ++i) {
    SyntheticTraceSpec s;
    s.samples = 800;
    s.noise_correlation_s = 0.1;
    s.heading_noise_rad = 0.01;  // large enough for some false alarms with the defaults
    if (i % 5 == 4) s.active_until_s = 12.0;
    if (i % 3 != 0) {
      s.onset_s = 6.0 + 0.37 * i;
      if (i % 2)
        s.heading_step_rad = 0.02 * (i % 7);
      else
        s.velocity_rate_m_s2 = 0.01 * (i % 4);
      s.heading_rate_fault_rad_s = 0.3;
    }
    runs.push_back(MakeSyntheticTrace(s, seed, i));
  }
  return runs;
}

// Alarm series of run i under `p` by sample-by-sample replay, as the monitor would raise it.
std::vector<bool> AlarmSeries(const RunTrace& r, const HealthMonitorParams& p, DetectorKind d) {
  const HealthReplay health(p.vitals, p.health, r.sample_period_s, p.initial_state);
  const ThresholdReplay hd(p.heading_threshold, r.sample_period_s, p.initial_state);
  const ThresholdReplay vl(p.velocity_threshold, r.sample_period_s, p.initial_state);
  HealthReplayState hs;
  ThresholdReplayState s_h, s_v;
  std::vector<bool> alarm;
  for (long k = 0; k < r.size(); ++k) {
    const double h = health.Step(r.SignalsAt(k), hs).health_filtered;
    const bool a_h = hd.Step(r.residual[0][k], r.command[0][k], h, {}, s_h).alarm;
    const bool a_v = vl.Step(r.residual[1][k], r.command[1][k], h, {}, s_v).alarm;
    const bool st = p.heading_static.Alarm(r.residual[0][k]) ||
                    p.velocity_static.Alarm(r.residual[1][k]);
    const bool any =
        (d != DetectorKind::kStatic && (a_h || a_v)) || (d != DetectorKind::kAdaptive && st);
    alarm.push_back(any && r.active[k] != 0);
  }
  return alarm;
}

// Scorer against EvaluateDetection on the replayed alarm series for one candidate; both outcomes
// (false alarm and none) must occur so that the comparison covers them.
void ExpectScorerAgrees(const std::vector<RunTrace>& runs, const HealthMonitorParams& p,
                        const std::string& label) {
  const TraceScorer scorer(runs, p);
  for (DetectorKind d :
       {DetectorKind::kAdaptive, DetectorKind::kStatic, DetectorKind::kAdaptiveOrStatic}) {
    SCOPED_TRACE(label + " " + ToString(d));
    ScoringWorkspace ws;
    const CandidateScore score = scorer.Score(p, d, ws);
    long fa = 0, detected = 0, faulty = 0, faulty_false_alarms = 0;
    double delay_sum = 0.0;
    for (size_t i = 0; i < runs.size(); ++i) {
      const RunTrace& r = runs[i];
      const std::optional<double> onset =
          r.fault_free() ? std::nullopt : std::optional<double>(r.onset_s);
      const std::vector<bool> active(r.active.begin(), r.active.end());
      const DetectionResult e =
          EvaluateDetection(r.t_s, AlarmSeries(r, p, d), active, onset, scorer.detection());
      EXPECT_EQ(ws.critical_scale[i] > 1.0, e.false_alarm) << "run " << i;
      fa += e.false_alarm;
      if (!onset) {
        EXPECT_TRUE(std::isnan(ws.delay_s[i]));
        continue;
      }
      ++faulty;
      faulty_false_alarms += e.false_alarm;  // scored as not detected (δ = window) by both
      detected += e.detected;
      const double expected = e.detected ? e.detection_delay_s : scorer.detection().window_s;
      EXPECT_NEAR(ws.delay_s[i], expected, 1e-12) << "run " << i;
      delay_sum += expected;
    }
    const long n = static_cast<long>(runs.size());
    EXPECT_EQ(score.runs, n);
    EXPECT_EQ(score.faulty_runs, faulty);
    EXPECT_EQ(score.false_alarm_runs, fa);
    EXPECT_EQ(score.detected_runs, detected);
    EXPECT_NEAR(score.mean_delay_s, delay_sum / faulty, 1e-12);
    EXPECT_DOUBLE_EQ(score.false_alarm_interval.upper, WilsonScoreInterval(fa, n).upper);
    EXPECT_GT(fa, 0);
    EXPECT_LT(fa, n);
    EXPECT_GT(detected, 0);
    EXPECT_GT(faulty_false_alarms, 0);  // the case where the scoring rule matters
  }
}

TEST(TraceScorer, AgreesWithEvaluateDetectionOnReplayedAlarmSeries) {
  const std::vector<RunTrace> runs = MixedRuns(30, 2);
  // The paper figure's wiring (U = R) with tight constants, so that some runs false-alarm.
  HealthMonitorParams p;
  p.heading_threshold = ThresholdParams::PaperFigureHeading();
  p.velocity_threshold = ThresholdParams::PaperFigureVelocity();
  p.heading_threshold.c = 0.02;
  p.heading_threshold.kappa = 0.3;
  p.velocity_threshold.lpf = FilterSpec::LowPass(2, 2.0, 0.5);  // exercise an order-2 LPF
  p.heading_static.level = 0.035;
  p.velocity_static.level = 0.012;
  ExpectScorerAgrees(runs, p, "residual input");
  // The default wiring (U = the command): no th_d on these constant commands, so a wider c.
  HealthMonitorParams q;
  q.heading_threshold.c = 0.03;
  q.velocity_threshold.lpf = FilterSpec::LowPass(2, 2.0, 0.5);
  q.heading_static.level = 0.035;
  q.velocity_static.level = 0.012;
  ExpectScorerAgrees(runs, q, "command input");
}

// Hand-made traces, static detector (|R| > level 0.05 rad / 0.05 m/s), noise-free: the scorer's
// numbers are the rule's (EvaluateDetection of the same alarm series) case by case.
TEST(TraceScorer, HandMadeTracesScoreAsTheRule) {
  SyntheticTraceSpec spec;
  spec.samples = 500;  // 0 … 9.98 s at 20 ms
  spec.heading_noise_rad = spec.velocity_noise_m_s = 0.0;
  auto trace = [&](double onset_s, std::vector<std::pair<long, long>> heading_on) {
    SyntheticTraceSpec sp = spec;
    sp.onset_s = onset_s;
    RunTrace r = MakeSyntheticTrace(sp, 1, 0);
    for (auto [lo, hi] : heading_on)
      for (long k = lo; k <= hi; ++k) r.residual[0][k] = 0.1;
    return r;
  };
  const std::vector<RunTrace> runs = {
      trace(NAN, {}),                      // fault-free, quiet
      trace(NAN, {{300, 301}}),            // fault-free, alarm at 6 s
      trace(4.0, {{200, 210}}),            // onset 4 s, alarm at onset: δ = 0
      trace(4.0, {{100, 100}, {210, 220}}),  // alarm at 2 s, then δ = 0.2 s: a false alarm
      trace(4.0, {{250, 260}}),            // δ = 1 s: detected within the 10 s window
      trace(4.0, {}),                      // missed
  };
  HealthMonitorParams p;
  p.heading_static.level = p.velocity_static.level = 0.05;
  const TraceScorer scorer(runs, p);
  ScoringWorkspace ws;
  const CandidateScore score = scorer.Score(p, DetectorKind::kStatic, ws);
  EXPECT_EQ(score.runs, 6);
  EXPECT_EQ(score.faulty_runs, 4);
  EXPECT_EQ(score.false_alarm_runs, 2);
  EXPECT_EQ(score.detected_runs, 2);
  const double window = scorer.detection().window_s;
  constexpr double kSampleTol = 1e-9;  // δ = t_k − t_f with t_k = k·0.02: rounding only
  EXPECT_NEAR(ws.delay_s[2], 0.0, kSampleTol);
  EXPECT_EQ(ws.delay_s[3], window);  // the false alarm counts as not detected
  EXPECT_NEAR(ws.delay_s[4], 1.0, kSampleTol);
  EXPECT_EQ(ws.delay_s[5], window);
  EXPECT_NEAR(score.mean_delay_s, (0.0 + window + 1.0 + window) / 4, kSampleTol);
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunTrace& r = runs[i];
    std::vector<bool> alarm, active;
    for (long k = 0; k < r.size(); ++k) {
      alarm.push_back(std::abs(r.residual[0][k]) > 0.05 || std::abs(r.residual[1][k]) > 0.05);
      active.push_back(r.active[k] != 0);
    }
    const DetectionResult e = EvaluateDetection(
        r.t_s, alarm, active, r.fault_free() ? std::nullopt : std::optional<double>(r.onset_s), scorer.detection());
    EXPECT_EQ(ws.critical_scale[i] > 1.0, e.false_alarm) << "run " << i;
    if (!r.fault_free()) {
      EXPECT_NEAR(ws.delay_s[i], e.detected ? e.detection_delay_s : window, kSampleTol) << i;
    }
  }
}

TEST(TraceScorer, StaticDetectorAndCriticalScaleByHand) {
  std::vector<RunTrace> runs = MixedRuns(6, 4);
  HealthMonitorParams p;
  p.heading_static.level = 0.03;
  p.velocity_static.level = 0.02;
  const TraceScorer scorer(runs, p);
  ScoringWorkspace ws;
  scorer.Score(p, DetectorKind::kStatic, ws);
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunTrace& r = runs[i];
    double s = 0.0;  // max over nominal samples of |R|/level, both residuals
    for (long k = 0; k < r.size(); ++k)
      if (r.Nominal(k))
        s = std::max(
            {s, std::abs(r.residual[0][k]) / 0.03, std::abs(r.residual[1][k]) / 0.02});
    EXPECT_DOUBLE_EQ(ws.critical_scale[i], s) << "run " << i;
  }
  // Scaling both levels by s* of the worst run leaves exactly that run at the boundary.
  const double worst = *std::max_element(ws.critical_scale.begin(), ws.critical_scale.end());
  HealthMonitorParams scaled = p;
  scaled.heading_static.level *= worst;
  scaled.velocity_static.level *= worst;
  EXPECT_EQ(scorer.Score(scaled, DetectorKind::kStatic).false_alarm_runs, 0);
  scaled.heading_static.level *= 1 - 1e-9;
  scaled.velocity_static.level *= 1 - 1e-9;
  EXPECT_EQ(scorer.Score(scaled, DetectorKind::kStatic).false_alarm_runs, 1);
}

TEST(TraceScorer, RejectsInvalidRunsAndCandidates) {
  std::vector<RunTrace> runs = MixedRuns(3, 1);
  runs[2].active.pop_back();
  ExpectInvalid([&] { TraceScorer(runs, HealthMonitorParams{}); }, "runs[2].active: 799 samples");
  runs = MixedRuns(3, 1);
  const TraceScorer scorer(runs, HealthMonitorParams{});
  HealthMonitorParams bad;
  bad.heading_threshold.c = -1.0;
  ExpectInvalid([&] { scorer.Score(bad, DetectorKind::kAdaptive); },
                "monitor.heading_threshold.c = -1");
  ExpectInvalid([] { ParseDetectorKind("both", "tuning.detector"); },
                "allowed: adaptive|static|adaptive-or-static");
}

#if ROVERHM_COUNT_ALLOCATIONS
TEST(TraceScorer, NoAllocationPerSampleOrPerRun) {
  // The replays themselves: nothing at all per sample.
  const ThresholdReplay replay(ThresholdParams::HeadingDefaults(), 0.02);
  const HealthReplay health(VitalParams{}, HealthParams{}, 0.02);
  ThresholdReplayState ts;
  HealthReplayState hs;
  long before = g_mallocs.load();
  double sink = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sink += health.Step(VitalInputs{0.1, -0.2, 0.01 * k, 0.0}, hs).health_filtered;
    sink += replay.Step(0.001 * std::sin(k), 0.0, 0.9, {}, ts).tolerance;
  }
  EXPECT_EQ(g_mallocs.load() - before, 0);
  // The whole monitor at a fixed period: Φ, Γ computed at the second sample and kept, although
  // the periods 0.02(k + 1) − 0.02k differ by rounding.
  MonitorReplay monitor{HealthMonitorParams{}};
  monitor.Step(0.0, MonitorInputs{});
  monitor.Step(0.02, MonitorInputs{});
  const long before_monitor = g_mallocs.load();
  for (int k = 2; k < 200; ++k) sink += monitor.Step(0.02 * k, MonitorInputs{}).health_filtered;
  EXPECT_EQ(g_mallocs.load() - before_monitor, 0);
  EXPECT_TRUE(std::isfinite(sink));
  // A Score allocates per candidate (the ZOH matrices), never per run or sample: with a warm
  // workspace, 4× the runs cost the same number of allocations.
  const std::vector<RunTrace> few = MixedRuns(5, 3), many = MixedRuns(20, 3);
  const HealthMonitorParams p;
  const TraceScorer a(few, p), b(many, p);
  ScoringWorkspace wa, wb;
  a.Score(p, DetectorKind::kAdaptiveOrStatic, wa);
  b.Score(p, DetectorKind::kAdaptiveOrStatic, wb);
  const long m0 = g_mallocs.load();
  a.Score(p, DetectorKind::kAdaptiveOrStatic, wa);
  const long m1 = g_mallocs.load();
  b.Score(p, DetectorKind::kAdaptiveOrStatic, wb);
  const long m2 = g_mallocs.load();
  // Score validates the candidate first; HealthMonitorParams::Validate builds its field-name
  // strings ("monitor.<family>_threshold", …) for every residual family and allocates a fixed
  // amount per candidate. The bound is on what Score itself allocates besides that.
  p.Validate();
  const long v0 = g_mallocs.load();
  p.Validate();
  const long validate_mallocs = g_mallocs.load() - v0;
  EXPECT_EQ(m2 - m1, m1 - m0);
  EXPECT_LT(m1 - m0 - validate_mallocs, 50);
  // The counter works (so the assertions above can fail).
  std::vector<double>* probe = new std::vector<double>(8);
  EXPECT_GT(g_mallocs.load(), m2);
  delete probe;
}
#endif

// Prints the scoring cost (not asserted: benchmarks are programs, STYLE.md §12); the full-size
// figure (1000 runs × 3000 samples) is what `roverhm bench` reports via the same function.
TEST(BenchmarkScoring, ReturnsAPositiveTime) {
  const double s = BenchmarkScoring(50, 3000, 1);
  std::printf("[ timing   ] scoring 50 runs x 3000 samples: %.4f s (x20 = %.3f s for 1000 runs)\n",
              s, 20 * s);
  EXPECT_GT(s, 0.0);
  EXPECT_TRUE(std::isfinite(s));
  ExpectInvalid([] { BenchmarkScoring(0, 3000); }, "runs >= 1");
}

}  // namespace
}  // namespace roverhm
