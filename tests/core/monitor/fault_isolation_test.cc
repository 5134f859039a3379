// Fault isolation (core/monitor/fault_isolation.h) on synthetic traces: each row of the
// signature table, its precedence (first matching row wins), the evidence window, the ambiguity
// groups, "none" without an alarm (or with alarms only where the monitor is inactive), the
// length check; and ScoreIsolation against injected faults, wrong after a false alarm before
// the onset whatever the answer.
#include "core/monitor/fault_isolation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/plant/rover_state.h"

namespace roverhm {
namespace {

constexpr double kIsolationPeriod_s = 0.02;         // sample period [s]
constexpr int kSamples = 300;       // 6 s
constexpr double kWheelSpeed = 4.0;  // observer wheel speed U_ω [rad/s]

using F = ResidualFamily;

// Quiet traces: every residual 0, every threshold 1 (so z = R), the observer's values set,
// every sample active, no alarm.
IsolationTraces Quiet() {
  IsolationTraces tr;
  for (int k = 0; k < kSamples; ++k) tr.t_s.push_back(k * kIsolationPeriod_s);
  tr.active.assign(kSamples, 1);
  for (int c = 0; c < kResidualChannelCount; ++c) {
    tr.residual[c].assign(kSamples, 0.0);
    tr.threshold[c].assign(kSamples, 1.0);
    tr.alarm[c].assign(kSamples, 0);
    const F f = ChannelAt(c).family;
    tr.expected[c].assign(kSamples, f == F::kWheelSpeed ? kWheelSpeed : f == F::kMotorCurrent ? 0.3 : 6.0);
  }
  return tr;
}

int K(double t_s) { return static_cast<int>(std::lround(t_s / kIsolationPeriod_s)); }

// Channel c holds residual r from t_s on, alarming where |r| exceeds its threshold (1).
void Hold(IsolationTraces& tr, int c, double t_s, double r) {
  for (int k = K(t_s); k < kSamples; ++k) {
    tr.residual[c][k] = r;
    tr.alarm[c][k] = std::abs(r) > tr.threshold[c][k];
  }
}

// A per-wheel fault d on wheel w as the structured residuals see it (residuals.h): d on w,
// −d/2 on its two neighbours.
void WheelFault(IsolationTraces& tr, F f, int w, double t_s, double d) {
  for (int j = 3 * (w / 3); j < 3 * (w / 3) + 3; ++j) Hold(tr, ChannelIndex(f, j), t_s, j == w ? d : -0.5 * d);
}

const IsolationParams kParams;

TEST(IsolateFault, NoAlarmIsNone) {
  const IsolationResult r = IsolateFault(Quiet(), kParams);
  EXPECT_EQ(r.fault, "none");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_EQ(r.side, -1);
  EXPECT_TRUE(std::isnan(r.time_s));
  // Alarms where the monitor is inactive do not count.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kHeading, 0), 4.0, 2.0);
  for (int k = K(3.9); k < kSamples; ++k) tr.active[k] = 0;
  EXPECT_EQ(IsolateFault(tr, kParams).fault, "none");
}

TEST(IsolateFault, StoppedWheelIsMotorFailureOnThatWheel) {
  for (int w = 0; w < 6; ++w) {
    IsolationTraces tr = Quiet();
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -kWheelSpeed);  // locked: R ≈ −ω_obs
    WheelFault(tr, F::kMotorCurrent, w, 3.1, -0.4);        // no current through the dead motor
    const IsolationResult r = IsolateFault(tr, kParams);
    EXPECT_EQ(r.fault, "motor-failure") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3) << WheelName(w);
    EXPECT_NEAR(r.time_s, 3.0, 1e-12) << WheelName(w);
  }
}

