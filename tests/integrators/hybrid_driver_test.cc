// Tests of the hybrid-system driver: exact sample and event instants, zero-order-hold
// inputs against the exact discretisation, resets, every way a run can end, and the restart
// policy (every-sample reproduces a restart at every sample bit for bit; on-jump keeps the
// history across small input jumps within tolerance of the exact solution, and restarts on a
// large jump, an event and a state reset).
#include "integrators/hybrid_driver.h"

#include <cmath>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

// x' = -a x + u_k on [t_k, t_{k+1}), u_k = u_offset + sin(k) (held). Exact: x_{k+1} = Φ x_k + Γ u_k,
// Φ = e^{-aT}, Γ = (1 − e^{-aT}) / a.
class HeldInputDecay : public HybridSystem {
 public:
  double a = 3.0, T = 0.02;
  std::vector<double> sample_times, event_times_seen, x_at_sample;
  std::vector<double> events;
  double stop_above = 1e300;
  double u = 0.0, u_offset = 0.0;
  bool reset_at_half = false;
  int RootCount() const override { return root_level > 0 ? 1 : 0; }
  double root_level = 0.0;
  int StateSize() const override { return 1; }
  void CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> f) const override { f[0] = -a * x[0] + u; }
  void CalcRoots(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::VectorXd> g) const override { g[0] = x[0] - root_level; }
  std::string RootName(int) const override { return "level crossed"; }
  double SamplePeriod() const override { return T; }
  std::vector<double> EventTimes() const override { return events; }
  // u_k = u_offset + u_amplitude sin(u_frequency k) (+ u_step from sample step_at on).
  double u_amplitude = 1.0, u_frequency = 1.0, u_step = 0.0;
  long step_at = -1;
  bool reports_jump = false;  // CalcHeldInputJump: Δf = u_k − u_{k−1}
  double u_before = 0.0;
  double Input(long k) const {
    return u_offset + u_amplitude * std::sin(u_frequency * static_cast<double>(k)) +
           (step_at >= 0 && k >= step_at ? u_step : 0.0);
  }
  bool CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump) const override {
    jump[0] = u - u_before;
    return reports_jump;
  }
  DiscreteOutcome OnSample(long k, double t, Eigen::Ref<Eigen::VectorXd> x) override {
    sample_times.push_back(t);
    x_at_sample.push_back(x[0]);
    u_before = u;
    u = Input(k);
    if (reset_at_half && k == 25) x[0] = 10.0;
    if (x[0] > stop_above) return DiscreteOutcome::Stop("x above limit");
    return DiscreteOutcome::Continue();
  }
  DiscreteOutcome OnEvent(int, double t, Eigen::Ref<Eigen::VectorXd>) override {
    event_times_seen.push_back(t);
    // An event at a sample instant must come before that sample's update.
    order_ok = order_ok && (sample_times.empty() || sample_times.back() < t);
    return DiscreteOutcome::Continue();
  }
  bool order_ok = true;
};

IntegratorOptions Tight() {
  IntegratorOptions o;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return o;
}

TEST(HybridDriver, SamplesLandExactlyOnKT) {
  HeldInputDecay sys;
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  HybridDriverOptions o;
  o.t_final_s = 1.0;
  HybridReport r = RunHybrid(sys, *integ, x, o);
  ASSERT_EQ(r.status, HybridStatus::kCompleted) << r.message;
  // k = 0..50: 51 samples, t_k computed as k*T (bit-exact, no accumulation).
  ASSERT_EQ(sys.sample_times.size(), 51u);
  for (size_t k = 0; k < sys.sample_times.size(); ++k)
    EXPECT_EQ(sys.sample_times[k], static_cast<double>(k) * sys.T) << "k = " << k;
  EXPECT_EQ(r.samples, 51);
  EXPECT_EQ(r.stats.restarts, 49);  // re-initialised at each interior sample
}

