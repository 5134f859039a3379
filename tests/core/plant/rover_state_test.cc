// State layout: names, units, wheel names and offsets.
#include "core/plant/rover_state.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace roverhm {
namespace {

TEST(RoverState, NamesAndUnitsCoverEveryStateOnce) {
  const auto names = RoverState::StateNames();
  const auto units = RoverState::StateUnits();
  ASSERT_EQ(static_cast<int>(names.size()), RoverState::kSize);
  ASSERT_EQ(static_cast<int>(units.size()), RoverState::kSize);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_EQ(names[RoverState::kYaw], "yaw");
  EXPECT_EQ(names[RoverState::WheelSpeed(Wheel::kFrontLeft)], "omega_front-left");
  EXPECT_EQ(names[RoverState::MotorCurrent(Wheel::kRearRight)], "current_rear-right");
  EXPECT_EQ(units[RoverState::kU], "m/s");
  EXPECT_EQ(units[RoverState::MotorCurrent(0)], "A");
  EXPECT_EQ(RoverState::StateNames("observer.")[0], "observer.x");
}

TEST(RoverState, WheelNamesRoundTrip) {
  for (int i = 0; i < kWheelCount; ++i) EXPECT_EQ(Index(ParseWheel(WheelName(i))), i);
  EXPECT_STREQ(WheelName(Wheel::kMiddleRight), "middle-right");
  EXPECT_THROW(ParseWheel("front-centre"), std::invalid_argument);
  EXPECT_THROW(WheelName(6), std::out_of_range);
  EXPECT_TRUE(IsLeft(Index(Wheel::kRearLeft)));
  EXPECT_FALSE(IsLeft(Index(Wheel::kFrontRight)));
}

TEST(RoverState, LayoutShiftsEveryIndexByItsOffset) {
  const RoverStateLayout a{0}, b{RoverState::kSize + 5};
  EXPECT_EQ(b.X() - a.X(), b.offset);
  EXPECT_EQ(b.R() - a.R(), b.offset);
  EXPECT_EQ(b.WheelSpeed(3) - a.WheelSpeed(3), b.offset);
  EXPECT_EQ(b.MotorCurrent(5), b.offset + 23);
  EXPECT_EQ(b.End() - b.Begin(), RoverState::kSize);
}

}  // namespace
}  // namespace roverhm
