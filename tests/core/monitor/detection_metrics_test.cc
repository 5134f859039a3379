// The scoring rule and detection metrics on hand-built alarm and health series (docs/model.md
// §8): every case of the rule (alarm before the onset only, before and after, at the onset, at
// onset + W and just after, fault-free with and without alarm, a run ending before onset + W,
// inactive samples), the time at risk and false alarms per hour with Garwood's interval on a
// constructed ensemble, and the Wilson score interval (Wilson 1927) against values computed by
// hand from its formula.
#include "core/monitor/detection_metrics.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

// Times are multiples of 0.1 built as k·0.1: sums of a few such values, rounding only.
constexpr double kTimeTol = 1e-9;
// Reference Wilson bounds are quoted to 7 decimals.
constexpr double kWilsonTol = 5e-8;

struct Series {
  std::vector<double> t;
  std::vector<bool> alarm, active;
};

// 0 .. 20 s at 0.1 s (sample k at k·0.1 s), alarmed on the given closed intervals of sample
// indices, the monitor active throughout.
Series Make(const std::vector<std::pair<int, int>>& on, int last = 200) {
  Series s;
  for (int k = 0; k <= last; ++k) {
    s.t.push_back(k * 0.1);
    bool a = false;
    for (auto [lo, hi] : on) a = a || (k >= lo && k <= hi);
    s.alarm.push_back(a);
    s.active.push_back(true);
  }
  return s;
}

DetectionResult Score(const Series& s, std::optional<double> onset, double window_s = 10.0) {
  DetectionParams p;
  p.window_s = window_s;
  return EvaluateDetection(s.t, s.alarm, s.active, onset, p);
}

// The verdict flags agree with the verdict, and a faulty run is exactly one of them.
void ExpectVerdict(const DetectionResult& r, RunVerdict v) {
  EXPECT_EQ(r.verdict, v) << ToString(r.verdict) << " vs " << ToString(v);
  EXPECT_EQ(r.false_alarm, v == RunVerdict::kFalseAlarm);
  EXPECT_EQ(r.detected, v == RunVerdict::kDetected);
  EXPECT_EQ(r.missed_detection, v == RunVerdict::kMissed);
  EXPECT_EQ(ScoreRun(r.alarms, 10.0) == RunVerdict::kFalseAlarm, r.false_alarm);
}

TEST(ScoringRule, AlarmBeforeOnsetOnlyIsAFalseAlarm) {
  const DetectionResult r = Score(Make({{30, 31}}), 5.0);  // 3.0 .. 3.1 s, onset 5 s
  ExpectVerdict(r, RunVerdict::kFalseAlarm);
  EXPECT_TRUE(r.alarms.alarm_before_onset);
  EXPECT_TRUE(std::isnan(r.alarms.delay_s));
  EXPECT_TRUE(std::isnan(r.detection_delay_s));
  EXPECT_NEAR(r.first_alarm_s, 3.0, kTimeTol);
}

TEST(ScoringRule, AlarmBeforeAndAfterOnsetIsAFalseAlarmNotADetection) {
  // A blip at 3.0 s, then 5.3 .. 5.8 s: the old rule called this detected (delay 0.3 s).
  const DetectionResult r = Score(Make({{30, 30}, {53, 58}}), 5.0);
  ExpectVerdict(r, RunVerdict::kFalseAlarm);
  EXPECT_NEAR(r.alarms.delay_s, 0.3, kTimeTol);  // the fact is kept ...
  EXPECT_TRUE(std::isnan(r.detection_delay_s));  // ... but it is no detection delay
  EXPECT_FALSE(DetectedWithin(r.alarms, 1.0));
  EXPECT_FALSE(DetectedWithin(r.alarms, 1e6));
  EXPECT_NEAR(r.time_under_alarm_before_onset_s, 0.1, kTimeTol);
  EXPECT_NEAR(r.time_under_alarm_after_onset_s, 0.6, kTimeTol);
  EXPECT_NEAR(r.time_under_alarm_s, 0.7, kTimeTol);
  EXPECT_EQ(r.alarm_episodes, 2);
}

