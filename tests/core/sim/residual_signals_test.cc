// ResidualSignalsOf (core/sim/signals.h) against the residual channels (core/monitor/residuals.h):
// every channel's four columns are monitor-block rows of the schema with the family's unit, the
// per-wheel families name the channel's wheel, the effort sides their side, and no two channels
// share a column — so scoring (ScoreDetection) and isolation (IsolationTracesOf), which read the
// columns through this table, read each channel's own.
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/monitor/residuals.h"
#include "core/plant/rover_state.h"
#include "core/sim/signals.h"

namespace roverhm {
namespace {

std::string Column(Signal s, int wheel) { return wheel >= 0 ? ColumnName(s, wheel) : ColumnName(s); }

TEST(ResidualSignals, EveryChannelHasItsOwnColumnsWithItsFamilysUnit) {
  std::set<std::string> seen;
  for (int c = 0; c < kResidualChannelCount; ++c) {
    const ResidualChannel ch = ChannelAt(c);
    const ResidualSignals cols = ResidualSignalsOf(c);
    SCOPED_TRACE(ChannelName(c));
    const bool per_wheel =
        ch.family == ResidualFamily::kWheelSpeed || ch.family == ResidualFamily::kMotorCurrent;
    EXPECT_EQ(cols.wheel, per_wheel ? ch.index : -1);
    for (Signal s : {cols.residual, cols.threshold, cols.alarm, cols.static_alarm}) {
      const SignalSpec& spec = Spec(s);
      EXPECT_EQ(spec.block, SignalBlock::kMonitor) << spec.name;
      EXPECT_EQ(spec.per_wheel, per_wheel) << spec.name;
      const std::string name = Column(s, cols.wheel);
      EXPECT_TRUE(seen.insert(name).second) << name << " is used by another channel";
      if (per_wheel) {
        const std::string wheel = WheelName(ch.index);
        EXPECT_EQ(name.substr(name.size() - wheel.size()), wheel) << name;
      }
      if (ch.family == ResidualFamily::kEffort) {
        EXPECT_NE(name.find(SideName(ch.index)), std::string::npos) << name;
      }
    }
    // Residual and threshold carry the residual's unit; the alarms are 0/1 flags.
    EXPECT_STREQ(Spec(cols.residual).unit, UnitOf(ch.family));
    EXPECT_STREQ(Spec(cols.threshold).unit, UnitOf(ch.family));
    EXPECT_STREQ(Spec(cols.alarm).unit, "");
    EXPECT_STREQ(Spec(cols.static_alarm).unit, "");
  }
  EXPECT_EQ(seen.size(), 4u * kResidualChannelCount);
  // The paper's two channels keep their column names.
  EXPECT_EQ(ColumnName(ResidualSignalsOf(0).residual), "R_psi");
  EXPECT_EQ(ColumnName(ResidualSignalsOf(0).alarm), "alarm_psi");
  EXPECT_EQ(ColumnName(ResidualSignalsOf(1).residual), "R_V");
  EXPECT_EQ(ColumnName(ResidualSignalsOf(1).static_alarm), "static_alarm_V");
  EXPECT_THROW(ResidualSignalsOf(-1), std::out_of_range);
  EXPECT_THROW(ResidualSignalsOf(kResidualChannelCount), std::out_of_range);
}

// The columns exist in a monitored series' layout (SignalColumns), once each.
TEST(ResidualSignals, ColumnsArePartOfTheMonitoredLayout) {
  std::multiset<std::string> layout;
  for (const SignalColumn& col : SignalColumns(true, true)) layout.insert(col.name);
  std::set<std::string> rover_only;
  for (const SignalColumn& col : SignalColumns(true, false)) rover_only.insert(col.name);
  for (int c = 0; c < kResidualChannelCount; ++c) {
    const ResidualSignals cols = ResidualSignalsOf(c);
    for (Signal s : {cols.residual, cols.threshold, cols.alarm, cols.static_alarm}) {
      const std::string name = Column(s, cols.wheel);
      EXPECT_EQ(layout.count(name), 1u) << name;
      EXPECT_EQ(rover_only.count(name), 0u) << name << " outside the monitor block";
    }
  }
}

}  // namespace
}  // namespace roverhm
