// TelemetrySystem's held-input jump is its right-hand side's: a short hand-built log (the real
// rover's voltages ramp, so the monitor's held inputs move) drives the closed-loop observer and
// the monitor for a few samples on flat ground, without integration.
#include "core/sim/telemetry_system.h"

#include <gtest/gtest.h>

#include <memory>

#include "terrain/analytic_terrain.h"
#include "tests/core/sim/held_input_jump_check.h"

namespace roverhm {
namespace {

TEST(TelemetrySystemHeldInputs, JumpIsTheRightHandSideDifference) {
  auto model = std::make_shared<RoverModel>(DefaultRoverParameters(),
                                            std::make_shared<PlaneTerrain>(PlaneTerrain::Flat()));
  const MissionSpec mission = MakeMission(MissionKind::kStraight);
  RoverAgentConfig agent;
  agent.control = DefaultControllerParams(model->parameters());
  agent.guidance = DefaultGuidanceParams(model->parameters());
  TelemetryLog log;
  log.source = "hand-built";
  log.period_s = 0.02;
  for (long k = 0; k <= 5; ++k) {
    log.t_s.push_back(0.02 * static_cast<double>(k));
    log.k.push_back(k);
    MonitoredSignals row;
    row.v_left_V = 0.5 * static_cast<double>(k);  // a ramp: the effort residuals move
    row.v_right_V = 0.4 * static_cast<double>(k);
    row.measurement.speed_m_s = 0.01 * static_cast<double>(k);
    log.real.push_back(row);
  }
  for (const ObserverMode mode : {ObserverMode::kClosedLoop, ObserverMode::kOpenLoop}) {
    TelemetrySystemOptions o;
    o.observer = mode;
    TelemetrySystem sys(model, mission, agent, log, o);
    Eigen::VectorXd x = sys.InitialState();
    sys.OnSample(0, 0.0, x);
    double largest = 0.0;
    for (long k = 1; k <= 3; ++k)
      largest = std::max(largest, ExpectHeldInputJumpIsTheRhsDifference(sys, k, 0.02 * k, x));
    EXPECT_GT(largest, 0.0) << ToString(mode) << ": the held inputs never moved";
  }
}

}  // namespace
}  // namespace roverhm
