// Fault isolation (core/monitor/fault_isolation.h) on synthetic traces: each row of the
// signature table, its precedence (first matching row wins), the evidence window, the ambiguity
// groups, "none" without an alarm (or with alarms only where the monitor is inactive), the
// length check; the revisions of the first decision by later evidence (more specific rows,
// stronger peaks by the ratio, no flip-flop, their times); and ScoreIsolation against injected
// faults, wrong after a false alarm before the onset whatever the answer.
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
  const IsolationDecision r = IsolateFault(Quiet(), kParams).Final();
  EXPECT_EQ(r.fault, "none");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_EQ(r.side, -1);
  EXPECT_TRUE(std::isnan(r.time_s));
  // Alarms where the monitor is inactive do not count.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kHeading, 0), 4.0, 2.0);
  for (int k = K(3.9); k < kSamples; ++k) tr.active[k] = 0;
  EXPECT_EQ(IsolateFault(tr, kParams).Final().fault, "none");
}

TEST(IsolateFault, StoppedWheelIsMotorFailureOnThatWheel) {
  for (int w = 0; w < 6; ++w) {
    IsolationTraces tr = Quiet();
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -kWheelSpeed);  // locked: R ≈ −ω_obs
    WheelFault(tr, F::kMotorCurrent, w, 3.1, -0.4);        // no current through the dead motor
    const IsolationDecision r = IsolateFault(tr, kParams).Final();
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
    IsolationDecision r = IsolateFault(tr, kParams).Final();
    EXPECT_EQ(r.fault, "motor-degradation") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3);
    EXPECT_NEAR(r.time_s, 3.0, 1e-12);
    // Friction: the same current and the wheel braked (z_ω ≤ −0.5, still below its threshold).
    tr = Quiet();
    WheelFault(tr, F::kMotorCurrent, w, 3.0, 2.0);
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -0.8);
    r = IsolateFault(tr, kParams).Final();
    EXPECT_EQ(r.fault, "friction") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3);
  }
  // The largest z_i picks the wheel when two currents alarm.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kMotorCurrent, 4), 3.0, 1.5);
  Hold(tr, ChannelIndex(F::kMotorCurrent, 1), 3.0, 2.5);
  EXPECT_EQ(IsolateFault(tr, kParams).Final().wheel, 1);
  // Less current than expected is not a loaded motor: no actuator row matches, and nothing
  // else alarms, so it falls through to the velocity ambiguity group without a location.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kMotorCurrent, 2), 3.0, -2.0);
  const IsolationDecision r = IsolateFault(tr, kParams).Final();
  EXPECT_NE(r.fault, "motor-degradation");
  EXPECT_EQ(r.wheel, -1);
}

TEST(IsolateFault, SlowedWheelShortOfStoppedIsFriction) {
  for (int w = 0; w < 6; ++w) {
    IsolationTraces tr = Quiet();
    WheelFault(tr, F::kWheelSpeed, w, 3.0, -1.5);  // alarms, but −1.5 > −0.5·4: not locked
    const IsolationDecision r = IsolateFault(tr, kParams).Final();
    EXPECT_EQ(r.fault, "friction") << WheelName(w);
    EXPECT_EQ(r.wheel, w) << WheelName(w);
    EXPECT_EQ(r.side, w / 3);
  }
  // locked_fraction moves the boundary: with 0.25, −1.5 < −0.25·4 reads as stopped.
  IsolationParams p;
  p.locked_fraction = 0.25;
  IsolationTraces tr = Quiet();
  WheelFault(tr, F::kWheelSpeed, 5, 3.0, -1.5);
  EXPECT_EQ(IsolateFault(tr, p).Final().fault, "motor-failure");
}

TEST(IsolateFault, HeadingStepIsGyroOffsetAndRampIsGyroDrift) {
  const int h = ChannelIndex(F::kHeading, 0);
  IsolationTraces tr = Quiet();
  for (int c = 0; c < kResidualChannelCount; ++c) tr.threshold[c].assign(kSamples, 0.05);
  Hold(tr, h, 3.0, 0.17);  // a 10° step
  IsolationDecision r = IsolateFault(tr, kParams).Final();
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
  r = IsolateFault(tr, kParams).Final();
  EXPECT_EQ(r.fault, "gyro-drift");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_GT(r.time_s, 3.8);
  EXPECT_LT(r.time_s, 4.0);
  // A negative step is an offset as well.
  tr = Quiet();
  Hold(tr, h, 2.0, -2.0);  // threshold 1
  EXPECT_EQ(IsolateFault(tr, kParams).Final().fault, "gyro-offset");
}