TEST(ScoringRule, AlarmExactlyAtOnsetIsADetectionWithZeroDelay) {
  const DetectionResult r = Score(Make({{50, 52}}), 5.0);
  ExpectVerdict(r, RunVerdict::kDetected);
  EXPECT_NEAR(r.detection_delay_s, 0.0, kTimeTol);
  EXPECT_TRUE(DetectedWithin(r.alarms, 0.0));
  // One sample earlier is before the onset: a false alarm.
  ExpectVerdict(Score(Make({{49, 52}}), 5.0), RunVerdict::kFalseAlarm);
}

TEST(ScoringRule, WindowEndIsIncludedAndTheNextSampleIsNot) {
  // Onset 5 s, W = 1 s: an alarm at 6.0 s (δ = 1 s up to rounding of 60·0.1 − 5) is detected
  // within 1 s; one at 6.1 s is not, and is detected within 1.1 s.
  const DetectionResult at = Score(Make({{60, 60}}), 5.0, 1.0);
  ExpectVerdict(at, RunVerdict::kDetected);
  EXPECT_TRUE(DetectedWithin(at.alarms, 1.0));
  const DetectionResult after = Score(Make({{61, 61}}), 5.0, 1.0);
  ExpectVerdict(after, RunVerdict::kMissed);
  EXPECT_NEAR(after.detection_delay_s, 1.1, kTimeTol);  // a late alarm of a missed run
  EXPECT_FALSE(DetectedWithin(after.alarms, 1.0));
  EXPECT_TRUE(DetectedWithin(after.alarms, 1.1));
  // The tolerance is far below a sample: δ = W + 1e-6 is outside.
  AlarmOutcome a;
  a.fault_present = true;
  a.delay_s = 1.0 + 1e-6;
  EXPECT_FALSE(DetectedWithin(a, 1.0));
  a.delay_s = 1.0 + 1e-12;
  EXPECT_TRUE(DetectedWithin(a, 1.0));
}

TEST(ScoringRule, NoAlarmOrOnlyALateOneIsMissed) {
  DetectionResult r = Score(Make({}), 5.0);
  ExpectVerdict(r, RunVerdict::kMissed);
  EXPECT_TRUE(std::isnan(r.detection_delay_s));
  EXPECT_TRUE(std::isnan(r.first_alarm_s));
  r = Score(Make({{160, 161}}), 5.0);  // 11 s after the onset, beyond the 10 s window
  ExpectVerdict(r, RunVerdict::kMissed);
  EXPECT_NEAR(r.detection_delay_s, 11.0, kTimeTol);
  ExpectVerdict(Score(Make({{160, 161}}), 5.0, 12.0), RunVerdict::kDetected);
}

TEST(ScoringRule, RunEndingBeforeTheWindowEndsWithoutAlarmIsMissed) {
  // The series stops at 5.5 s, half a second into a 1 s window: what was not seen was not
  // detected.
  const Series s = Make({}, 55);
  ExpectVerdict(Score(s, 5.0, 1.0), RunVerdict::kMissed);
  // The same run with an alarm at its last sample (5.5 s) is detected.
  ExpectVerdict(Score(Make({{55, 55}}, 55), 5.0, 1.0), RunVerdict::kDetected);
  // An onset after the series' end: a faulty run with no sample after it, missed.
  ExpectVerdict(Score(s, 30.0, 1.0), RunVerdict::kMissed);
}