TEST(HybridDriver, ZeroOrderHoldMatchesExactDiscretisation) {
  HeldInputDecay sys;
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3);
  HybridDriverOptions o;
  o.t_final_s = 2.0;
  ASSERT_TRUE(RunHybrid(sys, *integ, x, o).ok());
  const double Phi = std::exp(-sys.a * sys.T), Gamma = (1 - Phi) / sys.a;
  double xe = 0.3;
  for (size_t k = 0; k + 1 < sys.x_at_sample.size(); ++k) {
    EXPECT_NEAR(sys.x_at_sample[k], xe, 1e-9) << "k = " << k;  // 10x rtol·|x|, |x| < 1
    xe = Phi * xe + Gamma * std::sin(static_cast<double>(k));
  }
}

TEST(HybridDriver, EventsLandExactlyAndBeforeTheSampleAtTheSameTime) {
  HeldInputDecay sys;
  sys.events = {0.333, 0.5};  // between samples; on sample 25
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  HybridDriverOptions o;
  o.t_final_s = 1.0;
  HybridReport r = RunHybrid(sys, *integ, x, o);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(sys.event_times_seen.size(), 2u);
  EXPECT_EQ(sys.event_times_seen[0], 0.333);
  EXPECT_EQ(sys.event_times_seen[1], 0.5);
  EXPECT_TRUE(sys.order_ok);
  EXPECT_EQ(r.events, 2);
  EXPECT_EQ(sys.sample_times.size(), 51u);  // events add stops, not samples
}

TEST(HybridDriver, StateResetInSampleIsHonoured) {
  HeldInputDecay sys;
  sys.reset_at_half = true;
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  HybridDriverOptions o;
  o.t_final_s = 0.6;
  ASSERT_TRUE(RunHybrid(sys, *integ, x, o).ok());
  // One sample after the reset to 10, x has decayed by about e^{-aT} from 10.
  EXPECT_NEAR(sys.x_at_sample[26], 10.0 * std::exp(-sys.a * sys.T), 0.05);
}

TEST(HybridDriver, SystemStopIsReportedWithReasonAndTime) {
  HeldInputDecay sys;
  sys.stop_above = 0.1;
  sys.a = 0.1;
  sys.u_offset = 1.0;
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  HybridDriverOptions o;
  o.t_final_s = 10.0;
  HybridReport r = RunHybrid(sys, *integ, x, o);
  EXPECT_EQ(r.status, HybridStatus::kStoppedBySystem);
  EXPECT_EQ(r.message, "x above limit");
  EXPECT_LT(r.t_end_s, 10.0);
  EXPECT_GT(x[0], 0.1);
}

TEST(HybridDriver, RootStopsTheRunAtTheCrossing) {
  HeldInputDecay sys;
  sys.root_level = 0.2;
  sys.a = 0.0;  // x' = u_k: pure integration of the held input
  sys.u_offset = 1.0;
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  HybridDriverOptions o;
  o.t_final_s = 5.0;
  HybridReport r = RunHybrid(sys, *integ, x, o);
  ASSERT_EQ(r.status, HybridStatus::kStoppedByRoot) << r.message;
  EXPECT_NE(r.message.find("level crossed"), std::string::npos) << r.message;
  EXPECT_NEAR(x[0], 0.2, 1e-8);  // stopped on the crossing
}

class Exploding : public HybridSystem {
 public:
  int StateSize() const override { return 1; }
  void CalcDerivatives(double, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> f) const override { f[0] = x[0] * x[0]; }
  double SamplePeriod() const override { return 0.1; }
  DiscreteOutcome OnSample(long, double, Eigen::Ref<Eigen::VectorXd>) override { return {}; }
};

TEST(HybridDriver, SolverFailureIsAStatusWithFlagAndTime) {
  Exploding sys;  // x' = x^2, x(0) = 1 blows up at t = 1
  IntegratorOptions io;
  io.max_steps = 2000;
  auto integ = MakeIntegrator(sys, io);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(1);
  HybridDriverOptions o;
  o.t_final_s = 3.0;
  HybridReport r = RunHybrid(sys, *integ, x, o);
  EXPECT_EQ(r.status, HybridStatus::kSolverFailure);
  EXPECT_FALSE(r.flag_name.empty());
  EXPECT_NEAR(r.t_end_s, 1.0, 0.01);
}