TEST(IsolateFault, ExtraCurrentIsDegradationUnlessTheWheelIsBraked) {
  for (int w = 0; w < 6; ++w) {
    // Degradation: more current on the weakened motor, its wheel dragged along (z_ω > −0.5).
    IsolationTraces tr = Quiet();
    WheelFault(tr, F::kMotorCurrent, w, 3.0, 2.0);
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -0.4);  // below its threshold, z_ω = −0.4
    IsolationResult r = IsolateFault(tr, kParams);
    EXPECT_EQ(r.fault, "motor-degradation") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3);
    EXPECT_NEAR(r.time_s, 3.0, 1e-12);
    // Friction: the same current and the wheel braked (z_ω ≤ −0.5, still below its threshold).
    tr = Quiet();
    WheelFault(tr, F::kMotorCurrent, w, 3.0, 2.0);
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -0.8);
    r = IsolateFault(tr, kParams);
    EXPECT_EQ(r.fault, "friction") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3);
  }
  // The largest z_i picks the wheel when two currents alarm.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kMotorCurrent, 4), 3.0, 1.5);
  Hold(tr, ChannelIndex(F::kMotorCurrent, 1), 3.0, 2.5);
  EXPECT_EQ(IsolateFault(tr, kParams).wheel, 1);
  // Less current than expected is not a loaded motor: no actuator row matches, and nothing
  // else alarms, so it falls through to the velocity ambiguity group without a location.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kMotorCurrent, 2), 3.0, -2.0);
  const IsolationResult r = IsolateFault(tr, kParams);
  EXPECT_NE(r.fault, "motor-degradation");
  EXPECT_EQ(r.wheel, -1);
}

TEST(IsolateFault, SlowedWheelShortOfStoppedIsFriction) {
  for (int w = 0; w < 6; ++w) {
    IsolationTraces tr = Quiet();
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -1.5);  // alarms, but −1.5 > −0.5·4: not locked
    const IsolationResult r = IsolateFault(tr, kParams);
    EXPECT_EQ(r.fault, "friction") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3);
  }
  // locked_fraction moves the boundary: with 0.25, −1.5 < −0.25·4 reads as stopped.
  IsolationParams p;
  p.locked_fraction = 0.25;
  IsolationTraces tr = Quiet();
  WheelFault(tr, F::kWheelSpeed, 5, 3.0, -1.5);
  EXPECT_EQ(IsolateFault(tr, p).fault, "motor-failure");
}

TEST(IsolateFault, HeadingStepIsGyroOffsetAndRampIsGyroDrift) {
  const int h = ChannelIndex(F::kHeading, 0);
  IsolationTraces tr = Quiet();
  for (int c = 0; c < kResidualChannelCount; ++c) tr.threshold[c].assign(kSamples, 0.05);
  Hold(tr, h, 3.0, 0.17);  // a 10° step
  IsolationResult r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.fault, "gyro-offset");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_EQ(r.side, -1);
  EXPECT_NEAR(r.time_s, 3.0, 1e-12);
  // A ramp of 1°/s crosses the 0.05 rad threshold ~2.9 s after its start: no step.
  tr = Quiet();
  for (int c = 0; c < kResidualChannelCount; ++c) tr.threshold[c].assign(kSamples, 0.05);
  for (int k = K(1.0); k < kSamples; ++k) {
    tr.residual[h][k] = 0.01745 * (tr.t_s[k] - 1.0);
    tr.alarm[h][k] = tr.residual[h][k] > 0.05;
  }
  r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.fault, "gyro-drift");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_GT(r.time_s, 3.8);
  EXPECT_LT(r.time_s, 4.0);
  // A negative step is an offset as well.
  tr = Quiet();
  Hold(tr, h, 2.0, -2.0);  // threshold 1
  EXPECT_EQ(IsolateFault(tr, kParams).fault, "gyro-offset");
}

TEST(IsolateFault, EffortOrVelocityAloneAreAmbiguityGroups) {
  // Extra effort on the left: a weakened or dragging left side.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 0), 3.0, 1.5);
  IsolationResult r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.fault, "motor-degradation|friction");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_EQ(r.side, 0);
  EXPECT_NEAR(r.time_s, 3.0, 1e-12);
  // Less effort than expected on the left: the right side is the one that needs more.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 0), 3.0, -1.5);
  r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.fault, "motor-degradation|friction");
  EXPECT_EQ(r.side, 1);
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 1), 3.0, 1.5);
  EXPECT_EQ(IsolateFault(tr, kParams).side, 1);
  // Velocity alone: no location at all.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kVelocity, 0), 3.5, -1.5);
  r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.fault, "motor-degradation|friction");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_EQ(r.side, -1);
  EXPECT_NEAR(r.time_s, 3.5, 1e-12);
}