TEST(ScoringRule, FaultFreeRunsWithAndWithoutAlarm) {
  DetectionResult r = Score(Make({}), std::nullopt);
  ExpectVerdict(r, RunVerdict::kNoAlarm);
  EXPECT_FALSE(r.fault_present);
  EXPECT_NEAR(r.at_risk_s, 20.0, kTimeTol);  // 200 intervals of 0.1 s, all monitored
  r = Score(Make({{150, 150}, {199, 200}}), std::nullopt);  // ends alarmed: the last sample holds 0.1 s
  ExpectVerdict(r, RunVerdict::kFalseAlarm);
  EXPECT_TRUE(std::isnan(r.detection_delay_s));
  EXPECT_NEAR(r.time_under_alarm_s, 0.3, kTimeTol);
  EXPECT_NEAR(r.time_under_alarm_before_onset_s, 0.3, kTimeTol);
  EXPECT_EQ(r.alarm_episodes, 2);
  EXPECT_NEAR(r.at_risk_s, 15.0, kTimeTol);  // up to the first false alarm at 15 s
  // Detection windows do not apply: a fault-free run is never "detected".
  EXPECT_FALSE(DetectedWithin(r.alarms, 1e6));
  EXPECT_FALSE(DetectedWithin(Score(Make({}), std::nullopt).alarms, 1e6));
}

TEST(ScoringRule, OnlyActiveSamplesAlarmAndCountAtRisk) {
  Series s = Make({{30, 31}, {53, 53}});
  for (int k = 0; k <= 40; ++k) s.active[k] = false;  // the 3.0 s alarm falls where the monitor is off
  const DetectionResult r = Score(s, 5.0);
  ExpectVerdict(r, RunVerdict::kDetected);
  EXPECT_NEAR(r.first_alarm_s, 5.3, kTimeTol);
  EXPECT_NEAR(r.detection_delay_s, 0.3, kTimeTol);
  EXPECT_NEAR(r.at_risk_s, 0.9, kTimeTol);  // monitored [4.1, 5.0) before the onset
  // A fault-free run with an inactive tail: at risk only while active.
  Series f = Make({});
  for (int k = 150; k <= 200; ++k) f.active[k] = false;
  EXPECT_NEAR(Score(f, std::nullopt).at_risk_s, 15.0, kTimeTol);
}

TEST(ScoringRule, EitherAlarmIsTheRuleOfTheOrSeries) {
  // Heading alarms at 5.3 s, velocity before the onset at 3.0 s: the OR false-alarms.
  const DetectionResult h = Score(Make({{53, 53}}), 5.0), v = Score(Make({{30, 30}}), 5.0);
  std::vector<bool> either(h.alarms.fault_present ? 201 : 0);
  const Series sh = Make({{53, 53}}), sv = Make({{30, 30}});
  for (size_t k = 0; k < either.size(); ++k) either[k] = sh.alarm[k] || sv.alarm[k];
  const DetectionResult both = EvaluateDetection(sh.t, either, sh.active, 5.0, DetectionParams{});
  const AlarmOutcome e = EitherAlarm(h.alarms, v.alarms);
  EXPECT_EQ(e.alarm_before_onset, both.alarms.alarm_before_onset);
  EXPECT_NEAR(e.delay_s, both.alarms.delay_s, kTimeTol);
  EXPECT_EQ(ScoreRun(e, 10.0), RunVerdict::kFalseAlarm);
  EXPECT_EQ(ScoreRun(EitherAlarm(h.alarms, Score(Make({{70, 70}}), 5.0).alarms), 1.0), RunVerdict::kDetected);
}

TEST(EvaluateDetection, RejectsBadSeries) {
  EXPECT_THROW(EvaluateDetection({0.0, 0.1}, {true}, {true, true}, 0.0, DetectionParams{}), std::invalid_argument);
  EXPECT_THROW(EvaluateDetection({0.0, 0.1}, {true, true}, {true}, 0.0, DetectionParams{}), std::invalid_argument);
  EXPECT_THROW(EvaluateDetection({0.0, 0.0}, {true, false}, {true, true}, 0.0, DetectionParams{}),
               std::invalid_argument);
}

