// MissionSystem as a recorder and a stopper: its series has exactly the schema's columns for
// the blocks present, every schema signal is written, and each root witness stops the run
// with its RunStatus; and the held-input jump it reports is its right-hand side's. A few
// samples on flat ground, no integration.
#include "core/sim/mission_system.h"

#include <gtest/gtest.h>

#include <cmath>

#include "terrain/analytic_terrain.h"
#include "tests/core/sim/held_input_jump_check.h"

namespace roverhm {
namespace {

struct Fixture {
  std::shared_ptr<const RoverModel> model = std::make_shared<RoverModel>(
      DefaultRoverParameters(), std::make_shared<PlaneTerrain>(PlaneTerrain::Flat()));
  MissionSpec mission = MakeMission(MissionKind::kStraight);
  RoverAgentConfig agent;

  Fixture() {
    agent.control = DefaultControllerParams(model->parameters());
    agent.guidance = DefaultGuidanceParams(model->parameters());
  }
  std::unique_ptr<MissionSystem> Make(ObserverMode observer, bool monitor) const {
    MissionSystemOptions o;
    o.observer = observer;
    o.monitor = monitor;
    return std::make_unique<MissionSystem>(model, model, mission, agent, agent, o);
  }
};

// The CSV header the schema prescribes for these blocks.
std::string SchemaHeader(bool observer, bool monitor) {
  std::string h;
  for (const SignalColumn& c : SignalColumns(observer, monitor))
    h += (h.empty() ? "" : ",") + c.name + (c.unit.empty() ? "" : " [" + c.unit + "]");
  return h;
}

std::string FirstSample(MissionSystem& sys) {
  Eigen::VectorXd x = sys.InitialState();
  sys.OnSample(0, 0.0, x);
  return sys.series().ToCsv();
}

TEST(MissionSystemSeries, HeaderIsTheSchemaAndEverySignalIsWritten) {
  const Fixture f;
  for (const auto& [mode, monitor] :
       {std::pair{ObserverMode::kClosedLoop, true}, std::pair{ObserverMode::kOpenLoop, false},
        std::pair{ObserverMode::kNone, false}}) {
    auto sys = f.Make(mode, monitor);
    const std::string csv = FirstSample(*sys);
    const bool observer = mode != ObserverMode::kNone;
    EXPECT_EQ(csv.substr(0, csv.find('\n')), SchemaHeader(observer, monitor)) << ToString(mode);
    const TimeSeries& s = sys->series();
    ASSERT_EQ(s.RowCount(), 1);
    for (int c = 0; c < s.ColumnCount(); ++c)
      EXPECT_TRUE(std::isfinite(s.At(0, c))) << s.names()[static_cast<size_t>(c)] << " not written";
    // The CSV reads back with the same columns.
    EXPECT_EQ(TimeSeries::FromCsv(csv, "mem.csv").names(), s.names());
  }
}

TEST(MissionSystemSeries, RecordsTheStateUnderItsStateName) {
  const Fixture f;
  auto sys = f.Make(ObserverMode::kClosedLoop, true);
  Eigen::VectorXd x = sys->InitialState();
  sys->OnSample(0, 0.0, x);
  const TimeSeries& s = sys->series();
  const std::vector<std::string> names = RoverState::StateNames();
  for (int i : {RoverState::kZ, RoverState::kRoll, RoverState::kPitch, RoverState::kV,
                RoverState::MotorCurrent(Wheel::kMiddleRight)})
    EXPECT_EQ(s.Column(names[static_cast<size_t>(i)])[0], x[i]) << names[static_cast<size_t>(i)];
  EXPECT_EQ(s.Column(Signal::kLeftVoltage)[0], sys->real().inputs().LeftVoltage_V());
  EXPECT_EQ(sys->StateNames()[RoverState::kSize], "observer.x");
}

// observer_starts_from_navigation: after sample 0 the observer rests where the real rover's
// navigation put it at that sample (its noisy measured position, its estimated heading), and
// the recorded row shows it there; without it the observer rests at the true start.
TEST(MissionSystemObserverStart, FromTheRealRoversNavigationAtSampleZero) {
  Fixture f;
  f.mission.start = {0.3, -0.2};
  f.mission.start_heading_rad = 0.1;
  RoverAgentConfig ideal = f.agent;
  ideal.sensors = SensorParams::Ideal();
  for (bool from_navigation : {true, false}) {
    MissionSystemOptions o;
    o.observer_starts_from_navigation = from_navigation;
    MissionSystem sys(f.model, f.model, f.mission, f.agent, ideal, o);
    Eigen::VectorXd x = sys.InitialState();
    sys.OnSample(0, 0.0, x);
    const AgentSample& real = sys.real().last_sample();
    const double px = from_navigation ? real.measurement.x_m : f.mission.start.x_m;
    const double py = from_navigation ? real.measurement.y_m : f.mission.start.y_m;
    const double psi = from_navigation ? real.navigation.heading_rad : f.mission.start_heading_rad;
    RoverWorkspace ws;
    const Eigen::VectorXd rest = f.model->CalcRestingState(px, py, psi, ws);
    const int off = sys.observer()->offset();
    EXPECT_EQ(x.segment<RoverState::kSize>(off), rest) << from_navigation;
    EXPECT_EQ(sys.series().Column(Signal::kObserverX)[0], px);
    EXPECT_EQ(sys.series().Column(Signal::kObserverY)[0], py);
    // The real rover's measurement is noisy (1 cm), so the two starts differ.
    EXPECT_NE(real.measurement.x_m, f.mission.start.x_m);
    EXPECT_NE(real.navigation.heading_rad, f.mission.start_heading_rad);
    EXPECT_EQ(x[RoverState::kX], f.mission.start.x_m);  // the real rover stays at the truth
  }
}

TEST(MissionSystemRoots, EachRootStopsWithItsStatus) {
  const Fixture f;
  struct Case {
    int root;
    RunStatus status;
    const char* who;
  };
  const int n = RoverModel::kRootCount;
  for (const Case& c : {Case{0, RunStatus::kTipOverRoll, "rover"},
                        Case{1, RunStatus::kTipOverPitch, "rover"},
                        Case{2, RunStatus::kLeftTerrain, "rover"},
                        Case{n + 0, RunStatus::kTipOverRoll, "observer"},
                        Case{n + 2, RunStatus::kLeftTerrain, "observer"}}) {
    auto sys = f.Make(ObserverMode::kClosedLoop, true);
    Eigen::VectorXd x = sys->InitialState();
    std::vector<int> roots(static_cast<size_t>(sys->RootCount()), 0);
    roots[static_cast<size_t>(c.root)] = -1;
    const DiscreteOutcome o = sys->OnRoot(roots, 1.0, x);
    EXPECT_TRUE(o.stop);
    ASSERT_TRUE(sys->outcome().stop_status.has_value()) << c.root;
    EXPECT_EQ(*sys->outcome().stop_status, c.status) << c.root;
    EXPECT_EQ(sys->outcome().stop_reason.rfind(c.who, 0), 0u) << sys->outcome().stop_reason;
  }
}

// The controllers move the held voltages from the first samples on (their integrators start at
// rest), so both rovers' current rows and the monitor filters' rows jump.
TEST(MissionSystemHeldInputs, JumpIsTheRightHandSideDifference) {
  const Fixture f;
  for (const auto& [mode, monitor] :
       {std::pair{ObserverMode::kClosedLoop, true}, std::pair{ObserverMode::kNone, false}}) {
    auto sys = f.Make(mode, monitor);
    Eigen::VectorXd x = sys->InitialState();
    sys->OnSample(0, 0.0, x);
    double largest = 0.0;
    for (long k = 1; k <= 3; ++k)
      largest = std::max(largest, ExpectHeldInputJumpIsTheRhsDifference(*sys, k, k * 0.02, x));
    EXPECT_GT(largest, 0.0) << ToString(mode) << ": the held inputs never moved";
  }
}

}  // namespace
}  // namespace roverhm
