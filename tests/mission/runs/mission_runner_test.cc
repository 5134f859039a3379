// Behaviour of the complete monitor on simulated missions (paper §VI, issue: health
// monitoring): case A raises no adaptive alarm, a gyro offset raises an adaptive heading
// alarm within 1 s of onset and none before, the health returns to its pre-fault level after
// the rover compensates, and all of this for onsets, magnitudes and seeds other than the
// paper's. Missions are cut short (duration 12–20 s) to keep the suite fast; the physics is
// the full coupled rover + observer + monitor integrated by CVODE.
#include "mission/mission_runner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "terrain/dtm_loader.h"
#include "terrain/synthetic_terrain.h"
#include "tests/mission/runs/shared_terrain.h"

#include <filesystem>

namespace roverhm {
namespace {

// One shared terrain for every test (building it costs ~10 ms, but keep runs comparable).
using runs_test::SharedTerrain;
using runs_test::Simulate;
RunConfig Straight(double duration_s, uint64_t seed) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kStraight);
  c.mission.duration_s = duration_s;
  c.seed = seed;
  return c;
}

FaultSpec GyroOffset(double onset_s, double deg) {
  FaultSpec f;
  f.type = FaultType::kGyroOffset;
  f.onset_s = onset_s;
  f.magnitude = DegToRad(deg);
  return f;
}

double MeanOver(const RunResult& r, Signal col, double t0, double t1) {
  const auto t = r.series.Column(Signal::kTime);
  const auto v = r.series.Column(col);
  double s = 0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      s += v[i];
      ++n;
    }
  return n ? s / n : NAN;
}

// 1 s: the detection requirement; the gyro step lands on a sample and alarms at once.
constexpr double kMaxDelay_s = 1.0;

TEST(MissionRunner, FaultFreeRunsRaiseNoAdaptiveAlarm) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const RunResult r = Simulate(Straight(20.0, seed));
    ASSERT_TRUE(r.ok()) << r.BriefReport();
    EXPECT_EQ(r.status, RunStatus::kTimeLimit) << r.BriefReport();  // 20 s of a ~50 s mission
    EXPECT_FALSE(r.heading().adaptive.any_alarm) << "seed " << seed << " at " << r.heading().adaptive.first_alarm_s;
    EXPECT_FALSE(r.velocity().adaptive.any_alarm) << "seed " << seed << " at " << r.velocity().adaptive.first_alarm_s;
    EXPECT_FALSE(r.heading().adaptive.false_alarm);
  }
}

TEST(MissionRunner, SerpentineFaultFreeRaisesNoAdaptiveAlarm) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kSerpentine);
  c.mission.duration_s = 45.0;  // through the first two planned turns (~41 s)
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  EXPECT_GE(r.series.Column(Signal::kTargetIndex).back(), 2);  // two waypoints collected
  EXPECT_FALSE(r.heading().adaptive.any_alarm) << r.heading().adaptive.first_alarm_s;
  EXPECT_FALSE(r.velocity().adaptive.any_alarm) << r.velocity().adaptive.first_alarm_s;
}

struct GyroCase {
  double onset_s, magnitude_deg;
  uint64_t seed;
};

class GyroOffsetDetection : public ::testing::TestWithParam<GyroCase> {};

TEST_P(GyroOffsetDetection, HeadingAlarmWithinOneSecondAndNoneBefore) {
  const GyroCase g = GetParam();
  RunConfig c = Straight(g.onset_s + 6.0, g.seed);
  c.faults = {GyroOffset(g.onset_s, g.magnitude_deg)};
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const DetectionResult& d = r.heading().adaptive;
  EXPECT_TRUE(d.detected);
  EXPECT_FALSE(d.false_alarm) << "alarm before onset at " << d.first_alarm_s;
  EXPECT_GE(d.first_alarm_s, g.onset_s);
  EXPECT_LE(d.detection_delay_s, kMaxDelay_s);
  EXPECT_FALSE(r.velocity().adaptive.false_alarm);
}

INSTANTIATE_TEST_SUITE_P(OnsetsMagnitudesSeeds, GyroOffsetDetection,
                         ::testing::Values(GyroCase{5.0, 10.0, 1},  // the paper's case B
                                           GyroCase{3.0, 10.0, 2}, GyroCase{7.5, 6.0, 3},
                                           GyroCase{4.37, 20.0, 4}, GyroCase{6.0, -10.0, 5}));

TEST(MissionRunner, HealthRecoversAfterGyroOffsetIsCompensated) {
  RunConfig c = Straight(30.0, 1);
  c.faults = {GyroOffset(5.0, 10.0)};
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const double before = MeanOver(r, Signal::kHealth, 3.0, 5.0);
  const double after = MeanOver(r, Signal::kHealth, 20.0, 30.0);
  // "Returns near its pre-fault level": within 0.05 (the recovery band ε of docs/model.md §8.2) or
  // higher (the start-up turn still weighs on the pre-fault window).
  EXPECT_GT(after, before - 0.05) << "before " << before << " after " << after;
}