// Garwood's exact Poisson interval, against roots of the regularized incomplete gamma function
// P(X ≤ k | μ) = Q(k + 1, μ) found independently (mpmath, 30 digits), quoted to 7 significant
// digits.
constexpr double kGarwoodRelTol = 1e-5;

TEST(GarwoodInterval, KnownValues) {
  struct Case {
    long k;
    double lower, upper;
  };
  for (const Case& c : {Case{0, 0.0, 3.688879}, Case{1, 0.02531781, 5.571643}, Case{2, 0.2422093, 7.224688},
                        Case{5, 1.623486, 11.66833}, Case{10, 4.795389, 18.39036}, Case{100, 81.36399, 121.6268}}) {
    const CountInterval g = GarwoodInterval(c.k);
    EXPECT_NEAR(g.lower, c.lower, kGarwoodRelTol * std::max(c.lower, 1e-300)) << c.k;
    EXPECT_NEAR(g.upper, c.upper, kGarwoodRelTol * c.upper) << c.k;
  }
  EXPECT_THROW(GarwoodInterval(-1), std::invalid_argument);
  EXPECT_THROW(GarwoodInterval(1, 1.0), std::invalid_argument);
}

TEST(FalseAlarmsPerHour, ConstructedEnsemble) {
  // Four fault-free runs of 20 s (one false-alarms at 15 s) and four faulty runs with the onset
  // at 5 s (one false-alarms at 3.0 s, one alarms only after its onset): at risk 3·20 + 15 +
  // 3·5 + 3 = 93 s, 2 events.
  std::vector<DetectionResult> runs;
  for (int i = 0; i < 3; ++i) runs.push_back(Score(Make({}), std::nullopt));
  runs.push_back(Score(Make({{150, 150}}), std::nullopt));
  for (int i = 0; i < 2; ++i) runs.push_back(Score(Make({}), 5.0));
  runs.push_back(Score(Make({{30, 30}, {60, 60}}), 5.0));
  runs.push_back(Score(Make({{55, 56}}), 5.0));
  long events = 0;
  double at_risk = 0.0;
  for (const DetectionResult& r : runs) {
    events += r.false_alarm;
    at_risk += r.at_risk_s;
  }
  EXPECT_EQ(events, 2);
  EXPECT_NEAR(at_risk, 93.0, kTimeTol);
  const PoissonRate rate = FalseAlarmsPerHour(events, at_risk);
  const double hours = 93.0 / 3600.0;
  EXPECT_NEAR(rate.exposure_h, hours, 1e-12);
  EXPECT_NEAR(rate.per_hour, 2.0 / hours, 1e-9);
  EXPECT_NEAR(rate.lower, 0.2422093 / hours, kGarwoodRelTol * 0.2422093 / hours);
  EXPECT_NEAR(rate.upper, 7.224688 / hours, kGarwoodRelTol * 7.224688 / hours);
  // Without exposure: no estimate, or an infinite one after an alarm at the first sample.
  EXPECT_TRUE(std::isnan(FalseAlarmsPerHour(0, 0.0).per_hour));
  EXPECT_TRUE(std::isinf(FalseAlarmsPerHour(1, 0.0).per_hour));
  EXPECT_THROW(FalseAlarmsPerHour(-1, 1.0), std::invalid_argument);
  EXPECT_THROW(FalseAlarmsPerHour(1, -1.0), std::invalid_argument);
}

// Health 1.0 before 5 s, 0.5 during the fault, back to 1.0 from `back` on (with an optional
// early bounce into the band over [bounce_lo, bounce_hi)).
std::vector<double> HealthSeries(const std::vector<double>& t, double back, double bounce_lo = -1,
                                 double bounce_hi = -1) {
  std::vector<double> h;
  for (double ti : t) {
    double v = 1.0;
    if (ti >= 5.0 - 1e-9 && ti < back - 1e-9) v = 0.5;
    if (ti >= bounce_lo - 1e-9 && ti < bounce_hi - 1e-9) v = 0.98;
    h.push_back(v);
  }
  return h;
}

