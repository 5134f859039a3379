// The signal schema (core/sim/signals.h): one table for the state layout, the recorder, the
// CSV header and README.md's "Time series columns".
#include "core/sim/signals.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace roverhm {
namespace {

TEST(Signals, ColumnNamesAreUniqueAndBlocksComeInOrder) {
  const std::vector<SignalColumn> cols = SignalColumns(true, true);
  std::set<std::string> names;
  for (const SignalColumn& c : cols) EXPECT_TRUE(names.insert(c.name).second) << c.name;
  int last_block = 0;
  for (const SignalSpec& s : kSignals) {
    EXPECT_GE(static_cast<int>(s.block), last_block) << s.name << ": blocks must stay contiguous";
    last_block = static_cast<int>(s.block);
  }
  EXPECT_EQ(cols.front().name, "t");
  EXPECT_EQ(ColumnName(Signal::kHeadingResidual), "R_psi");
  EXPECT_EQ(ColumnName(Signal::kWheelSpeed, Wheel::kRearRight), "omega_rear-right");
}

TEST(Signals, OptionalBlocksAreLeftOutWhole) {
  const auto all = SignalColumns(true, true), rover = SignalColumns(false, false),
             observed = SignalColumns(true, false);
  for (const SignalColumn& c : rover) EXPECT_EQ(Spec(c.signal).block, SignalBlock::kRover) << c.name;
  long rover_columns = 0, observer_columns = 0;
  for (const SignalSpec& s : kSignals) {
    const long n = s.per_wheel ? kWheelCount : 1;
    if (s.block == SignalBlock::kRover) rover_columns += n;
    if (s.block == SignalBlock::kObserver) observer_columns += n;
  }
  EXPECT_EQ(static_cast<long>(rover.size()), rover_columns);
  EXPECT_EQ(static_cast<long>(observed.size()), rover_columns + observer_columns);
  EXPECT_GT(all.size(), observed.size());
}

TEST(Signals, StateRowsAreSpelledAndUnitedLikeTheRoverState) {
  const std::vector<std::string> rover = RoverState::StateNames(),
                                 observer = RoverState::StateNames("observer."),
                                 units = RoverState::StateUnits();
  int state_rows = 0;
  for (const SignalSpec& s : kSignals) {
    if (s.state_index < 0) continue;
    ++state_rows;
    ASSERT_NE(s.block, SignalBlock::kMonitor) << s.name;
    const std::vector<std::string>& names = s.block == SignalBlock::kRover ? rover : observer;
    const int wheels = s.per_wheel ? kWheelCount : 1;
    for (int w = 0; w < wheels; ++w) {
      const size_t i = static_cast<size_t>(s.state_index + w);
      EXPECT_EQ(s.per_wheel ? ColumnName(s.id, w) : ColumnName(s.id), names.at(i));
      EXPECT_EQ(s.unit, units.at(i)) << s.name;
    }
  }
  EXPECT_GE(state_rows, 12);  // pose, body velocities, wheel speeds, currents, observer pose
}

TEST(Signals, ScalarAndPerWheelNamesAreNotInterchangeable) {
  EXPECT_THROW(ColumnName(Signal::kMotorCurrent), std::logic_error);
  EXPECT_THROW(ColumnName(Signal::kHealth, 0), std::logic_error);
  EXPECT_THROW(ColumnName(Signal::kWheelSpeed, kWheelCount), std::out_of_range);
}

// README.md documents the columns in a table that must be SignalTableMarkdown() verbatim.
TEST(Signals, ReadmeTableIsTheSchema) {
  std::ifstream in(std::string(ROVERHM_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::string line, table;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) in_section = line.find("Time series columns") != std::string::npos;
    else if (in_section && line.rfind("|", 0) == 0) table += line + "\n";
    else if (in_section && !table.empty()) break;  // the table ends at its first non-row line
  }
  ASSERT_FALSE(table.empty()) << "README.md has no \"Time series columns\" table";
  EXPECT_EQ(table, SignalTableMarkdown()) << "regenerate the README table from SignalTableMarkdown()";
}

}  // namespace
}  // namespace roverhm