TEST(IsolateFault, FirstMatchingRowWinsWithinTheWindow) {
  // A stopped wheel with a heading alarm and effort alarms: the wheel row comes first.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kHeading, 0), 3.0, 2.0);
  Hold(tr, ChannelIndex(F::kEffort, 1), 3.0, 2.0);
  WheelFault(tr, F::kWheelSpeed, 4, 3.2, -kWheelSpeed);
  IsolationResult r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.fault, "motor-failure");
  EXPECT_EQ(r.wheel, 4);
  EXPECT_NEAR(r.time_s, 3.2, 1e-12);  // the deciding residual's first alarm
  // Heading before effort: a gyro fault that the controller answers with effort.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 0), 3.0, 2.0);
  Hold(tr, ChannelIndex(F::kHeading, 0), 3.1, 2.0);
  EXPECT_EQ(IsolateFault(tr, kParams).fault, "gyro-offset");
  // Evidence after the window (window_s = 1 after the first alarm at 3 s) is not read.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kHeading, 0), 3.0, 2.0);
  WheelFault(tr, F::kWheelSpeed, 1, 4.5, -kWheelSpeed);
  EXPECT_EQ(IsolateFault(tr, kParams).fault, "gyro-offset");
  IsolationParams wide;
  wide.window_s = 2.0;
  r = IsolateFault(tr, wide);
  EXPECT_EQ(r.fault, "motor-failure");
  EXPECT_EQ(r.wheel, 1);
}

TEST(IsolateFault, RejectsTracesOfDifferentLengthsAndBadParams) {
  IsolationTraces tr = Quiet();
  tr.threshold[ChannelIndex(F::kEffort, 1)].pop_back();
  try {
    IsolateFault(tr, kParams);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threshold has 299 samples, t_s has 300"), std::string::npos)
        << e.what();
  }
  tr = Quiet();
  tr.active.push_back(1);
  EXPECT_THROW(IsolateFault(tr, kParams), std::invalid_argument);
  tr = Quiet();
  tr.expected[0].clear();
  EXPECT_THROW(IsolateFault(tr, kParams), std::invalid_argument);
  IsolationParams bad;
  bad.window_s = 0.0;
  EXPECT_THROW(IsolateFault(Quiet(), bad), std::invalid_argument);
  bad = IsolationParams{};
  bad.locked_fraction = 1.5;
  EXPECT_THROW(IsolateFault(Quiet(), bad), std::invalid_argument);
  bad = IsolationParams{};
  bad.step_fraction = 0.0;
  EXPECT_THROW(IsolateFault(Quiet(), bad), std::invalid_argument);
}

IsolationResult Answer(const std::string& fault, int wheel, int side) {
  IsolationResult r;
  r.fault = fault;
  r.wheel = wheel;
  r.side = side;
  r.time_s = fault == "none" ? NAN : 3.0;
  return r;
}

// The alarm facts of a run whose alarms (if any) came at or after the onset.
AlarmOutcome NoFalseAlarm(const std::string& fault_type) {
  AlarmOutcome a;
  a.fault_present = fault_type != "none";
  a.delay_s = a.fault_present ? 0.5 : NAN;
  return a;
}

void ExpectScore(const IsolationScore& s, bool fault, bool wheel, bool side, const std::string& what) {
  EXPECT_EQ(s.fault, fault) << what;
  EXPECT_EQ(s.wheel, wheel) << what;
  EXPECT_EQ(s.side, side) << what;
}

