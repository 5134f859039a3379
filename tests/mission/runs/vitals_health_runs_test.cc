// Health on whole missions with the observer-referenced vitals (issue 14, docs/model.md §6.7):
// a fault-free serpentine keeps H ≥ 0.8 after start-up (its planned turns read as nominal), a
// 10° gyro offset at the paper's onset drops H by ≥ 0.15 within 2 s, and the paper preset
// (monitor.vitals.reference: raw) reproduces the vitals and health the toolkit computed before
// the reference existed (values from the straight test A's timeseries.csv, see below).
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "mission/mission_runner.h"
#include "terrain/synthetic_terrain.h"
#include "tests/mission/runs/shared_terrain.h"

namespace roverhm {
namespace {

// Issue 14's targets.
constexpr double kNominalHealth = 0.8;  // fault-free: H ≥ this at every sample after start-up
constexpr double kStartUp_s = 5.0;
constexpr double kClearDrop = 0.15;     // fault: drop within kWindow_s below the pre-onset mean
constexpr double kWindow_s = 2.0;
// The reference values below are timeseries.csv text (9 significant digits). The monitor's
// filter states share CVODE's error control with the plant, so a change of any threshold
// parameter moves the step sequence and the plant's states with it: a heading demand_gain of
// 0.25 instead of 1 moved these vitals by up to 3.4e-7. 1e-5 stays well above that and well
// below what a change of a vital formula does (≥ 1e-3).
constexpr double kCsvTol = 1e-5;

using runs_test::SharedTerrain;
using runs_test::Simulate;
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
  c.integrator.rtol = 1e-4;  // the tolerance the reference values were computed with
  // Reproduce's observer: the raw vitals read the real rover only, but its observer's states
  // share CVODE's error control, and a different observer moves them by ~1e-5 at this rtol.
  c.observer_knowledge.SetAll(false);
  const RunResult r = Simulate(c);
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  // t, signal a, ḋ, ψ̇, V̇, vital a, ḋ, ψ̇, V̇, H — straight A of `roverhm reproduce` with
  // reference: raw on main e8e886e (filtered navigation). At c274740 the raw path was checked
  // byte-identical to the code before the reference existed on all six reproduce runs.
  const double expected[][10] = {
      {0.5, 0.128175793, -0.12964238, 0.116005376, -1.39424337, 0.0525570286, 0.0100225203,
       0.0437173005, 0.997705822, 0.470872945},
      {1.0, 0.0216305763, -0.189079088, 0.304919133, -0.544687101, 0.00410149784, 0.00307435286,
       0.254124657, 0.605361617, 0.252502267},
      {1.16, 0.0115371765, -0.167383957, 0.293196762, -0.388901752, 0.00305907044, 0.00473664101,
       0.23760186, 0.378293455, 0.237464835},
      {1.98, 0.00375526256, -0.249601964, 0.134720035, -0.07435487, 0.00268825024,
       0.000918326073, 0.0576372096, 0.0197276348, 0.542150394},
      {2.98, 0.00363138953, -0.250551156, 0.0674095418, -0.0444534545, 0.00268539852,
       0.000901072714, 0.0167068132, 0.00878433417, 0.866909237}};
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
  EXPECT_NEAR(r.health_min, 0.237464835, 1e-3);
}

}  // namespace
}  // namespace roverhm