TEST(IsolateFault, EffortOrVelocityAloneAreAmbiguityGroups) {
  // Extra effort on the left: a weakened or dragging left side.
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 0), 3.0, 1.5);
  IsolationDecision r = IsolateFault(tr, kParams).Final();
  EXPECT_EQ(r.fault, "motor-degradation|friction");
  EXPECT_EQ(r.wheel, -1);
  EXPECT_EQ(r.side, 0);
  EXPECT_NEAR(r.time_s, 3.0, 1e-12);
  // Less effort than expected on the left: the right side is the one that needs more.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 0), 3.0, -1.5);
  r = IsolateFault(tr, kParams).Final();
  EXPECT_EQ(r.fault, "motor-degradation|friction");
  EXPECT_EQ(r.side, 1);
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 1), 3.0, 1.5);
  EXPECT_EQ(IsolateFault(tr, kParams).Final().side, 1);
  // Velocity alone: no location at all.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kVelocity, 0), 3.5, -1.5);
  r = IsolateFault(tr, kParams).Final();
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
  IsolationDecision r = IsolateFault(tr, kParams).Final();
  EXPECT_EQ(r.fault, "motor-failure");
  EXPECT_EQ(r.wheel, 4);
  EXPECT_NEAR(r.time_s, 3.2, 1e-12);  // the deciding residual's first alarm
  // Heading before effort: a gyro fault that the controller answers with effort.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kEffort, 0), 3.0, 2.0);
  Hold(tr, ChannelIndex(F::kHeading, 0), 3.1, 2.0);
  EXPECT_EQ(IsolateFault(tr, kParams).Final().fault, "gyro-offset");
  // Evidence after the window (window_s = 1 after the first alarm at 3 s) is not read by the
  // first decision (the revisions read it: IsolationRevisions below); a wider window reads it.
  tr = Quiet();
  Hold(tr, ChannelIndex(F::kHeading, 0), 3.0, 2.0);
  WheelFault(tr, F::kWheelSpeed, 1, 4.5, -kWheelSpeed);
  EXPECT_EQ(IsolateFault(tr, kParams).First().fault, "gyro-offset");
  IsolationParams wide;
  wide.window_s = 2.0;
  const IsolationResult w = IsolateFault(tr, wide);
  EXPECT_EQ(w.First().fault, "motor-failure");
  EXPECT_EQ(w.First().wheel, 1);
  EXPECT_EQ(w.Revisions(), 0);
}

// Time-of-decision tolerance: decisions are made at samples, t_k = k·T exactly up to rounding.
constexpr double kTimeTol_s = 1e-9;

TEST(IsolationRevisions, EarlyHeadingAlarmRevisedToMotorFailureWhenTheWheelStops) {
  // A heading alarm at 3 s (an early false alarm or the veer of a failing wheel) decides
  // gyro-offset at 4 s; the rear-left wheel's speed residual drops to −ω_obs at 5.5 s.
  const int rl = 2;
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kHeading, 0), 3.0, 2.0);
  WheelFault(tr, F::kWheelSpeed, rl, 5.5, -kWheelSpeed);
  const IsolationResult r = IsolateFault(tr, kParams);
  ASSERT_EQ(r.decisions.size(), 2u);
  EXPECT_EQ(r.First().fault, "gyro-offset");
  EXPECT_NEAR(r.First().decided_s, 4.0, kTimeTol_s);  // t_a + window_s
  EXPECT_NEAR(r.First().time_s, 3.0, kTimeTol_s);
  EXPECT_EQ(r.First().row, 4);
  const IsolationDecision& f = r.Final();
  EXPECT_EQ(f.fault, "motor-failure");
  EXPECT_EQ(f.wheel, rl);
  EXPECT_EQ(f.side, 0);
  EXPECT_EQ(f.row, 1);
  EXPECT_NEAR(f.time_s, 5.5, kTimeTol_s);     // the wheel's first alarm
  EXPECT_NEAR(f.decided_s, 5.5, kTimeTol_s);  // revised at the sample the evidence arrived
  EXPECT_NEAR(f.strength, kWheelSpeed, 1e-12);  // |z| with threshold 1
  EXPECT_NE(f.evidence.find("wheel_speed.rear-left"), std::string::npos) << f.evidence;
  EXPECT_EQ(r.Revisions(), 1);
  // Scored: the first decision wrong, the final one right, on the same run's alarms (the
  // heading alarm came after the onset at 2 s here).
  AlarmOutcome a;
  a.fault_present = true;
  a.delay_s = 1.0;
  const IsolationScore first = ScoreIsolation(r.First(), "motor-failure", rl, a);
  const IsolationScore final_score = ScoreIsolation(r.Final(), "motor-failure", rl, a);
  EXPECT_FALSE(first.fault);
  EXPECT_FALSE(first.wheel);
  EXPECT_TRUE(final_score.fault);
  EXPECT_TRUE(final_score.wheel);
  EXPECT_TRUE(final_score.side);
  // An alarm before the onset makes both wrong (the scoring rule does not change).
  a.alarm_before_onset = true;
  EXPECT_FALSE(ScoreIsolation(r.Final(), "motor-failure", rl, a).wheel);
  EXPECT_FALSE(ScoreIsolation(r.First(), "motor-failure", rl, a).wheel);
}

