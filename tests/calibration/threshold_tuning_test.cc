// Threshold tuning (calibration/threshold_tuning.h) on synthetic detection problems whose optimum
// is known: every algorithm finds it; the adaptive parameters reach the same optimum when the
// adaptive threshold reduces to its constant; the result is never infeasible when a feasible
// point exists, and says so when none does; the Pareto front is monotone; bad options rejected.
#include "calibration/threshold_tuning.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calibration/synthetic_traces.h"
#include "tests/calibration/calibration_test_util.h"

namespace roverhm {
namespace {

using ::testing::HasSubstr;

constexpr double kRamp = 0.02;  // fault ramp [rad/s] and [m/s²]

// 60 runs of `samples` 20 ms samples (20 s by default): 20 fault-free, 20 with a heading fault,
// 20 with a velocity fault at mid-run.
// Before onset both residuals are white noise (σ_ψ = 2 mrad, σ_V = 3 mm/s); after onset the
// faulty residual is the ramp kRamp·(t − t_f) alone and the other one 0. With static levels L
// every false alarm comes from pre-onset noise and each faulty run's delay is L/kRamp (to the next
// sample), so with α such that no run may false-alarm the optimum is L* = the largest pre-onset
// |R| of each residual over all runs: it is on the constraint, and every feasible L ≥ L*.
std::vector<RunTrace> RampProblem(uint64_t seed, long samples = 1000) {
  std::vector<RunTrace> runs;
  for (int i = 0; i < 60; ++i) {
    SyntheticTraceSpec s;
    s.samples = samples;
    if (i % 3) s.onset_s = 0.5 * samples * s.sample_period_s;
    RunTrace r = MakeSyntheticTrace(s, seed, i);
    if (!r.fault_free())
      for (long k = 0; k < r.size(); ++k)
        if (r.t_s[k] >= r.onset_s) {
          const double ramp = kRamp * (r.t_s[k] - r.onset_s);
          r.residual[0][k] = i % 3 == 1 ? ramp : 0.0;
          r.residual[1][k] = i % 3 == 2 ? ramp : 0.0;
        }
    runs.push_back(r);
  }
  return runs;
}

struct KnownOptimum {
  double heading = 0.0, velocity = 0.0;  // L*
  double mean_delay_s = 0.0;             // D(L*)
};

KnownOptimum Optimum(const std::vector<RunTrace>& runs, const TraceScorer& scorer) {
  KnownOptimum o;
  for (const RunTrace& r : runs)
    for (long k = 0; k < r.size(); ++k)
      if (r.Nominal(k)) {
        o.heading = std::max(o.heading, std::abs(r.residual[0][k]));
        o.velocity = std::max(o.velocity, std::abs(r.residual[1][k]));
      }
  HealthMonitorParams p;
  p.heading_static.level = o.heading;
  p.velocity_static.level = o.velocity;
  const CandidateScore s = scorer.Score(p, DetectorKind::kStatic);
  EXPECT_EQ(s.false_alarm_runs, 0);  // L* itself is feasible (alarms need |R| > L)
  p.heading_static.level *= 1 - 1e-9;
  EXPECT_EQ(scorer.Score(p, DetectorKind::kStatic).false_alarm_runs, 1);  // and tight
  o.mean_delay_s = s.mean_delay_s;
  return o;
}

HealthMonitorParams StaticStart() {
  HealthMonitorParams p;
  p.heading_static.level = p.velocity_static.level = 0.04;  // feasible, 2 s delay
  return p;
}

TuningSpace StaticSpace() {
  TuningSpace s = TuningSpace::ForDetector(DetectorKind::kStatic);
  s.heading_static_rad.upper = s.velocity_static_m_s.upper = 0.05;
  return s;
}

TuningOptions StaticOptions(const char* algorithm) {
  TuningOptions o;
  o.algorithm = algorithm;
  o.detector = DetectorKind::kStatic;
  o.max_false_alarm_rate = 0.07;  // 60 runs: W⁺(0) = 0.060 ≤ 0.07 < W⁺(1) = 0.089, so k_max = 0
  return o;
}

TEST(TuneThresholds, EveryAlgorithmFindsTheKnownOptimum) {
  const std::vector<RunTrace> runs = RampProblem(1);
  const TraceScorer scorer(runs, StaticStart());
  const KnownOptimum opt = Optimum(runs, scorer);
  ASSERT_NEAR(opt.mean_delay_s, 0.5 * (opt.heading + opt.velocity) / kRamp, 0.02);  // ≈ L/ramp
  for (const TuningAlgorithm& a : TuningAlgorithms()) {
    const TuningResult r =
        TuneThresholds(scorer, StaticStart(), StaticSpace(), StaticOptions(a.name));
    SCOPED_TRACE(r.summary.BriefReport());
    EXPECT_EQ(r.max_false_alarm_runs, 0);
    ASSERT_TRUE(r.feasible);
    EXPECT_EQ(r.score.false_alarm_runs, 0);
    ASSERT_EQ(r.values.size(), 2u);
    EXPECT_EQ(r.values[0].parameter, TunedParameter::kHeadingStatic);
    EXPECT_GE(r.values[0].value, opt.heading);  // feasibility: every feasible L ≥ L*
    EXPECT_GE(r.values[1].value, opt.velocity);
    EXPECT_EQ(r.params.heading_static.level, r.values[0].value);
    // Over 10 data seeds at the default 400 evaluations the algorithms ended within 0.08 s of
    // D* (COBYLA, BOBYQA, CRS2: 28 of 30 cases within one 20 ms sample; DIRECT and ISRES, which
    // refine a constrained corner only as fast as they subdivide the box, within 0.07 s): 0.1 s
    // is 5 samples, 20 % of D* — against 2.0 s at the start.
    EXPECT_LE(r.score.mean_delay_s, opt.mean_delay_s + 0.1);
    EXPECT_NEAR(r.summary.start_mean_delay_s, 2.0, 0.03);
    EXPECT_EQ(r.summary.constraint_handling, a.inequality ? "inequality" : "penalty");
    EXPECT_LE(r.summary.evaluations, 401);
  }
  // The default algorithm (CRS2) reaches D* to one sample period.
  TuningOptions o = StaticOptions("CRS2");
  const TuningResult best = TuneThresholds(scorer, StaticStart(), StaticSpace(), o);
  EXPECT_LE(best.score.mean_delay_s, opt.mean_delay_s + 0.02);
  // Seeded: the same seed repeats the result exactly.
  const TuningResult again = TuneThresholds(scorer, StaticStart(), StaticSpace(), o);
  EXPECT_EQ(again.values[0].value, best.values[0].value);
  EXPECT_EQ(again.summary.evaluations, best.summary.evaluations);
}

// κ = 0 and the HPF on a constant command: ΔR_tol = c, so the adaptive detector is the static one
// with L = c and the tuned c must reach L*.
TEST(TuneThresholds, AdaptiveConstantsReachTheSameOptimum) {
  const std::vector<RunTrace> runs = RampProblem(2, 500);  // shorter: the adaptive replay costs more
  HealthMonitorParams start;
  for (ThresholdParams* t : {&start.heading_threshold, &start.velocity_threshold}) {
    t->kappa = 0.0;
    t->input = ThresholdInput::kCommand;
    t->c = 0.04;
  }
  const TraceScorer scorer(runs, start);
  const KnownOptimum opt = Optimum(runs, scorer);
  TuningSpace space = TuningSpace::ForDetector(DetectorKind::kAdaptive);
  space.hpf_cutoff_hz.tuned = space.lpf_cutoff_hz.tuned = space.kappa.tuned = false;
  space.heading_c.upper = space.velocity_c.upper = 0.05;
  TuningOptions o;
  o.algorithm = "COBYLA";  // converges in ~100 evaluations here
  o.max_false_alarm_rate = 0.07;
  const TuningResult r = TuneThresholds(scorer, start, space, o);
  SCOPED_TRACE(r.summary.BriefReport());
  ASSERT_TRUE(r.feasible);
  EXPECT_GE(r.params.heading_threshold.c, opt.heading);
  EXPECT_GE(r.params.velocity_threshold.c, opt.velocity);
  EXPECT_LE(r.score.mean_delay_s, opt.mean_delay_s + 0.02);  // as COBYLA in 9 of 10 seeds above
  EXPECT_EQ(r.params.heading_threshold.kappa, 0.0);          // untuned values kept
}

// Noisy problem (synthetic faults on noisy residuals, the full adaptive threshold, 5 parameters)
// started from an infeasible point (c = κ = 0: alarms everywhere): each algorithm must return a
// feasible point, as some exist (the upper bounds of c are far above the noise).
TEST(TuneThresholds, NeverReturnsAnInfeasiblePointWhenOneExists) {
  std::vector<RunTrace> runs;
  for (int i = 0; i < 40; ++i) {
    SyntheticTraceSpec s;
    s.samples = 400;
    s.noise_correlation_s = 0.2;
    if (i % 2) {
      s.onset_s = 4.0;
      s.heading_step_rad = 0.02 + 0.002 * i;
      s.heading_rate_fault_rad_s = 0.3;
    }
    runs.push_back(MakeSyntheticTrace(s, 4, i));
  }
  HealthMonitorParams start;
  start.heading_threshold.c = start.velocity_threshold.c = 0.0;
  start.heading_threshold.kappa = start.velocity_threshold.kappa = 0.0;
  const TraceScorer scorer(runs, start);
  const TuningSpace space = TuningSpace::ForDetector(DetectorKind::kAdaptive);
  for (const TuningAlgorithm& a : TuningAlgorithms()) {
    TuningOptions o;
    o.algorithm = a.name;
    o.max_false_alarm_rate = 0.15;  // 40 runs: k_max = 2
    o.max_evaluations = 100;
    const TuningResult r = TuneThresholds(scorer, start, space, o);
    SCOPED_TRACE(r.summary.BriefReport());
    EXPECT_FALSE(r.summary.start_feasible);
    EXPECT_TRUE(r.feasible);
    EXPECT_LE(r.constraint, 0.0);
    // Re-scored independently, the returned parameters satisfy the constraint.
    const CandidateScore s = scorer.Score(r.params, DetectorKind::kAdaptive);
    EXPECT_LE(s.false_alarm_runs, r.max_false_alarm_runs);
    EXPECT_LE(WilsonScoreInterval(s.false_alarm_runs, 40).upper, 0.15);
    EXPECT_EQ(s.mean_delay_s, r.score.mean_delay_s);
    for (const TunedValue& v : r.values) {
      EXPECT_GE(v.value, v.lower) << ToString(v.parameter);
      EXPECT_LE(v.value, v.upper) << ToString(v.parameter);
    }
  }
}

TEST(TuneThresholds, ReportsInfeasibilityWhenNothingIsFeasible) {
  const std::vector<RunTrace> runs = RampProblem(3);
  TuningSpace space = StaticSpace();
  space.heading_static_rad.upper = space.velocity_static_m_s.upper = 0.002;  // below the noise
  HealthMonitorParams start = StaticStart();
  const TraceScorer scorer(runs, start);
  const TuningResult r = TuneThresholds(scorer, start, space, StaticOptions("COBYLA"));
  EXPECT_FALSE(r.feasible);
  EXPECT_GT(r.constraint, 0.0);
  EXPECT_EQ(r.summary.feasible_evaluations, 0);
  EXPECT_THAT(r.summary.message, HasSubstr("no evaluated point is feasible"));
  // The least infeasible point: the highest levels allowed.
  EXPECT_NEAR(r.values[0].value, 0.002, 1e-4);
  EXPECT_NEAR(r.values[1].value, 0.002, 1e-4);
}

TEST(TuneParetoFront, DelayNeverIncreasesWithTheFalseAlarmBound) {
  // The fault-free runs' noise 1.5× that of the faulty runs' pre-onset parts: a looser bound
  // lets fault-free runs false-alarm and buys a shorter delay. (A faulty run that false-alarms
  // counts the whole window under the scoring rule, so the trade is made on fault-free runs.)
  std::vector<RunTrace> runs = RampProblem(5);
  for (RunTrace& r : runs)
    if (r.fault_free())
      for (long k = 0; k < r.size(); ++k) {
        r.residual[0][k] *= 1.5;
        r.residual[1][k] *= 1.5;
      }
  const TraceScorer scorer(runs, StaticStart());
  const std::vector<ParetoPoint> front = TuneParetoFront(scorer, StaticStart(), StaticSpace(),
                                                         StaticOptions("CRS2"), {0.2, 0.07, 0.12});
  ASSERT_EQ(front.size(), 3u);
  EXPECT_EQ(front[0].alpha, 0.07);  // ascending
  EXPECT_EQ(front[2].alpha, 0.2);
  for (size_t j = 0; j < front.size(); ++j) {
    EXPECT_TRUE(front[j].feasible);
    EXPECT_LE(front[j].false_alarm_upper, front[j].alpha);
    EXPECT_EQ(front[j].detection_rate, 1.0);
    if (j > 0) {
      EXPECT_LE(front[j].mean_delay_s, front[j - 1].mean_delay_s);
      EXPECT_GE(front[j].false_alarm_rate, front[j - 1].false_alarm_rate);
    }
  }
  // A looser bound buys a shorter delay here (false alarms can be traded for it).
  EXPECT_LT(front[2].mean_delay_s, front[0].mean_delay_s - 0.02);
  EXPECT_GT(front[2].false_alarm_rate, 0.0);
}

TEST(MaxFalseAlarmRuns, InvertsTheWilsonUpperBound) {
  EXPECT_EQ(MaxFalseAlarmRuns(0.07, 60), 0);
  EXPECT_EQ(MaxFalseAlarmRuns(0.05, 60), -1);  // W⁺(0, 60) = 0.060
  for (long n : {20L, 100L, 1000L})
    for (double alpha : {0.05, 0.1, 0.3}) {
      const long k = MaxFalseAlarmRuns(alpha, n);
      if (k >= 0) {
        EXPECT_LE(WilsonScoreInterval(k, n).upper, alpha);
      }
      EXPECT_GT(WilsonScoreInterval(k + 1, n).upper, alpha);
    }
}

TEST(MinRunsForFalseAlarmBound, IsTheFewestRunsWithAnAttainableAlpha) {
  EXPECT_EQ(MinRunsForFalseAlarmBound(0.05), 73);  // ⌈z²·0.95/0.05⌉ = ⌈72.99⌉
  EXPECT_EQ(MinRunsForFalseAlarmBound(0.1), 35);
  for (double alpha : {0.01, 0.02, 0.05, 0.1, 0.243, 0.3, 0.9}) {
    const long n = MinRunsForFalseAlarmBound(alpha);
    EXPECT_GE(MaxFalseAlarmRuns(alpha, n), 0) << alpha;
    if (n > 1) {
      EXPECT_EQ(MaxFalseAlarmRuns(alpha, n - 1), -1) << alpha;
    }
  }
  EXPECT_THROW(MinRunsForFalseAlarmBound(0.0), std::invalid_argument);
  EXPECT_THROW(MinRunsForFalseAlarmBound(1.0), std::invalid_argument);
}

TEST(TuneThresholds, RejectsInvalidInput) {
  const std::vector<RunTrace> runs = RampProblem(1);
  const TraceScorer scorer(runs, StaticStart());
  TuningOptions o = StaticOptions("NEWUOA");
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), StaticSpace(), o); },
                "allowed: COBYLA|BOBYQA|CRS2|ISRES|DIRECT");
  o = StaticOptions("CRS2");
  o.max_false_alarm_rate = 0.05;
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), StaticSpace(), o); },
                "below the Wilson 95 % upper bound for 0 false alarms in 60 runs");
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), StaticSpace(), o); }, "needs at least 73 runs");
  o.max_false_alarm_rate = 1.0;
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), StaticSpace(), o); },
                "tuning.max_false_alarm_rate = 1");
  o = StaticOptions("BOBYQA");
  TuningSpace one = StaticSpace();
  one.velocity_static_m_s.tuned = false;
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), one, o); }, "at least 2 tuned");
  TuningSpace unused = StaticSpace();
  unused.kappa.tuned = true;
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), unused, StaticOptions("CRS2")); },
                "tuning_space.kappa: tuned, but the static detector does not use it");
  TuningSpace bad = TuningSpace::ForDetector(DetectorKind::kAdaptive);
  bad.hpf_cutoff_hz.lower = 0.0;
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), bad, TuningOptions{}); },
                "tuning_space.hpf.cutoff_hz.lower = 0");
  TuningSpace none = StaticSpace();
  none.heading_static_rad.tuned = none.velocity_static_m_s.tuned = false;
  ExpectInvalid([&] { TuneThresholds(scorer, StaticStart(), none, StaticOptions("CRS2")); },
                "no parameter is tuned");
  std::vector<RunTrace> free_runs(runs.begin(), runs.begin() + 1);
  const TraceScorer fault_free(free_runs, StaticStart());
  ExpectInvalid(
      [&] { TuneThresholds(fault_free, StaticStart(), StaticSpace(), StaticOptions("CRS2")); },
      "none of the 1 runs has a fault");
}

}  // namespace
}  // namespace roverhm
