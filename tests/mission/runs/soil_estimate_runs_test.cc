// The observer's online soil estimate on whole missions (docs/model.md §2.12): on a run whose
// soil is not the nominal one the estimate moves to the run's soil, and an abrupt fault on one
// wheel stays visible in that wheel's structured residual and is isolated on it while the
// estimate converges, the estimate itself not absorbing the fault. Serpentine mission (its
// turns excite μ_max), the coupled rover + observer + monitor integrated by CVODE.
#include <cmath>

#include <gtest/gtest.h>

#include "core/sim/signals.h"
#include "mission/mission_runner.h"
#include "tests/mission/runs/shared_terrain.h"

namespace roverhm {
namespace {

constexpr double kRunSoil = 0.7;      // the run's μ_max; the observer starts at the nominal 0.6
constexpr double kDuration_s = 60.0;  // three time constants of the default τ = 20 s
constexpr double kSoilFaultOnset_s = 30.0;

using runs_test::SharedTerrain;
RunResult RunSerpentine(const std::vector<FaultSpec>& faults) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kSerpentine);
  c.mission.duration_s = kDuration_s;
  c.rover.traction.peak_friction_coefficient = kRunSoil;
  c.observer_knowledge.soil_estimate = true;
  c.faults = faults;
  RunOptions o;
  o.terrain = SharedTerrain();
  return RunMission(c, o);
}

double Last(const RunResult& r, Signal s) { return r.series.Column(s).back(); }
double At(const RunResult& r, Signal s, double t_s) {
  const auto t = r.series.Column(Signal::kTime);
  const auto v = r.series.Column(s);
  for (size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t_s) return v[k];
  return v.back();
}

TEST(SoilEstimateRuns, TheEstimateMovesToTheRunsSoil) {
  const RunResult r = RunSerpentine({});
  ASSERT_TRUE(r.ok()) << r.BriefReport();
  const double start = At(r, Signal::kObserverPeakFriction, 0.0);
  EXPECT_EQ(start, 0.6);  // the nominal soil
  // It moves from the nominal soil toward the run's and not beyond. Measured: 0.619 after 60 s
  // of the serpentine (a fifth of the 0.1 error; the turns' equations pass the slip gate only
  // part of the time), so this states the direction, not yet the time constant of the
  // constructed runs (tests/core/estimation/soil_estimator_test.cc).
  const double mu = Last(r, Signal::kObserverPeakFriction);
  EXPECT_GT(mu, 0.61);
  EXPECT_LT(mu, kRunSoil + 0.02);
  EXPECT_FALSE(r.detection.any.adaptive.any_alarm) << "fault-free run alarmed at "
                                                    << r.detection.any.adaptive.first_alarm_s;
}

TEST(SoilEstimateRuns, AOneWheelFaultStaysInItsStructuredResidualWhileTheSoilConverges) {
  const RunResult clean = RunSerpentine({});
  for (const FaultType type : {FaultType::kMotorDegradation, FaultType::kFriction}) {
    FaultSpec f;
    f.type = type;
    f.onset_s = kSoilFaultOnset_s;
    f.wheel = Wheel::kMiddleLeft;
    f.magnitude = type == FaultType::kMotorDegradation ? 0.7 : 3.0;
    const RunResult r = RunSerpentine({f});
    ASSERT_TRUE(r.ok()) << r.BriefReport();
    EXPECT_FALSE(r.detection.any.adaptive.false_alarm) << ToString(type);
    // The degraded motor is detected after the onset on its own structured motor-current
    // channel and isolated on its wheel. (The +300 % friction on the middle wheel alarms no
    // motor-current channel in this run; only its non-absorption is asserted.)
    const int w = static_cast<int>(Wheel::kMiddleLeft);
    if (type == FaultType::kMotorDegradation) {
      EXPECT_TRUE(r.detection.channel[ChannelIndex(ResidualFamily::kMotorCurrent, w)].adaptive.detected)
          << "the wheel's structured residual did not alarm";
      EXPECT_EQ(r.isolation.Final().wheel, w);
    }
    // The estimate at the end is the fault-free run's (within the noise of two runs that part
    // at the onset): the fault is not absorbed. 0.02 is a fifth of the soil error it learnt.
    EXPECT_NEAR(Last(r, Signal::kObserverPeakFriction), Last(clean, Signal::kObserverPeakFriction), 0.02)
        << ToString(type);
  }
}

}  // namespace
}  // namespace roverhm