TEST(IsolationRevisions, VelocityOnlyFirstDecisionRevisedByAPerWheelCurrent) {
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kVelocity, 0), 2.0, -1.5);
  WheelFault(tr, F::kMotorCurrent, 4, 3.5, 2.5);
  const IsolationResult r = IsolateFault(tr, kParams);
  ASSERT_EQ(r.decisions.size(), 2u);
  EXPECT_EQ(r.First().fault, "motor-degradation|friction");
  EXPECT_EQ(r.First().row, 6);
  EXPECT_EQ(r.Final().fault, "motor-degradation");
  EXPECT_EQ(r.Final().wheel, 4);
  EXPECT_NEAR(r.Final().decided_s, 3.5, kTimeTol_s);
}

// A more specific row revises only on a peak ρ times as strong as the decision's (header,
// "revisions"): the development set's case, a strong per-wheel current (degradation of the
// middle-left wheel, |z| = 8) and later a weak "stopped" reading of its neighbour (R = -2.5 <
// -0.5 U, |z| = 2.5), then one of the wheel itself just stronger (|z| = 9 < 1.5 · 8). A stopped
// reading at |z| = 13 ≥ 12 revises.
TEST(IsolationRevisions, AMoreSpecificRowNeedsThePeakToGrowByTheRatio) {
  IsolationTraces tr = Quiet();
  WheelFault(tr, F::kMotorCurrent, 1, 2.0, 8.0);
  Hold(tr, ChannelIndex(F::kWheelSpeed, 0), 4.0, -2.5);
  const IsolationResult weak = IsolateFault(tr, kParams);
  ASSERT_EQ(weak.decisions.size(), 1u);
  EXPECT_EQ(weak.Final().fault, "motor-degradation");
  EXPECT_EQ(weak.Final().wheel, 1);
  Hold(tr, ChannelIndex(F::kWheelSpeed, 1), 4.5, -9.0);
  EXPECT_EQ(IsolateFault(tr, kParams).decisions.size(), 1u);
  Hold(tr, ChannelIndex(F::kWheelSpeed, 1), 5.0, -13.0);
  const IsolationResult strong = IsolateFault(tr, kParams);
  ASSERT_EQ(strong.decisions.size(), 2u);
  EXPECT_EQ(strong.Final().fault, "motor-failure");
  EXPECT_EQ(strong.Final().wheel, 1);
  EXPECT_NEAR(strong.Final().decided_s, 5.0, kTimeTol_s);
}

TEST(IsolationRevisions, NoRevisionWhenLaterEvidenceAgrees) {
  // A stopped front-right wheel decided at once; its current, the heading, the effort and the
  // velocity alarm later, and the wheel's own residual keeps growing: one decision.
  const int fr = 3;
  IsolationTraces tr = Quiet();
  WheelFault(tr, F::kWheelSpeed, fr, 3.0, -0.8 * kWheelSpeed);
  WheelFault(tr, F::kWheelSpeed, fr, 5.0, -kWheelSpeed);
  WheelFault(tr, F::kMotorCurrent, fr, 4.5, -0.4);
  Hold(tr, ChannelIndex(F::kHeading, 0), 4.6, 3.0);
  Hold(tr, ChannelIndex(F::kEffort, 1), 4.7, 2.0);
  Hold(tr, ChannelIndex(F::kVelocity, 0), 4.8, -2.0);
  const IsolationResult r = IsolateFault(tr, kParams);
  ASSERT_EQ(r.decisions.size(), 1u);
  EXPECT_EQ(r.Final().fault, "motor-failure");
  EXPECT_EQ(r.Final().wheel, fr);
  EXPECT_NEAR(r.Final().decided_s, 4.0, kTimeTol_s);
  // Less specific evidence after a wheel-level decision does not revise it either, however
  // strong: a heading step of 50 thresholds after a slowed-wheel (friction) decision.
  tr = Quiet();
  WheelFault(tr, F::kWheelSpeed, 0, 3.0, -1.5);
  Hold(tr, ChannelIndex(F::kHeading, 0), 5.0, 50.0);
  const IsolationResult h = IsolateFault(tr, kParams);
  EXPECT_EQ(h.Revisions(), 0);
  EXPECT_EQ(h.Final().fault, "friction");
}