TEST(ScoreIsolation, ClassWheelAndSide) {
  ExpectScore(ScoreIsolation(Answer("none", -1, -1), "none", -1, NoFalseAlarm("none")), true, true, true, "none/none");
  ExpectScore(ScoreIsolation(Answer("gyro-offset", -1, -1), "none", -1, NoFalseAlarm("none")), false, false, false,
              "a false isolation on a fault-free run");
  ExpectScore(ScoreIsolation(Answer("none", -1, -1), "motor-failure", 2, NoFalseAlarm("motor-failure")), false, false, false, "missed");
  // Wheel faults: the wheel, else its side.
  ExpectScore(ScoreIsolation(Answer("motor-failure", 2, 0), "motor-failure", 2, NoFalseAlarm("motor-failure")), true, true, true, "exact");
  ExpectScore(ScoreIsolation(Answer("motor-failure", 1, 0), "motor-failure", 2, NoFalseAlarm("motor-failure")), true, false, true,
              "neighbour on the same side");
  ExpectScore(ScoreIsolation(Answer("motor-failure", 4, 1), "motor-failure", 2, NoFalseAlarm("motor-failure")), true, false, false,
              "other side");
  ExpectScore(ScoreIsolation(Answer("motor-degradation", 2, 0), "motor-failure", 2, NoFalseAlarm("motor-failure")), false, false, false,
              "wrong class");
  // Sensor faults have no location.
  ExpectScore(ScoreIsolation(Answer("gyro-offset", -1, -1), "gyro-offset", -1, NoFalseAlarm("gyro-offset")), true, true, true, "gyro");
  ExpectScore(ScoreIsolation(Answer("gyro-drift", -1, -1), "gyro-offset", -1, NoFalseAlarm("gyro-offset")), false, false, false,
              "drift for offset");
}

TEST(ScoreIsolation, AmbiguityGroupMatchesEachMemberAndOnlyThem) {
  const IsolationResult right_side = Answer("motor-degradation|friction", -1, 1);
  ExpectScore(ScoreIsolation(right_side, "motor-degradation", 4, NoFalseAlarm("motor-degradation")), true, false, true, "member 1");
  ExpectScore(ScoreIsolation(right_side, "friction", 5, NoFalseAlarm("friction")), true, false, true, "member 2");
  ExpectScore(ScoreIsolation(right_side, "friction", 0, NoFalseAlarm("friction")), true, false, false, "member, other side");
  ExpectScore(ScoreIsolation(right_side, "motor-failure", 4, NoFalseAlarm("motor-failure")), false, false, false, "not a member");
  ExpectScore(ScoreIsolation(right_side, "degradation", 4, NoFalseAlarm("degradation")), false, false, false, "a substring is no member");
  ExpectScore(ScoreIsolation(right_side, "motor", 4, NoFalseAlarm("motor")), false, false, false, "a prefix is no member");
  // Without a side (the velocity row): the class only.
  ExpectScore(ScoreIsolation(Answer("motor-degradation|friction", -1, -1), "friction", 3, NoFalseAlarm("friction")), true, false,
              false, "no location");
}

TEST(ScoreIsolation, WrongAfterAnAlarmBeforeTheOnsetWhateverTheAnswer) {
  // Run 5000082 of results/montecarlo/paper: motor failure at 23.35 s, alarmed at 8.5 s; the
  // answer that alarm decided is wrong even when it names the injected fault and wheel.
  AlarmOutcome early;
  early.fault_present = true;
  early.alarm_before_onset = true;
  early.delay_s = 0.1;  // and an alarm after the onset too
  ExpectScore(ScoreIsolation(Answer("motor-failure", 2, 0), "motor-failure", 2, early), false, false, false,
              "right answer after a false alarm");
  ExpectScore(ScoreIsolation(Answer("motor-failure", 2, 0), "motor-failure", 2, NoFalseAlarm("motor-failure")),
              true, true, true, "the same answer without one");
  // A fault-free run that false-alarmed: wrong, whatever it answered.
  AlarmOutcome free_alarm;
  free_alarm.alarm_before_onset = true;
  ExpectScore(ScoreIsolation(Answer("none", -1, -1), "none", -1, free_alarm), false, false, false,
              "fault-free false alarm");
}

}  // namespace
}  // namespace roverhm
