// Health on whole missions with the observer-referenced vitals (issue 14, docs/model.md §6.7):
// a fault-free serpentine keeps H ≥ 0.8 after start-up (its planned turns read as nominal), a
// 10° gyro offset at the paper's onset drops H by ≥ 0.15 within 2 s, and the paper preset
// (monitor.vitals.reference: raw) reproduces the vitals and health the toolkit computed before
// the reference existed (values from commit c274740's timeseries.csv of the straight test A).
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "mission/mission_runner.h"
#include "terrain/synthetic_terrain.h"

namespace roverhm {
namespace {

// Issue 14's targets.
constexpr double kNominalHealth = 0.8;  // fault-free: H ≥ this at every sample after start-up
constexpr double kStartUp_s = 5.0;
constexpr double kClearDrop = 0.15;     // fault: drop within kWindow_s below the pre-onset mean
constexpr double kWindow_s = 2.0;
// timeseries.csv prints 9 significant digits; the reference values below are that text.
constexpr double kCsvTol = 1e-8;

std::shared_ptr<const Terrain> SharedTerrain() {
  static std::shared_ptr<const Terrain> t = BuildTerrain(TerrainConfig{});
  return t;
}

RunResult Simulate(const RunConfig& c) {
  RunOptions o;
  o.terrain = SharedTerrain();
  return RunMission(c, o);
}

RunConfig Mission(MissionKind kind, double duration_s) {
  RunConfig c;
  c.mission = MakeMission(kind);
  c.mission.duration_s = duration_s;
  return c;
}

double MinOver(const RunResult& r, double t0, double t1) {
  const auto t = r.series.Column(Signal::kTime), h = r.series.Column(Signal::kHealth);
  double m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) m = std::min(m, h[i]);
  return m;
}

double MeanBefore(const RunResult& r, double t0, double t1) {
  const auto t = r.series.Column(Signal::kTime), h = r.series.Column(Signal::kHealth);
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] < t1) {
      s += h[i];
      ++n;
    }
  return n ? s / n : NAN;
}

TEST(VitalsHealthRuns, FaultFreeSerpentineKeepsHealthAfterStartUp) {
  // The whole mission: its four waypoint switches are where the raw vitals drop H to ~0.2.
  const RunResult r = Simulate(Mission(MissionKind::kSerpentine, 120.0));
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  ASSERT_GE(r.series.Column(Signal::kTargetIndex).back(), 4);  // the turns happened
  EXPECT_GE(MinOver(r, kStartUp_s, 1e9), kNominalHealth);
}

TEST(VitalsHealthRuns, GyroOffsetDropsHealthWithinTwoSeconds) {
  RunConfig c = Mission(MissionKind::kStraight, 8.0);
  FaultSpec f;
  f.type = FaultType::kGyroOffset;
  f.onset_s = 5.0;
  f.magnitude = DegToRad(10.0);
  c.faults = {f};
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const double before = MeanBefore(r, f.onset_s - kWindow_s, f.onset_s);
  EXPECT_GE(before - MinOver(r, f.onset_s, f.onset_s + kWindow_s), kClearDrop) << before;
  // And the same mission without the fault does not drop: the drop is the fault's.
  const RunResult a = Simulate(Mission(MissionKind::kStraight, 8.0));
  EXPECT_LT(MeanBefore(a, 3.0, 5.0) - MinOver(a, 5.0, 7.0), kClearDrop / 3);
}

TEST(VitalsHealthRuns, PaperPresetReproducesThePreviousVitals) {
  RunConfig c = Mission(MissionKind::kStraight, 3.0);
  c.monitor.vitals = VitalParams::Paper();
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  // t, signal a, ḋ, ψ̇, V̇, vital a, ḋ, ψ̇, V̇, H — straight A of `roverhm reproduce` at c274740.
  const double expected[][10] = {
      {0.5, 0.140115873, -0.131384078, 0.114869571, -1.34886282, 0.0619942798, 0.00968272914,
       0.042933339, 0.996614892, 0.463064474},
      {1.0, 0.0163925585, -0.192602046, 0.301426855, -0.535485276, 0.00348146435, 0.00286579115,
       0.249172627, 0.59291135, 0.253825246},
      {1.14, 0.00806445916, -0.18781121, 0.292342161, -0.454333233, 0.00284697693, 0.0031530588,
       0.236408723, 0.476755378, 0.24153914},
      {1.98, -0.00433011671, -0.253358486, 0.137878441, -0.345105349, 0.00270273582,
       0.000851916534, 0.0601692778, 0.31259258, 0.54033685},
      {2.98, 0.00387399076, -0.252572561, 0.0686620815, -0.115709648, 0.00269107327,
       0.000865401501, 0.0172303852, 0.0435125007, 0.841234746}};
  const Signal cols[] = {Signal::kSignalAccel,       Signal::kSignalDistanceRate,
                         Signal::kSignalHeadingRate, Signal::kSignalVoltageRate,
                         Signal::kVitalAccel,        Signal::kVitalDistanceRate,
                         Signal::kVitalHeadingRate,  Signal::kVitalVoltageRate,
                         Signal::kHealth};
  const auto t = r.series.Column(Signal::kTime);
  for (const auto& row : expected) {
    const auto it = std::find_if(t.begin(), t.end(), [&](double x) { return std::abs(x - row[0]) < 1e-9; });
    ASSERT_NE(it, t.end()) << row[0];
    const size_t i = static_cast<size_t>(it - t.begin());
    for (int j = 0; j < 9; ++j) {
      const double v = r.series.Column(cols[j])[i];
      EXPECT_NEAR(v, row[j + 1], kCsvTol * std::max(1.0, std::abs(row[j + 1])))
          << "t = " << row[0] << ", column " << j;
    }
  }
  // The health minimum is still the paper's start-up spike (issue 14: 0.24 at t = 1.1 s).
  EXPECT_NEAR(r.health_min, 0.24153914, 1e-3);
}

}  // namespace
}  // namespace roverhm