// The same problem restarted at every sample by hand, the way the driver did before it had a
// restart policy: AdvanceTo the next sample, OnSample, Reset.
std::vector<double> RestartEverySampleByHand(HeldInputDecay& sys, Integrator& integ, double x0,
                                             long samples) {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, x0);
  sys.OnSample(0, 0.0, x);
  integ.Reset(0.0, x);
  for (long k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) * sys.T;
    EXPECT_TRUE(integ.AdvanceTo(t).ok());
    x = integ.state();
    sys.OnSample(k, t, x);
    integ.Reset(t, x);
  }
  return sys.x_at_sample;
}

TEST(HybridDriverRestart, EverySampleIsARestartAtEverySampleBitForBit) {
  for (const bool reports_jump : {false, true}) {
    HeldInputDecay by_hand, driven;
    by_hand.reports_jump = driven.reports_jump = reports_jump;  // every-sample never asks
    auto a = MakeIntegrator(by_hand, Tight()), b = MakeIntegrator(driven, Tight());
    const std::vector<double> expected = RestartEverySampleByHand(by_hand, *a, 0.3, 50);
    Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3);
    HybridDriverOptions o;
    o.t_final_s = 50 * driven.T + 0.5 * driven.T;  // the last sample is an interior one
    ASSERT_TRUE(RunHybrid(driven, *b, x, o).ok());
    ASSERT_GE(driven.x_at_sample.size(), expected.size());
    for (size_t k = 0; k < expected.size(); ++k) EXPECT_EQ(driven.x_at_sample[k], expected[k]) << k;
    EXPECT_EQ(b->cumulative_stats().continuations, 0);
  }
}