TEST(IsolationRevisions, AStrongerWheelOfTheSameRowNeedsTheRatio) {
  // Slowed wheel 1 (z = −1.2) decides friction on the middle-left wheel; wheel 5 later slows to
  // z = −1.6 < 1.5·1.2: no revision; then to z = −1.9 ≥ 1.8: revised to wheel 5 (all short of
  // the stopped level −0.5·4).
  IsolationTraces tr = Quiet();
  Hold(tr, ChannelIndex(F::kWheelSpeed, 1), 3.0, -1.2);
  Hold(tr, ChannelIndex(F::kWheelSpeed, 5), 4.5, -1.6);
  IsolationResult r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.Revisions(), 0);
  EXPECT_EQ(r.Final().wheel, 1);
  Hold(tr, ChannelIndex(F::kWheelSpeed, 5), 5.5, -1.9);
  r = IsolateFault(tr, kParams);
  ASSERT_EQ(r.Revisions(), 1);
  EXPECT_EQ(r.First().wheel, 1);
  EXPECT_EQ(r.Final().fault, "friction");
  EXPECT_EQ(r.Final().wheel, 5);
  EXPECT_EQ(r.Final().row, 3);
  EXPECT_NEAR(r.Final().decided_s, 5.5, kTimeTol_s);
  EXPECT_NEAR(r.Final().time_s, 4.5, kTimeTol_s);  // wheel 5's first alarm
  // The ratio is a parameter: with ρ = 1.2 the z = −1.6 wheel already replaces the first.
  IsolationParams p;
  p.revision_ratio = 1.2;
  r = IsolateFault(tr, p);
  ASSERT_EQ(r.Revisions(), 1);
  EXPECT_EQ(r.Final().wheel, 5);
  EXPECT_NEAR(r.Final().decided_s, 4.5, kTimeTol_s);
}

TEST(IsolationRevisions, NoFlipFlopOnAlternatingWeakEvidence) {
  // Two wheels on different sides take turns at slightly larger slow-downs every second
  // (z = −1.20, −1.25, …, −1.65): each new peak beats the other wheel's, but never by the
  // ratio 1.5 over the decision in force (1.25, from the first window), so it stands.
  IsolationTraces tr = Quiet();
  const int a = ChannelIndex(F::kWheelSpeed, 0), b = ChannelIndex(F::kWheelSpeed, 4);
  double z = 1.2;
  for (double t = 1.0; t < 5.9; t += 0.5, z += 0.05) {
    const int c = (K(t) / K(0.5)) % 2 == 0 ? a : b;
    for (int k = K(t); k < K(t + 0.2); ++k) {  // a 0.2 s pulse, then back to quiet
      tr.residual[c][k] = -z;
      tr.alarm[c][k] = 1;
    }
  }
  const IsolationResult r = IsolateFault(tr, kParams);
  EXPECT_EQ(r.Revisions(), 0);
  EXPECT_EQ(r.Final().fault, "friction");
  // Without the ratio (ρ just above 1) the same evidence flips the wheel at nearly every pulse:
  // the guard is what holds it.
  IsolationParams loose;
  loose.revision_ratio = 1.0 + 1e-9;
  EXPECT_GE(IsolateFault(tr, loose).Revisions(), 5);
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
  bad = IsolationParams{};
  bad.revision_ratio = 1.0;  // ρ ≤ 1 could replace a decision by an equally strong one
  EXPECT_THROW(IsolateFault(Quiet(), bad), std::invalid_argument);
}

IsolationDecision Answer(const std::string& fault, int wheel, int side) {
  IsolationDecision r;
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
  const IsolationDecision right_side = Answer("motor-degradation|friction", -1, 1);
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
