// studies/plot/gnuplot.h: tick steps that leave room for their labels, keys below or inside the
// panel, vertical markers named in the key, clipped excursions marked, categorical ticks.
// The script and data text are checked (rendering needs gnuplot and is exercised by the CLI).
#include "studies/plot/gnuplot.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace roverhm {
namespace plot {
namespace {

// Labels of a horizontal axis fit when each tick step spans the widest label plus the gap.
void ExpectHorizontalLabelsFit(double lo, double hi, double length_px) {
  const Ticks t = ChooseTicks(lo, hi, length_px, true);
  const double step_px = t.step * length_px / (hi - lo);
  EXPECT_GE(step_px, (TickLabelChars(lo, hi, t) + kTickGapChars) * kCharWidthPx)
      << "[" << lo << ", " << hi << "] on " << length_px << " px: step " << t.step;
}

TEST(ChooseTicks, SerpentineTimeAxisOnANarrowPanelHasNoCollidingLabels) {
  // The old figures printed "80100120140" here: 0..140 s on a ~130 px axis.
  const Ticks t = ChooseTicks(0.0, 140.0, 130.0, true);
  EXPECT_EQ(t.decimals, 0);
  // "140" is 3 characters: (3 + 1.5) * 7 px = 31.5 px per tick at 0.93 px/s -> 34 s -> 50.
  EXPECT_DOUBLE_EQ(t.step, 50.0);
  for (double length : {80.0, 130.0, 300.0, 520.0, 1200.0}) {
    ExpectHorizontalLabelsFit(0.0, 140.0, length);
    ExpectHorizontalLabelsFit(-4.0, 6.0, length);
    ExpectHorizontalLabelsFit(0.0, 0.35, length);
    ExpectHorizontalLabelsFit(-1234.5, 98765.0, length);
  }
}

TEST(ChooseTicks, StepIsTheSmallestThatFitsOnTheLadder) {
  // A wide axis gets a fine step: 0..50 on 520 px allows 5 s (labels "50": 24.5 px < 52 px),
  // and 2.5 (needs one decimal, "50.0" = 38.5 px > 26 px) does not fit.
  EXPECT_DOUBLE_EQ(ChooseTicks(0.0, 50.0, 520.0, true).step, 5.0);
  // Vertical: 0..0.35 on 300 px, one tick per >= 28 px -> step >= 0.0327 -> 0.05, 2 decimals.
  const Ticks y = ChooseTicks(0.0, 0.35, 300.0, false);
  EXPECT_DOUBLE_EQ(y.step, 0.05);
  EXPECT_EQ(y.decimals, 2);
  // 2.5 x 10^k needs one more decimal than its decade.
  const Ticks q = ChooseTicks(0.0, 1.0, 4.0 * kMinVerticalTickSpacingPx + 1.0, false);
  EXPECT_DOUBLE_EQ(q.step, 0.25);
  EXPECT_EQ(q.decimals, 2);
}

Panel TimePanel() {
  Panel p;
  p.title = "residual";
  Series s;
  s.label = "|R|";
  s.color = "#1f77b4";
  s.x = {0, 1, 2, 3, 4, 5, 6};
  s.y = {1, 2, 50, 3, 90, 120, 2};
  s.points = false;
  p.series.push_back(s);
  return p;
}

TEST(MakeGnuplotScript, KeyBelowByDefaultAndInsideWhenAsked) {
  Figure f;
  f.panels = {TimePanel(), TimePanel()};
  f.panels[1].key = KeyPlacement::kBottomRight;
  const std::string script = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_NE(script.find("set key on below"), std::string::npos) << script;
  EXPECT_NE(script.find("set key on inside right bottom"), std::string::npos) << script;
  EXPECT_EQ(script.find("outside"), std::string::npos) << "no key beside a panel:\n" << script;
}

TEST(MakeGnuplotScript, MarkersAreVerticalLinesNamedInTheKeyAndNotesAreKeyLines) {
  Figure f;
  Panel p = TimePanel();
  Marker onset;
  onset.x = 2.5;
  onset.label = "fault onset 2.50 s";
  p.markers.push_back(onset);
  p.notes.push_back("no static alarm");
  f.panels = {p};
  const std::string script = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_NE(script.find("set arrow 1 from 2.5, graph 0 to 2.5, graph 1 nohead"), std::string::npos) << script;
  EXPECT_NE(script.find("keyentry with lines linecolor rgb '#000000' dashtype 2 linewidth 1.5 title 'fault onset 2.50 s'"),
            std::string::npos)
      << script;
  EXPECT_NE(script.find("keyentry with lines linecolor bgnd title 'no static alarm'"), std::string::npos) << script;
}

TEST(MakeGnuplotScript, ClippedExcursionsAreMarkedAtTheTopEdgeWithTheirPeakInTheKey) {
  Figure f;
  Panel p = TimePanel();
  p.y_min = 0;
  p.y_max = 40;
  p.mark_clipped = true;
  f.panels = {p};
  const std::string script = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_NE(script.find("set yrange [0:40]"), std::string::npos) << script;
  EXPECT_NE(script.find("title '|R| (clipped; peak 120)'"), std::string::npos) << script;
  EXPECT_NE(script.find("index 1 using 1:2 with lines linewidth 4"), std::string::npos) << script;
  EXPECT_NE(script.find("index 2 using 1:2 with points pointtype 9"), std::string::npos) << script;
  // Unclipped, the same panel has no such entries.
  f.panels[0].mark_clipped = false;
  const std::string plain = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_EQ(plain.find("clipped"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("pointtype 9"), std::string::npos) << plain;
}

TEST(MakeGnuplotScript, TimeAxisSpansTheDataAndGetsAStepAndFormat) {
  Figure f;
  f.panels = {TimePanel()};
  f.panel_width_px = 600;
  const std::string script = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_NE(script.find("set xrange [0:6]"), std::string::npos) << script;
  // ~560 px for 6 s: 0.5 s steps ("6.0" + gap = 31.5 px < 46 px; 0.25 needs "6.00").
  EXPECT_NE(script.find("set xtics 0.5\nset format x '%.1f'"), std::string::npos) << script;
  // y is extended to whole ticks around 1..120.
  EXPECT_NE(script.find("set yrange [0:120]"), std::string::npos) << script;
}

TEST(MakeGnuplotScript, CategoricalAxisNamesItsTicks) {
  Figure f;
  Panel p;
  Series s;
  s.label = "median";
  s.x = {0, 1};
  s.y = {2, 3};
  s.line = false;
  p.series = {s};
  p.x_min = -0.5;
  p.x_max = 1.5;
  p.x_tick_labels = {{0, "gyro-offset"}, {1, "motor-failure"}};
  f.panels = {p};
  const std::string script = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_NE(script.find("set xtics ('gyro-offset' 0, 'motor-failure' 1)"), std::string::npos) << script;
  EXPECT_NE(script.find("set xrange [-0.5:1.5]"), std::string::npos) << script;
}

TEST(MakeGnuplotScript, StepsSeriesIsAStaircase) {
  Figure f;
  Panel p;
  Series s;
  s.label = "cdf";
  s.x = {0.1, 0.2};
  s.y = {0.5, 1.0};
  s.steps = true;
  p.series = {s};
  f.panels = {p};
  const std::string script = MakeGnuplotScript(f, "d.dat", "p.png", "p.svg");
  EXPECT_NE(script.find("using 1:2 with steps dashtype 1"), std::string::npos) << script;
}

}  // namespace
}  // namespace plot
}  // namespace roverhm
