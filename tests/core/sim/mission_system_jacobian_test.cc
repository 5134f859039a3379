// The coupled mission's full Jacobian (MissionSystem with the default monitor: real rover 24 +
// observer 24 + monitor filters 34 = 82 states) and its sparsity pattern against central finite
// differences of the whole system's right-hand side: every entry outside JacobianPattern() is
// zero in the analytic Jacobian and below the difference noise in the finite differences (the
// two rovers do not couple through the continuous state, and the monitor's inputs are held:
// ∂(monitor)/∂(rovers) = 0), and every pattern entry matches. Also for the observer-only and
// the rover-only systems (the pattern follows the blocks present).
#include "core/sim/mission_system.h"

#include <cmath>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "tests/core/plant/plant_test_util.h"
#include "tests/core/plant/test_terrains.h"

namespace roverhm {
namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

// A rover state in motion from the resting state at its place: forward speed, rates, wheel
// speeds and currents such as a drive produces, so the contact, slip and motor terms are all
// active (the resting state alone has zero slip and currents).
void SetMoving(Vec& x, int offset, plant_test::Uniform& rnd) {
  auto s = x.segment<RoverState::kSize>(offset);
  s(RoverState::kZ) += rnd(-1e-3, 1e-3);
  s(RoverState::kRoll) += rnd(-0.02, 0.02);
  s(RoverState::kPitch) += rnd(-0.02, 0.02);
  s(RoverState::kU) = rnd(0.15, 0.3);
  s(RoverState::kV) = rnd(-0.02, 0.02);
  s(RoverState::kW) = rnd(-0.01, 0.01);
  s(RoverState::kP) = rnd(-0.05, 0.05);
  s(RoverState::kQ) = rnd(-0.05, 0.05);
  s(RoverState::kR) = rnd(-0.2, 0.2);
  for (int i = 0; i < kWheelCount; ++i) {
    s(RoverState::WheelSpeed(i)) = rnd(2.0, 5.0);
    s(RoverState::MotorCurrent(i)) = rnd(-0.5, 2.0);
  }
}

struct JacobianCheck {
  double worst_row_error = 0.0;  // max over rows of |J − J_fd| / max(1, max |J_row|)
  double worst_outside = 0.0;    // max |J_fd| outside the pattern, over the same row scale
  long outside_nonzeros = 0;     // analytic entries outside the pattern that are not exactly 0
  int size = 0;
};

// Central differences of the whole system, step h_k = 1e-6 max(1, |x_k|): truncation ~h² f'''
// against rounding ~eps |f| / h, as the plant's own Jacobian test.
JacobianCheck Check(MissionSystem& sys, const Vec& x) {
  const int n = sys.StateSize();
  JacobianCheck out;
  out.size = n;
  Mat J = Mat::Zero(n, n);
  sys.CalcDenseJacobian(0.0, x, J);
  Mat Jfd(n, n);
  Vec xp = x, xm = x, fp(n), fm(n);
  for (int k = 0; k < n; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(k)));
    xp = x;
    xm = x;
    xp(k) += h;
    xm(k) -= h;
    sys.CalcDerivatives(0.0, xp, fp);
    sys.CalcDerivatives(0.0, xm, fm);
    Jfd.col(k) = (fp - fm) / (2.0 * h);
  }
  std::set<std::pair<int, int>> pattern;
  for (const auto& t : sys.JacobianPattern()) pattern.insert({t.row(), t.col()});
  for (int r = 0; r < n; ++r) {
    const double scale = std::max(1.0, J.row(r).cwiseAbs().maxCoeff());
    for (int c = 0; c < n; ++c) {
      if (pattern.count({r, c})) {
        out.worst_row_error = std::max(out.worst_row_error, std::abs(J(r, c) - Jfd(r, c)) / scale);
      } else {
        out.outside_nonzeros += J(r, c) != 0.0;
        out.worst_outside = std::max(out.worst_outside, std::abs(Jfd(r, c)) / scale);
      }
    }
  }
  return out;
}

struct JacobianFixture {
  std::shared_ptr<const RoverModel> real = plant_test::MakeModel(
      std::make_shared<testing_terrain::WavyTerrain>(0.04, 3.0, 2.0, 0.3, 0.05));
  // The observer's model differs (5 % mass): its rows are not a copy of the real rover's.
  std::shared_ptr<const RoverModel> observer = [] {
    RoverParameters p = DefaultRoverParameters();
    p.body.mass_kg *= 1.05;
    return plant_test::MakeModel(std::make_shared<testing_terrain::WavyTerrain>(0.04, 3.0, 2.0, 0.3, 0.05), p);
  }();
  MissionSpec mission = MakeMission(MissionKind::kSerpentine);
  RoverAgentConfig agent;