TEST(MissionRunner, MotorFailureLowersHealthAtOnsetAndLocksTheWheel) {
  for (Wheel w : {Wheel::kFrontLeft, Wheel::kMiddleRight, Wheel::kRearLeft}) {
    RunConfig c = Straight(9.0, 1);
    FaultSpec f;
    f.type = FaultType::kMotorFailure;
    f.onset_s = 5.0;
    f.wheel = w;
    c.faults = {f};
    const RunResult r = Simulate(c);
    ASSERT_TRUE(r.ok()) << r.BriefReport();
    const double before = MeanOver(r, Signal::kHealth, 3.0, 5.0);
    const double dip = [&] {
      const auto t = r.series.Column(Signal::kTime), h = r.series.Column(Signal::kHealth);
      double m = 1;
      for (size_t i = 0; i < t.size(); ++i)
        if (t[i] >= 5.0 && t[i] <= 7.0) m = std::min(m, h[i]);
      return m;
    }();
    // A clear reduction: at least 0.05 below the pre-fault mean within 2 s.
    EXPECT_LT(dip, before - 0.05) << WheelName(w) << ": before " << before << " dip " << dip;
    EXPECT_EQ(r.series.Column(std::string("omega_") + WheelName(w)).back(), 0.0);
    EXPECT_FALSE(r.heading().adaptive.false_alarm);
    EXPECT_FALSE(r.velocity().adaptive.false_alarm);
  }
}

TEST(MissionRunner, OpenLoopObserverFollowsTheRoversCommands) {
  RunConfig c = Straight(12.0, 1);
  c.observer = ObserverMode::kOpenLoop;
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const auto vl = r.series.Column(Signal::kLeftVoltage), ovl = r.series.Column(Signal::kObserverLeftVoltage);
  for (size_t i = 0; i < vl.size(); ++i) ASSERT_EQ(vl[i], ovl[i]) << "row " << i;
  EXPECT_FALSE(r.heading().adaptive.any_alarm);
}

// The realistic observer starts where the real rover's navigation puts it at sample 0, the
// oracle at the true start (the real rover's own x, y).
TEST(MissionRunner, ObserverKnowledgeDecidesWhereTheObserverStarts) {
  RunConfig c = Straight(0.5, 3);
  const RunResult realistic = Simulate(c);
  c.observer_knowledge.SetAll(false);
  const RunResult oracle = Simulate(c);
  ASSERT_TRUE(realistic.ok() && oracle.ok());
  const TimeSeries& r = realistic.series;
  const TimeSeries& o = oracle.series;
  EXPECT_EQ(r.Column(Signal::kObserverX)[0], r.Column(Signal::kXMeasured)[0]);
  EXPECT_EQ(r.Column(Signal::kObserverY)[0], r.Column(Signal::kYMeasured)[0]);
  EXPECT_NE(r.Column(Signal::kObserverX)[0], r.Column(Signal::kX)[0]);  // 1 cm position noise
  EXPECT_EQ(o.Column(Signal::kObserverX)[0], o.Column(Signal::kX)[0]);
  EXPECT_EQ(o.Column(Signal::kObserverY)[0], o.Column(Signal::kY)[0]);
  // At sample 0 the real rover is the same in both (later, the observer's states share CVODE's
  // error control and so change the real rover's steps, at the tolerance level).
  EXPECT_EQ(r.Column(Signal::kX)[0], o.Column(Signal::kX)[0]);
}

TEST(MissionRunner, SameConfigGivesBitIdenticalSeries) {
  const RunResult a = Simulate(Straight(6.0, 7)), b = Simulate(Straight(6.0, 7));
  ASSERT_EQ(a.series.RowCount(), b.series.RowCount());
  EXPECT_EQ(a.series.ToCsv(), b.series.ToCsv());
  const RunResult other = Simulate(Straight(6.0, 8));
  EXPECT_NE(a.series.ToCsv(), other.series.ToCsv());
}

TEST(MissionRunner, MissionCompletesOnTheDefaultTerrain) {
  const RunResult r = Simulate(Straight(60.0, 1));
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.BriefReport();
  EXPECT_TRUE(r.outcome.completed) << r.outcome.stop_reason;
  EXPECT_LT(r.outcome.completion_time_s, 60.0);
}

class GyroOffsetPhysics : public ::testing::TestWithParam<NavigationMode> {};

