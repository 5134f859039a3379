// Monitor replay without CVODE (core/monitor/monitor_replay.h): the ZOH step against closed forms
// and the augmented-exponential discretisation of integrators/, the whole-monitor replay against a
// fine-step RK4 integration of the monitor's own ODE (with a period change), the health and
// threshold replays against the whole monitor and against ThresholdBlock driven with the filters'
// own exact ZOH (LinearFilter::Discretize), the identity ΔR_tol(c) = c + ΔR_tol(0) used by the c
// fit, and the scaled-threshold helpers on hand examples. (Allocation-freedom of the threshold
// replay is checked in tests/calibration/threshold_scoring_test.cc: only one executable per
// component may replace operator new, and this one already does in health_monitor_test.cc.)
#include "core/monitor/monitor_replay.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "integrators/test_problems/linear_exact.h"

namespace roverhm {
namespace {

// Empty and one-sample columns for ChannelSeries (an empty command or map column is allowed).
const std::vector<double> kNone;
const std::vector<double> kOne{1.0};

constexpr double kRounding = 1e-13;  // closed forms vs Padé-13 expm, O(1) values
constexpr double kRk4 = 1e-11;       // RK4 with 40 steps per sample: truncation ~(hλ)⁴/120 per
                                     // step, measured ≤ 1.2e-12 over the 500 samples; 10× margin
constexpr double kRk4State = 1e-10;  // the states x₂ = ẋ₁ of the 2nd-order filters scale with ω_n
                                     // (≈ 9.4 rad/s): measured ≤ 1.1e-11

// Inputs of a run with a gyro-offset-like fault at 4 s: the heading residual steps, the yaw rate
// degrades the vitals, the speed residual carries a slow oscillation, commands vary.
MonitorInputs Inputs(double t) {
  MonitorInputs in;
  in.x_m = 0.25 * t;
  in.y_m = 0.02 * std::sin(0.7 * t);
  in.target_x_m = 20.0;
  in.forward_accel_m_s2 = 0.05 * std::sin(3.1 * t);
  in.v_left_V = 6.0 + 0.3 * std::sin(1.3 * t);
  in.v_right_V = 6.0 - 0.2 * std::sin(0.9 * t);
  in.yaw_rate_rad_s = 0.02 * std::cos(2.0 * t);
  in.heading_rad = 0.1 * std::sin(0.3 * t);
  in.heading_residual_rad = 0.004 * std::sin(5.0 * t);
  in.velocity_residual_m_s = 0.003 * std::cos(4.0 * t);
  in.heading_command_rad = 3.1 + 0.1 * t;  // crosses +π: exercises unwrapping of the command
  in.velocity_command_m_s = 0.25 + 0.05 * std::sin(0.5 * t);
  if (t >= 4.0) {
    in.heading_residual_rad += DegToRad(10.0);
    in.yaw_rate_rad_s += 0.5;
  }
  return in;
}

HealthMonitorParams SecondOrderParams() {
  // One block of each input kind: heading fed its residual (the paper figure's wiring, pinned
  // explicitly now that the default is the command), velocity fed its command.
  HealthMonitorParams p;
  p.heading_threshold.input = ThresholdInput::kResidual;
  p.heading_threshold.hpf = FilterSpec::HighPass(2, 0.4, 0.8);
  p.heading_threshold.lpf = FilterSpec::LowPass(2, 1.5, 0.9);
  p.velocity_threshold.input = ThresholdInput::kCommand;
  p.velocity_threshold.kappa = 0.5;
  return p;
}

// RK4 of the monitor's own ODE over [t, t + T] with the inputs it holds.
void Rk4(const HealthMonitor& m, const HealthMonitorData& data, Eigen::VectorXd& x, double T) {
  const int steps = 40;
  const double h = T / steps;
  const int n = m.StateSize();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n);
  for (int i = 0; i < steps; ++i) {
    m.CalcDerivatives(data, x, k1);
    m.CalcDerivatives(data, x + 0.5 * h * k1, k2);
    m.CalcDerivatives(data, x + 0.5 * h * k2, k3);
    m.CalcDerivatives(data, x + h * k3, k4);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

// 20 ms samples for 6 s, then 10 ms (the replay must recompute Φ, Γ).
std::vector<double> SampleTimes() {
  std::vector<double> t;
  for (int k = 0; k <= 300; ++k) t.push_back(0.02 * k);
  for (int k = 1; k <= 200; ++k) t.push_back(6.0 + 0.01 * k);
  return t;
}

void ExpectSameSample(const MonitorSample& a, const MonitorSample& b, double tol, long k) {
  EXPECT_NEAR(a.health_filtered, b.health_filtered, tol) << "k = " << k;
  EXPECT_NEAR(a.health_raw, b.health_raw, tol) << "k = " << k;
  EXPECT_NEAR(a.heading.adaptive.tolerance, b.heading.adaptive.tolerance, tol) << "k = " << k;
  EXPECT_NEAR(a.heading.adaptive.th_d, b.heading.adaptive.th_d, tol) << "k = " << k;
  EXPECT_NEAR(a.velocity.adaptive.tolerance, b.velocity.adaptive.tolerance, tol) << "k = " << k;
  EXPECT_NEAR(a.velocity.adaptive.th_d, b.velocity.adaptive.th_d, tol) << "k = " << k;
}

TEST(ZeroOrderHold, ScalarClosedFormAndAugmentedExponential) {
  const double a = 3.0, T = 0.02;
  const ZeroOrderHold z = DiscretizeZeroOrderHold(Eigen::MatrixXd::Constant(1, 1, -a), T);
  EXPECT_NEAR(z.Phi(0, 0), std::exp(-a * T), kRounding);
  EXPECT_NEAR(z.Gamma(0, 0), (1.0 - std::exp(-a * T)) / a, kRounding);
  // A 2×2 filter: Φ against the closed-form 2×2 exponential (integrators/ linear_exact.h) and,
  // A being invertible, Γ = A⁻¹(Φ − I); with B = I and with the filter's B.
  const LinearFilter f(FilterSpec::HighPass(2, 0.7, 0.6));
  const ZeroOrderHold zf = DiscretizeZeroOrderHold(f.A(), T);
  const Eigen::Matrix2d A = f.A();
  EXPECT_LT((zf.Phi - Eigen::MatrixXd(Expm2x2(A, T))).norm(), kRounding);
  const Eigen::MatrixXd gamma = A.inverse() * (zf.Phi - Eigen::MatrixXd::Identity(2, 2));
  EXPECT_LT((zf.Gamma - gamma).norm(), kRounding);
  const ZeroOrderHold zb = DiscretizeZeroOrderHold(f.A(), f.B(), T);
  EXPECT_LT((zb.Gamma - gamma * f.B()).norm(), kRounding);
  EXPECT_THROW(DiscretizeZeroOrderHold(f.A(), 0.0), std::invalid_argument);
}

TEST(MonitorReplay, EqualsFineStepIntegrationOfTheMonitorOde) {
  const HealthMonitorParams p = SecondOrderParams();
  const HealthMonitor direct(p);
  HealthMonitorData data;
  MonitorReplay replay(p);
  const std::vector<double> t = SampleTimes();
  Eigen::VectorXd x(direct.StateSize());
  bool alarm_seen = false;
  for (size_t k = 0; k < t.size(); ++k) {
    const MonitorInputs in = Inputs(t[k]);
    if (k == 0)
      direct.CalcInitialState(in, x);
    else
      Rk4(direct, data, x, t[k] - t[k - 1]);
    const MonitorSample a = direct.OnSample(data, static_cast<long>(k), t[k], x, in);
    const MonitorSample b = replay.Step(t[k], in);
    ExpectSameSample(a, b, kRk4, static_cast<long>(k));
    EXPECT_LT((replay.state() - x).lpNorm<Eigen::Infinity>(), kRk4State) << "k = " << k;
    EXPECT_EQ(a.heading.adaptive.alarm, b.heading.adaptive.alarm) << "k = " << k;
    alarm_seen = alarm_seen || b.heading.adaptive.alarm;
  }
  EXPECT_TRUE(alarm_seen);  // the comparison covered an alarm
  EXPECT_EQ(replay.sample_count(), static_cast<long>(t.size()));
  // Reset starts a new run: the same first sample gives the same output.
  const MonitorSample first = ReplayMonitor(p, {0.0}, {Inputs(0.0)})[0];
  replay.Reset();
  ExpectSameSample(replay.Step(0.0, Inputs(0.0)), first, 0.0, 0);
  EXPECT_THROW(replay.Step(0.0, Inputs(0.0)), std::invalid_argument);  // not after t = 0
}

TEST(HealthAndThresholdReplay, ReproduceTheWholeMonitorFromLoggedSignals) {
  HealthMonitorParams p = SecondOrderParams();
  for (FilterInit init : {FilterInit::kSteadyState, FilterInit::kZero}) {
    p.initial_state = init;
    const double T = 0.02;
    std::vector<double> t;
    std::vector<MonitorInputs> in;
    for (int k = 0; k < 400; ++k) {
      t.push_back(k * T);
      in.push_back(Inputs(k * T));
    }
    const std::vector<MonitorSample> ref = ReplayMonitor(p, t, in);
    const HealthReplay health(p.vitals, p.health, T, init);
    const ThresholdReplay heading(p.heading_threshold, T, init);
    const ThresholdReplay velocity(p.velocity_threshold, T, init);
    HealthReplayState hs;
    std::vector<double> h_f, r_psi, r_v, u_psi, u_v;
    for (size_t k = 0; k < t.size(); ++k) {
      const HealthReplaySample s = health.Step(ref[k].signals, hs);
      EXPECT_NEAR(s.health_filtered, ref[k].health_filtered, kRounding) << "k = " << k;
      h_f.push_back(s.health_filtered);
      r_psi.push_back(in[k].heading_residual_rad);
      r_v.push_back(in[k].velocity_residual_m_s);
      u_psi.push_back(in[k].heading_command_rad);
      u_v.push_back(in[k].velocity_command_m_s);
    }
    std::vector<double> tol_psi, tol_v;
    heading.CalcSeries({r_psi, kNone, h_f, kNone, kNone}, tol_psi);
    velocity.CalcSeries({r_v, u_v, h_f, kNone, kNone}, tol_v);
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_NEAR(tol_psi[k], ref[k].heading.adaptive.tolerance, kRounding) << "k = " << k;
      EXPECT_NEAR(tol_v[k], ref[k].velocity.adaptive.tolerance, kRounding) << "k = " << k;
    }
    EXPECT_THROW(velocity.CalcSeries({r_v, kNone, h_f, kNone, kNone}, tol_v), std::invalid_argument);
    EXPECT_THROW(heading.CalcSeries({r_psi, kNone, kOne, kNone, kNone}, tol_psi), std::invalid_argument);
  }
}

// ThresholdBlock driven by hand with each filter's own ZOH x ← Φ x + Γ u (LinearFilter::Discretize,
// a different exponential code path from the replay's Van Loan form with b = ẋ(0)).
TEST(ThresholdReplay, EqualsThresholdBlockDrivenWithFilterZoh) {
  ThresholdParams p = ThresholdParams::HeadingDefaults();
  p.hpf = FilterSpec::HighPass(2, 0.5, 0.7);
  p.lpf = FilterSpec::LowPass(1, 2.0);
  p.kappa = 2.0;
  p.input = ThresholdInput::kCommand;
  const double T = 0.02;
  const ThresholdBlock block(p);
  const auto dh = block.hpf().Discretize(T), dl = block.lpf().Discretize(T);
  const int nh = block.hpf().StateSize(), nl = block.lpf().StateSize();
  const ThresholdReplay replay(p, T);
  ThresholdReplayState state;
  Eigen::VectorXd x(block.StateSize());
  ThresholdHeld held;
  for (int k = 0; k < 600; ++k) {
    const MonitorInputs in = Inputs(k * T);
    const double h = 0.6 + 0.3 * std::cos(0.8 * k * T);
    if (k == 0)
      block.CalcInitialState(in.heading_residual_rad, in.heading_command_rad, h, {},
                             FilterInit::kSteadyState, x);
    const ThresholdSample a =
        block.OnSample(x, in.heading_residual_rad, in.heading_command_rad, h, {}, held);
    const ThresholdSample b =
        replay.Step(in.heading_residual_rad, in.heading_command_rad, h, {}, state);
    ASSERT_NEAR(a.tolerance, b.tolerance, kRounding) << "k = " << k;
    ASSERT_NEAR(a.th_d, b.th_d, kRounding) << "k = " << k;
    ASSERT_EQ(a.alarm, b.alarm) << "k = " << k;
    x.segment(0, nh) = dh.Phi * x.segment(0, nh) + dh.Gamma * held.hpf_input;
    x.segment(nh, nl) = dl.Phi * x.segment(nh, nl) + dl.Gamma * held.lpf_input;
  }
}

// The LPF is linear with unit DC gain and starts at rest, so the constant c passes through it
// unchanged at every sample: ΔR_tol,k(c) = c + ΔR_tol,k(0) (with kZero: c(1 − e^{−t/τ})).
TEST(ThresholdReplay, ConstantComponentAddsExactly) {
  for (ThresholdInput input : {ThresholdInput::kResidual, ThresholdInput::kCommand}) {
    ThresholdParams p = ThresholdParams::VelocityDefaults();
    p.input = input;
    p.lpf = FilterSpec::LowPass(2, 1.0, 0.6);  // underdamped: overshoots a step, not a constant
    std::vector<double> r, u, h;
    for (int k = 0; k < 500; ++k) {
      const MonitorInputs in = Inputs(0.02 * k);
      r.push_back(in.velocity_residual_m_s + (k > 250 ? 0.05 : 0.0));
      u.push_back(in.velocity_command_m_s);
      h.push_back(0.5 + 0.4 * std::sin(0.01 * k));
    }
    if (input == ThresholdInput::kResidual) u.clear();  // the command may be absent
    std::vector<double> tol0, tolc;
    p.c = 0.0;
    ThresholdReplay(p, 0.02).CalcSeries({r, u, h, kNone, kNone}, tol0);
    p.c = 0.037;
    ThresholdReplay(p, 0.02).CalcSeries({r, u, h, kNone, kNone}, tolc);
    for (size_t k = 0; k < r.size(); ++k)
      EXPECT_NEAR(tolc[k] - tol0[k], 0.037, kRounding) << ToString(input) << " " << k;
    std::vector<double> tolz;
    ThresholdReplay(p, 0.02, FilterInit::kZero).CalcSeries({r, u, h, kNone, kNone}, tolz);
    // kZero: the identity does not hold (so the test can fail).
    EXPECT_GT(std::abs(tolz[1] - tolc[1]), 1e-3) << ToString(input);
  }
}

TEST(ScaledThresholds, FirstAlarmsAndCriticalScaleByHand) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<double> r = {0.1, -0.3, 0.2, 0.25, -0.9, 0.4};
  const std::vector<double> tol = {0.2, 0.2, 0.2, 0.2, 0.2, 0.2};
  const std::vector<std::uint8_t> all;
  FirstAlarms a = FindFirstAlarms(t, r, tol, all, 0.3);
  EXPECT_DOUBLE_EQ(a.before_onset_s, 0.1);  // |−0.3| > 0.2
  EXPECT_DOUBLE_EQ(a.after_onset_s, 0.3);   // 0.25 > 0.2 at t = t_f
  // Crossing between t = 0.2 (e = 0) and 0.3 (e = 0.05) is at 0.2, before onset: clamped to t_f.
  EXPECT_DOUBLE_EQ(a.after_onset_interpolated_s, 0.3);
  // |R|/tol before onset: 0.5, 1.5, 1.0 → s* = 1.5.
  EXPECT_DOUBLE_EQ(CalcCriticalScale(t, r, tol, all, 0.3), 1.5);
  a = FindFirstAlarms(t, r, tol, all, 0.3, 1.5);  // s = s*: strict inequality, no pre-onset alarm
  EXPECT_TRUE(std::isnan(a.before_onset_s));
  EXPECT_DOUBLE_EQ(a.after_onset_s, 0.4);  // 0.9 > 0.3
  // e = 0.25 − 0.3 = −0.05 at 0.3, 0.9 − 0.3 = 0.6 at 0.4: t̃ = 0.3 + 0.1·0.05/0.65.
  EXPECT_NEAR(a.after_onset_interpolated_s, 0.3 + 0.1 * 0.05 / 0.65, 1e-15);
  a = FindFirstAlarms(t, r, tol, all, 0.3, 1.49);
  EXPECT_DOUBLE_EQ(a.before_onset_s, 0.1);
  // Inactive samples are ignored.
  const std::vector<std::uint8_t> active = {1, 0, 1, 1, 0, 1};
  a = FindFirstAlarms(t, r, tol, active, 0.3);
  EXPECT_TRUE(std::isnan(a.before_onset_s));
  EXPECT_DOUBLE_EQ(a.after_onset_s, 0.3);
  a = FindFirstAlarms(t, r, tol, {1, 1, 1, 1, 0, 1}, 0.45);
  EXPECT_DOUBLE_EQ(a.after_onset_s, 0.5);
  EXPECT_DOUBLE_EQ(a.after_onset_interpolated_s, 0.5);  // the sample before is inactive
  EXPECT_DOUBLE_EQ(CalcCriticalScale(t, r, tol, active, 0.3), 1.0);
  // Fault-free: every sample is before onset.
  a = FindFirstAlarms(t, r, tol, all, NAN, 4.0);
  EXPECT_DOUBLE_EQ(a.before_onset_s, 0.4);
  EXPECT_TRUE(std::isnan(a.after_onset_s));
  EXPECT_DOUBLE_EQ(CalcCriticalScale(t, r, tol, all, NAN), 4.5);
  // A zero tolerance under a non-zero residual alarms at every scale.
  EXPECT_EQ(CalcCriticalScale(t, r, {0.2, 0.0, 0.2, 0.2, 0.2, 0.2}, all, NAN),
            std::numeric_limits<double>::infinity());
  // So does a negative tolerance, even under R = 0 (0 > s·tol for every s).
  const std::vector<double> r0 = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const std::vector<double> neg = {0.2, 0.2, -1e-6, 0.2, 0.2, 0.2};
  EXPECT_EQ(CalcCriticalScale(t, r0, neg, all, NAN), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(FindFirstAlarms(t, r0, neg, all, NAN, 100.0).before_onset_s, 0.2);
  EXPECT_EQ(CalcCriticalScale(t, r0, tol, all, NAN), 0.0);  // no residual, no alarm at any s
  EXPECT_THROW(FindFirstAlarms(t, r, {0.2}, all, 0.3), std::invalid_argument);
  EXPECT_THROW(FindFirstAlarms(t, r, tol, {1, 1}, 0.3), std::invalid_argument);
  EXPECT_THROW(FindFirstAlarms(t, r, tol, all, 0.3, 0.0), std::invalid_argument);
  EXPECT_THROW(CalcCriticalScale(t, {0.1}, tol, all, 0.3), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