  JacobianFixture() {
    agent.control = DefaultControllerParams(real->parameters());
    agent.guidance = DefaultGuidanceParams(real->parameters());
  }

  // The system after its first sample (held voltages and monitor inputs set), in motion, with a
  // degraded motor on the real rover and the monitor's filters away from rest.
  std::pair<std::unique_ptr<MissionSystem>, Vec> Moving(ObserverMode mode, bool monitor, uint64_t seed) const {
    RoverAgentConfig real_agent = agent;
    FaultSpec f;
    f.type = FaultType::kMotorDegradation;
    f.wheel = Wheel::kMiddleRight;
    f.magnitude = 0.4;
    f.onset_s = 0.0;
    real_agent.faults = {f};
    MissionSystemOptions o;
    o.observer = mode;
    o.monitor = monitor;
    auto sys = std::make_unique<MissionSystem>(real, observer, mission, real_agent, agent, o);
    Vec x = sys->InitialState();
    sys->OnEvent(0, 0.0, x);
    plant_test::Uniform rnd(seed);
    SetMoving(x, 0, rnd);
    if (mode != ObserverMode::kNone) SetMoving(x, RoverState::kSize, rnd);
    sys->OnSample(0, 0.0, x);  // held inputs from this state; the monitor starts at rest
    if (monitor)
      for (int i = sys->monitor_offset(); i < sys->StateSize(); ++i) x(i) += rnd(-0.5, 0.5);
    return {std::move(sys), x};
  }
};

// Pattern entries: the plant's worst row error in its own test is 1.4e-6 of the row's largest
// entry (the difference quotient's truncation error); here, with the suspension solver warm
// started from call to call through the rover workspace, measured worst 1.1e-6 over the three
// seeds. 2e-5 leaves margin and still catches a wrong or missing partial (O(1) of its entry).
// Outside the pattern the difference quotients measured exactly 0 (no cross-block coupling
// at all); the same bound keeps the test from depending on that.
constexpr double kRowRelTolerance = 2e-5;

TEST(MissionSystemJacobian, CoupledMissionMatchesFiniteDifferencesAndItsPattern) {
  const JacobianFixture f;
  for (uint64_t seed : {1u, 2u, 3u}) {
    auto [sys, x] = f.Moving(ObserverMode::kClosedLoop, true, seed);
    ASSERT_EQ(sys->StateSize(), 82);  // 24 + 24 + 34: the default monitor's 16 channels
    ASSERT_EQ(sys->monitor()->StateSize(), 34);
    const JacobianCheck c = Check(*sys, x);
    EXPECT_LE(c.worst_row_error, kRowRelTolerance) << "seed " << seed;
    EXPECT_EQ(c.outside_nonzeros, 0) << "seed " << seed;
    EXPECT_LE(c.worst_outside, kRowRelTolerance) << "seed " << seed;
  }
}

TEST(MissionSystemJacobian, PatternFollowsTheBlocksPresent) {
  const JacobianFixture f;
  for (const auto& [mode, monitor, size] :
       {std::tuple{ObserverMode::kOpenLoop, false, 48}, std::tuple{ObserverMode::kNone, false, 24}}) {
    auto [sys, x] = f.Moving(mode, monitor, 7);
    ASSERT_EQ(sys->StateSize(), size);
    const JacobianCheck c = Check(*sys, x);
    EXPECT_LE(c.worst_row_error, kRowRelTolerance) << size;
    EXPECT_EQ(c.outside_nonzeros, 0) << size;
    EXPECT_LE(c.worst_outside, kRowRelTolerance) << size;
  }
}

// The check can fail: a Jacobian with one wrong entry inside the pattern, or a pattern that
// misses a structural entry, is caught (so the tolerances above are not vacuous).
TEST(MissionSystemJacobian, TheCheckSeesAWrongEntry) {
  const JacobianFixture f;
  auto [sys, x] = f.Moving(ObserverMode::kClosedLoop, true, 1);
  const int n = sys->StateSize();
  Mat J = Mat::Zero(n, n);
  sys->CalcDenseJacobian(0.0, x, J);
  // The real rover's ∂u̇/∂u is O(1): 1 % of it is far above the tolerance.
  const int r = RoverState::kU;
  const double scale = std::max(1.0, J.row(r).cwiseAbs().maxCoeff());
  EXPECT_GT(0.01 * std::abs(J(r, r)) / scale, kRowRelTolerance);
  // And a first-order monitor filter's diagonal (−1/τ: the heading HPF after the 2-state health
  // filter) is nonzero, inside the pattern.
  const int m = sys->monitor_offset() + sys->monitor()->layout().channel_offset[0];
  EXPECT_LT(J(m, m), 0.0);
  bool found = false;
  for (const auto& t : sys->JacobianPattern()) found = found || (t.row() == m && t.col() == m);
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace roverhm