TEST_P(GyroOffsetPhysics, TurnsTheTrueHeadingByTheOffset) {
  // The loop drives the measured heading (true + 10°) onto the reference, so in steady state
  // the true heading sits 10° below the observer's (same reference, nearly same position),
  // with the raw samples and through the navigation estimator alike (the estimator follows
  // the heading sensor at steady state).
  RunConfig c = Straight(16.0, 1);
  c.navigation.mode = GetParam();
  c.faults = {GyroOffset(5.0, 10.0)};
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const auto t = r.series.Column(Signal::kTime), yaw = r.series.Column(Signal::kYaw),
             oyaw = r.series.Column(Signal::kObserverYaw);
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 13.0) continue;
    // 1.5°: 8 s after onset the loop has settled to within the heading noise and the small
    // bearing difference from the diverging positions.
    EXPECT_NEAR(RadToDeg(WrapAngle(yaw[i] - oyaw[i])), -10.0, 1.5) << "t = " << t[i];
  }
}

INSTANTIATE_TEST_SUITE_P(Navigation, GyroOffsetPhysics,
                         ::testing::Values(NavigationMode::kRaw, NavigationMode::kFiltered),
                         [](const ::testing::TestParamInfo<NavigationMode>& p) {
                           return std::string(ToString(p.param));
                         });

TEST(MissionRunner, FilteredNavigationCompletesTheMissionsWithFewerSteps) {
  // The estimator removes most of the sample-to-sample voltage jumps that raw heading and speed
  // noise cause, so CVODE restarts into smoother intervals: fewer steps on the same mission.
  // (Alarms are not asserted here: the thresholds were set for the raw loop.)
  for (MissionKind kind : {MissionKind::kStraight, MissionKind::kSerpentine}) {
    RunConfig filtered;  // navigation filtered by default
    filtered.mission = MakeMission(kind);
    ASSERT_EQ(filtered.navigation.mode, NavigationMode::kFiltered);
    RunConfig raw = filtered;
    raw.navigation.mode = NavigationMode::kRaw;
    const RunResult a = Simulate(raw), b = Simulate(filtered);
    ASSERT_TRUE(a.ok() && b.ok()) << a.BriefReport() << " / " << b.BriefReport();
    EXPECT_TRUE(b.outcome.completed) << ToString(kind) << ": " << b.BriefReport();
    // Measured: straight 57,297 -> 28,840 steps, serpentine 127,558 -> 70,826 (seed 1).
    EXPECT_LT(b.report.stats.steps, 0.7 * a.report.stats.steps) << ToString(kind);
  }
}

TEST(MissionRunner, CompletesOnADtmFixture) {
  // A DTM file written by the toolkit itself (GeoTIFF of a synthetic crop), read back
  // through GDAL as the mission terrain.
  SyntheticTerrainOptions so;
  so.seed = 11;
  so.size_x_m = 24;
  so.size_y_m = 24;
  const std::string path = std::string(ROVERHM_BINARY_DIR) + "/mission_fixture_dtm.tif";
  ExportGeoTiff(MakeSyntheticTerrain(so), path);
  RunConfig c = Straight(60.0, 1);
  c.terrain.source = path;
  RunOptions o;  // terrain built from the config: the GDAL path
  const RunResult r = RunMission(c, o);
  std::filesystem::remove(path);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  EXPECT_TRUE(r.outcome.completed) << r.outcome.stop_reason;
  EXPECT_NE(r.terrain_description.find("mission_fixture_dtm.tif"), std::string::npos)
      << r.terrain_description;
}

TEST(MissionRunner, LeavingTheTerrainIsAReportedStatus) {
  RunConfig c = Straight(200.0, 1);
  c.terrain.synthetic.size_x_m = 8;
  c.terrain.synthetic.size_y_m = 8;
  c.terrain.synthetic.crater_count = 0;
  c.terrain.synthetic.rock_count = 0;
  c.terrain.synthetic.fbm_largest_wavelength_m = 4;
  c.terrain.synthetic.fbm_rms_m = 0.03;  // gentle: the run must end at the edge, not tip over
  c.mission.waypoints = {{20.0, 0.0}};  // beyond the 8 m patch
  const RunResult r = RunMission(c, RunOptions{});
  EXPECT_EQ(r.status, RunStatus::kLeftTerrain) << r.BriefReport();
  EXPECT_EQ(r.BriefReport().rfind("left-terrain: ", 0), 0u) << r.BriefReport();
  EXPECT_FALSE(r.outcome.completed);
  EXPECT_NE(r.report.status, HybridStatus::kCompleted);
  EXPECT_NE(r.report.status, HybridStatus::kSolverFailure) << r.BriefReport();
  EXPECT_NE(r.BriefReport().find("terrain"), std::string::npos) << r.BriefReport();
  EXPECT_NE(r.BriefReport().find("t = "), std::string::npos) << r.BriefReport();
  EXPECT_LT(r.report.t_end_s, 60.0);
  for (double v : r.series.Column(Signal::kX)) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace roverhm