TEST(EvaluateHealthRecovery, RecoveryTimeWithHold) {
  const Series s = Make({});
  DetectionParams p;  // ε = 0.05, pre-fault window 2 s, hold 1 s
  HealthRecovery r = EvaluateHealthRecovery(s.t, HealthSeries(s.t, 8.0), 5.0, p);
  EXPECT_NEAR(r.prefault_level, 1.0, kTimeTol);
  EXPECT_TRUE(r.departed);
  EXPECT_TRUE(r.recovered);
  EXPECT_NEAR(r.recovery_time_s, 3.0, kTimeTol);
  // A 0.5 s bounce into the band at 6.0 s is shorter than the hold: recovery is still at 8 s.
  r = EvaluateHealthRecovery(s.t, HealthSeries(s.t, 8.0, 6.0, 6.5), 5.0, p);
  EXPECT_NEAR(r.recovery_time_s, 3.0, kTimeTol);
  p.recovery_hold_s = 0.0;  // without a hold, the bounce counts
  r = EvaluateHealthRecovery(s.t, HealthSeries(s.t, 8.0, 6.0, 6.5), 5.0, p);
  EXPECT_NEAR(r.recovery_time_s, 1.0, kTimeTol);
}

TEST(EvaluateHealthRecovery, NeverRecoversOrNeverDeparts) {
  const Series s = Make({});
  const DetectionParams p;
  HealthRecovery r = EvaluateHealthRecovery(s.t, HealthSeries(s.t, 1e9), 5.0, p);
  EXPECT_TRUE(r.departed);
  EXPECT_FALSE(r.recovered);
  EXPECT_TRUE(std::isnan(r.recovery_time_s));
  // Back at 19.5 s: the 1 s hold would run past the 20 s series end → not counted.
  r = EvaluateHealthRecovery(s.t, HealthSeries(s.t, 19.5), 5.0, p);
  EXPECT_FALSE(r.recovered);
  const std::vector<double> flat(s.t.size(), 0.9);
  r = EvaluateHealthRecovery(s.t, flat, 5.0, p);
  EXPECT_FALSE(r.departed);
  EXPECT_TRUE(r.recovered);
  EXPECT_EQ(r.recovery_time_s, 0.0);
  // Onset at the first sample: no pre-fault window to average.
  r = EvaluateHealthRecovery(s.t, flat, 0.0, p);
  EXPECT_TRUE(std::isnan(r.prefault_level));
  EXPECT_FALSE(r.recovered);
}

TEST(WilsonScoreInterval, KnownValues) {
  WilsonInterval w = WilsonScoreInterval(0, 10);
  EXPECT_EQ(w.lower, 0.0);
  EXPECT_NEAR(w.upper, 0.2775328, kWilsonTol);
  w = WilsonScoreInterval(5, 10);
  EXPECT_NEAR(w.lower, 0.2365931, kWilsonTol);
  EXPECT_NEAR(w.upper, 0.7634069, kWilsonTol);
  w = WilsonScoreInterval(10, 10);
  EXPECT_NEAR(w.lower, 0.7224672, kWilsonTol);
  EXPECT_NEAR(w.upper, 1.0, 1e-15);
  w = WilsonScoreInterval(3, 100);
  EXPECT_NEAR(w.lower, 0.0102545, kWilsonTol);
  EXPECT_NEAR(w.upper, 0.0845194, kWilsonTol);
  w = WilsonScoreInterval(0, 0);
  EXPECT_EQ(w.lower, 0.0);
  EXPECT_EQ(w.upper, 1.0);
  EXPECT_THROW(WilsonScoreInterval(11, 10), std::invalid_argument);
  EXPECT_THROW(WilsonScoreInterval(-1, 10), std::invalid_argument);
}

TEST(DetectionParams, ValidateNamesTheField) {
  DetectionParams p;
  p.window_s = 0.0;
  try {
    p.Validate("monitor.detection");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monitor.detection.window_s = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace roverhm