TEST(HybridDriverRestart, OnJumpWithoutAReportedJumpRestartsAtEverySample) {
  HeldInputDecay every, on_jump;  // reports_jump false: the system cannot say
  auto a = MakeIntegrator(every, Tight()), b = MakeIntegrator(on_jump, Tight());
  Eigen::VectorXd xa = Eigen::VectorXd::Constant(1, 0.3), xb = xa;
  HybridDriverOptions o;
  o.t_final_s = 1.0;
  ASSERT_TRUE(RunHybrid(every, *a, xa, o).ok());
  o.restart.policy = RestartPolicy::kOnJump;
  const HybridReport r = RunHybrid(on_jump, *b, xb, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(on_jump.x_at_sample, every.x_at_sample);
  EXPECT_EQ(r.stats.continuations, 0);
  EXPECT_EQ(r.stats.restarts, 49);
}

// Small input jumps (Δu ≈ 5e-6 per sample, J ≈ 0.3 at h = T): on-jump integrates across
// every sample, with fewer steps than restarting, and stays within tolerance of the exact
// zero-order-hold solution x_{k+1} = Φ x_k + Γ u_k.
TEST(HybridDriverRestart, OnJumpKeepsTheHistoryWithinToleranceOfTheExactSolution) {
  const auto setup = [](HeldInputDecay& s) {
    s.u_offset = 1.0;
    s.u_amplitude = 1e-4;
    s.u_frequency = 0.05;
    s.reports_jump = true;
  };
  HeldInputDecay every, on_jump;
  setup(every);
  setup(on_jump);
  IntegratorOptions io;
  io.rtol = 1e-6;
  io.atol = 1e-9;
  auto a = MakeIntegrator(every, io), b = MakeIntegrator(on_jump, io);
  Eigen::VectorXd xa = Eigen::VectorXd::Constant(1, 0.3), xb = xa;
  HybridDriverOptions o;
  o.t_final_s = 2.0;
  const HybridReport ra = RunHybrid(every, *a, xa, o);
  o.restart.policy = RestartPolicy::kOnJump;
  const HybridReport rb = RunHybrid(on_jump, *b, xb, o);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(rb.stats.restarts, 0);
  EXPECT_EQ(rb.stats.continuations, 99);  // every interior sample
  EXPECT_EQ(rb.jump_restarts, 0);
  EXPECT_GT(rb.max_continued_jump, 0.0);
  EXPECT_LE(rb.max_continued_jump, o.restart.jump_bound);
  EXPECT_LT(rb.stats.steps, ra.stats.steps / 3);  // one or two steps per sample, not a restart's
  const double Phi = std::exp(-on_jump.a * on_jump.T), Gamma = (1 - Phi) / on_jump.a;
  // In local tolerances (rtol |x| + atol, |x| <= 1/3): over these 100 intervals at rtol 1e-6
  // on-jump's global error reaches 2 of them, every-sample's 13 (each restart begins at order
  // 1 with a small step); the bounds leave a factor 2.5 for either.
  const double kLocal = io.rtol / 3 + io.atol;
  const double kOnJumpTolerance = 5 * kLocal, kEverySampleTolerance = 30 * kLocal;
  double xe = 0.3;
  for (size_t k = 0; k + 1 < on_jump.x_at_sample.size(); ++k) {
    EXPECT_NEAR(on_jump.x_at_sample[k], xe, kOnJumpTolerance) << "k = " << k;
    EXPECT_NEAR(every.x_at_sample[k], xe, kEverySampleTolerance) << "k = " << k;
    xe = Phi * xe + Gamma * on_jump.Input(static_cast<long>(k));
  }
}

// A jump far above the bound (Δu = 0.5 at sample 40: J ≈ 1e5), an event and a state reset
// each restart; the small jumps around them are continued.
TEST(HybridDriverRestart, OnJumpRestartsOnALargeJumpAnEventAndAStateReset) {
  HeldInputDecay sys;
  sys.u_offset = 1.0;
  sys.u_amplitude = 1e-4;
  sys.u_frequency = 0.05;
  sys.reports_jump = true;
  sys.u_step = 0.5;
  sys.step_at = 40;
  sys.reset_at_half = true;  // x = 10 at sample 25
  sys.events = {0.611};      // between samples 30 and 31
  IntegratorOptions io;
  io.rtol = 1e-6;
  io.atol = 1e-9;
  auto integ = MakeIntegrator(sys, io);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 0.3);
  HybridDriverOptions o;
  o.t_final_s = 1.0;
  o.restart.policy = RestartPolicy::kOnJump;
  const HybridReport r = RunHybrid(sys, *integ, x, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.jump_restarts, 1);      // sample 40
  EXPECT_EQ(r.stats.restarts, 3);     // + the event at 0.611 s and the reset at sample 25
  // Samples after a state reset or a large jump start from the new state: x one sample after
  // the reset to 10 has decayed by e^{-aT} (plus the held input's part), as at every-sample.
  const double Phi = std::exp(-sys.a * sys.T), Gamma = (1 - Phi) / sys.a;
  EXPECT_NEAR(sys.x_at_sample[26], Phi * 10.0 + Gamma * sys.Input(25), 1e-4);
  EXPECT_EQ(r.stats.continuations, 47);  // the 49 interior samples but 25 and 40
}

TEST(HybridDriverRestart, ParsesAndValidatesThePolicy) {
  EXPECT_EQ(ParseRestartPolicy("every-sample", "k"), RestartPolicy::kEverySample);
  EXPECT_EQ(ParseRestartPolicy("on-jump", "k"), RestartPolicy::kOnJump);
  EXPECT_EQ(std::string(ToString(RestartPolicy::kOnJump)), "on-jump");
  EXPECT_THROW(ParseRestartPolicy("never", "k"), std::invalid_argument);
  RestartOptions r;
  r.jump_bound = -1.0;
  try {
    r.Validate();
    FAIL() << "negative bound accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("restart_jump_bound"), std::string::npos) << e.what();
  }
}

TEST(HybridDriver, RejectsBadTimes) {
  HeldInputDecay sys;
  auto integ = MakeIntegrator(sys, Tight());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  HybridDriverOptions o;
  o.t_final_s = -1.0;
  EXPECT_THROW(RunHybrid(sys, *integ, x, o), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
