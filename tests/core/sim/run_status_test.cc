// How a run ended: one enum, one text per value, one mapping from the rover's root witnesses.
#include "core/sim/run_status.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "core/plant/rover_model.h"

namespace roverhm {
namespace {

TEST(RunStatus, TextRoundTripsForEveryStatus) {
  std::set<std::string> texts;
  for (RunStatus s : kRunStatuses) {
    EXPECT_TRUE(texts.insert(ToString(s)).second) << ToString(s);
    EXPECT_EQ(ParseRunStatus(ToString(s), "test"), s);
  }
  EXPECT_EQ(ParseRunStatus("left-terrain", "test"), RunStatus::kLeftTerrain);
}

TEST(RunStatus, ParseNamesTheContextAndTheAllowedTexts) {
  try {
    ParseRunStatus("tip-over", "study.sqlite run 7");
    FAIL() << "tip-over alone is not a status";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("study.sqlite run 7"), std::string::npos) << m;
    EXPECT_NE(m.find("'tip-over'"), std::string::npos) << m;
    EXPECT_NE(m.find("tip-over-roll|tip-over-pitch"), std::string::npos) << m;
  }
}

TEST(RunStatus, OnlyCompletedAndTimeLimitRanToTheEnd) {
  for (RunStatus s : kRunStatuses)
    EXPECT_EQ(RanToEnd(s), s == RunStatus::kCompleted || s == RunStatus::kTimeLimit) << ToString(s);
}

TEST(RunStatus, EachRoverRootHasItsReason) {
  static_assert(RoverModel::kRootCount == 3, "a new root needs its status here");
  EXPECT_EQ(RoverModel::RootStatus(0), RunStatus::kTipOverRoll);
  EXPECT_EQ(RoverModel::RootStatus(1), RunStatus::kTipOverPitch);
  EXPECT_EQ(RoverModel::RootStatus(2), RunStatus::kLeftTerrain);
  EXPECT_THROW(RoverModel::RootStatus(3), std::out_of_range);
  EXPECT_THROW(RoverModel::RootStatus(-1), std::out_of_range);
}

}  // namespace
}  // namespace roverhm
