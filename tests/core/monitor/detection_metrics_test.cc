// Detection metrics on constructed alarm and health series (docs/model.md §8) and the Wilson score
// interval (Wilson 1927) against values computed by hand from its formula.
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
  std::vector<bool> alarm;
};

// 0 .. 20 s at 0.1 s, alarmed on the given closed intervals of sample indices.
Series Make(const std::vector<std::pair<int, int>>& on) {
  Series s;
  for (int k = 0; k <= 200; ++k) {
    s.t.push_back(k * 0.1);
    bool a = false;
    for (auto [lo, hi] : on) a = a || (k >= lo && k <= hi);
    s.alarm.push_back(a);
  }
  return s;
}

TEST(EvaluateDetection, DelayFalseAlarmAndTimeUnderAlarm) {
  const Series s = Make({{30, 30}, {53, 58}});  // a blip at 3.0 s, then 5.3 .. 5.8 s
  const DetectionResult r = EvaluateDetection(s.t, s.alarm, 5.0, DetectionParams{});
  EXPECT_TRUE(r.fault_present);
  EXPECT_TRUE(r.any_alarm);
  EXPECT_NEAR(r.first_alarm_s, 3.0, kTimeTol);
  EXPECT_NEAR(r.detection_delay_s, 0.3, kTimeTol);
  EXPECT_TRUE(r.detected);
  EXPECT_FALSE(r.missed_detection);
  EXPECT_TRUE(r.false_alarm);  // the 3.0 s blip is before onset
  EXPECT_NEAR(r.time_under_alarm_before_onset_s, 0.1, kTimeTol);
  EXPECT_NEAR(r.time_under_alarm_after_onset_s, 0.6, kTimeTol);
  EXPECT_NEAR(r.time_under_alarm_s, 0.7, kTimeTol);
  EXPECT_EQ(r.alarm_episodes, 2);
}

TEST(EvaluateDetection, AlarmAtOnsetCountsAndMissedOutsideWindow) {
  Series s = Make({{50, 52}});
  DetectionResult r = EvaluateDetection(s.t, s.alarm, 5.0, DetectionParams{});
  EXPECT_NEAR(r.detection_delay_s, 0.0, kTimeTol);  // "at or after onset"
  EXPECT_FALSE(r.false_alarm);
  EXPECT_TRUE(r.detected);
  // First alarm 11 s after onset: delay reported, but outside the 10 s window → missed.
  s = Make({{160, 161}});
  r = EvaluateDetection(s.t, s.alarm, 5.0, DetectionParams{});
  EXPECT_NEAR(r.detection_delay_s, 11.0, kTimeTol);
  EXPECT_FALSE(r.detected);
  EXPECT_TRUE(r.missed_detection);
  DetectionParams wide;
  wide.window_s = 12.0;
  EXPECT_TRUE(EvaluateDetection(s.t, s.alarm, 5.0, wide).detected);
  // No alarm at all with a fault: missed, delay NaN.
  s = Make({});
  r = EvaluateDetection(s.t, s.alarm, 5.0, DetectionParams{});
  EXPECT_TRUE(std::isnan(r.detection_delay_s));
  EXPECT_TRUE(std::isnan(r.first_alarm_s));
  EXPECT_TRUE(r.missed_detection);
}

TEST(EvaluateDetection, FaultFreeRuns) {
  Series s = Make({});
  DetectionResult r = EvaluateDetection(s.t, s.alarm, std::nullopt, DetectionParams{});
  EXPECT_FALSE(r.fault_present);
  EXPECT_FALSE(r.false_alarm);
  EXPECT_FALSE(r.missed_detection);
  EXPECT_FALSE(r.detected);
  s = Make({{150, 150}, {199, 200}});  // ends alarmed: the last sample holds 0.1 s
  r = EvaluateDetection(s.t, s.alarm, std::nullopt, DetectionParams{});
  EXPECT_TRUE(r.false_alarm);
  EXPECT_TRUE(std::isnan(r.detection_delay_s));
  EXPECT_NEAR(r.time_under_alarm_s, 0.3, kTimeTol);
  EXPECT_NEAR(r.time_under_alarm_before_onset_s, 0.3, kTimeTol);
  EXPECT_EQ(r.alarm_episodes, 2);
}

TEST(EvaluateDetection, RejectsBadSeries) {
  EXPECT_THROW(EvaluateDetection({0.0, 0.1}, {true}, 0.0, DetectionParams{}), std::invalid_argument);
  EXPECT_THROW(EvaluateDetection({0.0, 0.0}, {true, false}, 0.0, DetectionParams{}), std::invalid_argument);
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
