// Actuator-level residuals (core/monitor/residuals.h): the structured per-wheel construction
// R_i = d_i − mean_{j ∈ side(i), j≠i} d_j cancels a common-mode deviation of a side exactly,
// leaves a single-wheel deviation d at full size on its wheel with −d/2 on its two neighbours,
// and the effort residual is the difference of the commanded voltages; the channel index, its
// family/index and its name agree over all 16 channels.
#include "core/monitor/residuals.h"

#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/plant/rover_state.h"

namespace roverhm {
namespace {

constexpr int kActuator = kResidualChannelCount - kPaperChannelCount;  // 14 entries

// Observer signals whose values and sums are exact in binary (dyadic fractions), so that the
// cancellation can be checked with == rather than a tolerance.
ActuatorSignals DyadicObserver() {
  ActuatorSignals o;
  const double w[6] = {3.25, 3.5, 3.75, 2.5, 2.25, 2.0};
  const double i[6] = {0.375, 0.5, 0.625, 0.25, 0.125, 0.75};
  for (int k = 0; k < 6; ++k) {
    o.wheel_speed_rad_s[k] = w[k];
    o.motor_current_A[k] = i[k];
  }
  o.voltage_V[0] = 6.5;
  o.voltage_V[1] = 5.75;
  return o;
}

int At(ResidualFamily f, int index) { return ChannelIndex(f, index) - kPaperChannelCount; }

TEST(ActuatorResiduals, CommonModeDeviationOfASideCancelsExactly) {
  const ActuatorSignals obs = DyadicObserver();
  ActuatorSignals real = obs;
  // A whole side moves alike (a turn started a few samples apart, a slope): +0.5 rad/s and
  // +0.125 A on the left wheels, −0.75 rad/s and +0.25 A on the right ones.
  for (int w = 0; w < 6; ++w) {
    real.wheel_speed_rad_s[w] += w < 3 ? 0.5 : -0.75;
    real.motor_current_A[w] += w < 3 ? 0.125 : 0.25;
  }
  double r[kActuator], u[kActuator];
  CalcActuatorResiduals(real, obs, r, u);
  for (int w = 0; w < 6; ++w) {
    EXPECT_EQ(r[At(ResidualFamily::kWheelSpeed, w)], 0.0) << WheelName(w);
    EXPECT_EQ(r[At(ResidualFamily::kMotorCurrent, w)], 0.0) << WheelName(w);
    // U: the observer's value of the same quantity.
    EXPECT_EQ(u[At(ResidualFamily::kWheelSpeed, w)], obs.wheel_speed_rad_s[w]);
    EXPECT_EQ(u[At(ResidualFamily::kMotorCurrent, w)], obs.motor_current_A[w]);
  }
  // Arbitrary (non-dyadic) values: cancellation up to the rounding of the differences.
  ActuatorSignals o2, r2;
  for (int w = 0; w < 6; ++w) {
    o2.wheel_speed_rad_s[w] = 3.1 + 0.137 * w;
    o2.motor_current_A[w] = 0.41 - 0.029 * w;
    r2.wheel_speed_rad_s[w] = o2.wheel_speed_rad_s[w] + (w < 3 ? 0.3 : -0.7);
    r2.motor_current_A[w] = o2.motor_current_A[w] + (w < 3 ? 0.11 : 0.07);
  }
  CalcActuatorResiduals(r2, o2, r, u);
  constexpr double kRounding = 1e-14;  // a few ulps of the ~4 rad/s operands
  for (int w = 0; w < 6; ++w) {
    EXPECT_NEAR(r[At(ResidualFamily::kWheelSpeed, w)], 0.0, kRounding) << WheelName(w);
    EXPECT_NEAR(r[At(ResidualFamily::kMotorCurrent, w)], 0.0, kRounding) << WheelName(w);
  }
}

TEST(ActuatorResiduals, SingleWheelDeviationIsFullOnItsWheelAndMinusHalfOnItsNeighbours) {
  const ActuatorSignals obs = DyadicObserver();
  for (ResidualFamily f : {ResidualFamily::kWheelSpeed, ResidualFamily::kMotorCurrent}) {
    for (int w = 0; w < 6; ++w) {
      SCOPED_TRACE(std::string(ToString(f)) + " " + WheelName(w));
      ActuatorSignals real = obs;
      const double d = f == ResidualFamily::kWheelSpeed ? -3.25 : 0.5;  // locked wheel, overload
      (f == ResidualFamily::kWheelSpeed ? real.wheel_speed_rad_s : real.motor_current_A)[w] += d;
      double r[kActuator], u[kActuator];
      CalcActuatorResiduals(real, obs, r, u);
      for (int j = 0; j < 6; ++j) {
        const double expected = j == w ? d : (j / 3 == w / 3 ? -0.5 * d : 0.0);
        EXPECT_EQ(r[At(f, j)], expected) << "at " << WheelName(j);
      }
      // The other per-wheel family and the effort are untouched.
      const ResidualFamily other =
          f == ResidualFamily::kWheelSpeed ? ResidualFamily::kMotorCurrent : ResidualFamily::kWheelSpeed;
      for (int j = 0; j < 6; ++j) EXPECT_EQ(r[At(other, j)], 0.0);
      EXPECT_EQ(r[At(ResidualFamily::kEffort, 0)], 0.0);
      EXPECT_EQ(r[At(ResidualFamily::kEffort, 1)], 0.0);
    }
  }
}

TEST(ActuatorResiduals, EffortIsTheDifferenceOfTheCommandedVoltages) {
  const ActuatorSignals obs = DyadicObserver();
  ActuatorSignals real = obs;
  real.voltage_V[0] = 7.25;  // +0.75 V on the left
  real.voltage_V[1] = 5.5;   // −0.25 V on the right
  double r[kActuator], u[kActuator];
  CalcActuatorResiduals(real, obs, r, u);
  EXPECT_EQ(r[At(ResidualFamily::kEffort, 0)], 0.75);
  EXPECT_EQ(r[At(ResidualFamily::kEffort, 1)], -0.25);
  EXPECT_EQ(u[At(ResidualFamily::kEffort, 0)], 6.5);
  EXPECT_EQ(u[At(ResidualFamily::kEffort, 1)], 5.75);
  for (int w = 0; w < 6; ++w) {
    EXPECT_EQ(r[At(ResidualFamily::kWheelSpeed, w)], 0.0);
    EXPECT_EQ(r[At(ResidualFamily::kMotorCurrent, w)], 0.0);
  }
}

TEST(ResidualChannels, IndexFamilyAndNameAgreeOverAllChannels) {
  int total = 0;
  for (ResidualFamily f : kResidualFamilies) {
    EXPECT_EQ(FirstChannel(f), total) << ToString(f);
    total += ChannelCount(f);
  }
  EXPECT_EQ(total, kResidualChannelCount);
  EXPECT_EQ(FirstChannel(ResidualFamily::kWheelSpeed), kPaperChannelCount);
  std::set<std::string> names;
  for (int c = 0; c < kResidualChannelCount; ++c) {
    const ResidualChannel ch = ChannelAt(c);
    ASSERT_GE(ch.index, 0) << c;
    ASSERT_LT(ch.index, ChannelCount(ch.family)) << c;
    EXPECT_EQ(ChannelIndex(ch.family, ch.index), c);
    EXPECT_EQ(IsActuatorFamily(ch.family), c >= kPaperChannelCount) << c;
    const std::string name = ChannelName(c);
    names.insert(name);
    std::string expected = ToString(ch.family);
    if (ch.family == ResidualFamily::kWheelSpeed || ch.family == ResidualFamily::kMotorCurrent)
      expected += std::string(".") + WheelName(ch.index);
    else if (ch.family == ResidualFamily::kEffort)
      expected += std::string(".") + SideName(ch.index);
    EXPECT_EQ(name, expected) << c;
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(kResidualChannelCount));  // all distinct
  EXPECT_EQ(ChannelName(0), "heading");
  EXPECT_EQ(ChannelName(1), "velocity");
  EXPECT_EQ(ChannelName(2), "wheel_speed.front-left");
  EXPECT_EQ(ChannelName(7), "wheel_speed.rear-right");
  EXPECT_EQ(ChannelName(8), "motor_current.front-left");
  EXPECT_EQ(ChannelName(13), "motor_current.rear-right");
  EXPECT_EQ(ChannelName(14), "effort.left");
  EXPECT_EQ(ChannelName(15), "effort.right");
  EXPECT_THROW(ChannelName(-1), std::out_of_range);
  EXPECT_THROW(ChannelName(kResidualChannelCount), std::out_of_range);
  EXPECT_STREQ(UnitOf(ResidualFamily::kHeading), "rad");
  EXPECT_STREQ(UnitOf(ResidualFamily::kWheelSpeed), "rad/s");
  EXPECT_STREQ(UnitOf(ResidualFamily::kMotorCurrent), "A");
  EXPECT_STREQ(UnitOf(ResidualFamily::kEffort), "V");
}

}  // namespace
}  // namespace roverhm
