// HealthMonitor: state layout, steady-state initialisation, a sampled-data run (RK4 on
// CalcDerivatives between samples, as the CVODE-coupled system would do) with a heading-residual
// step, constant Jacobian vs finite differences and triplets, no allocation per sample/RHS, and
// the model/data split (one const model shared by interleaved runs).
#include "core/monitor/health_monitor.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/guidance/angles.h"

// Counts global operator new calls so the test can assert that the per-RHS and per-sample
// paths do not allocate (std::vector, std::string, ... all go through it; Eigen's own
// allocator does not, which is why LinearFilter.SegmentsBindWithoutCopy checks the Eigen side).
// Under AddressSanitizer the sanitizer owns the allocator, so the counting replacement (and
// the test that needs it) is compiled only in ordinary builds.
#if defined(__SANITIZE_ADDRESS__)
#define ROVERHM_COUNT_ALLOCATIONS 0
#else
#define ROVERHM_COUNT_ALLOCATIONS 1
namespace {
std::atomic<long> g_new_calls{0};
}  // namespace
// g++ 12 inlines the replaced operators into callers and then reports free() on memory from
// "operator new" as mismatched: it is the replacement pair itself, so the pairing is right.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_new_calls;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace roverhm {
namespace {

constexpr double kTight = 1e-12;  // identities that only involve rounding

MonitorInputs Nominal(double t) {
  MonitorInputs in;
  in.x_m = 0.25 * t;  // north at cruise speed toward (20, 0)
  in.target_x_m = 20.0;
  in.forward_accel_m_s2 = 0.0;
  in.v_left_V = in.v_right_V = 6.0;
  in.heading_residual_rad = 0.001;
  in.velocity_residual_m_s = 0.002;
  return in;
}

// RK4 over one sample period with held inputs (the monitor's ODE is linear with constant input;
// h = T/20 = 1 ms gives errors ~(hλ)⁴ ≈ 1e-11).
void Integrate(const HealthMonitor& m, const HealthMonitorData& data, Eigen::VectorXd& x, double T) {
  const int steps = 20;
  const double h = T / steps;
  const int n = m.StateSize();
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), tmp(n);
  for (int i = 0; i < steps; ++i) {
    m.CalcDerivatives(data, x, k1);
    tmp = x + 0.5 * h * k1;
    m.CalcDerivatives(data, tmp, k2);
    tmp = x + 0.5 * h * k2;
    m.CalcDerivatives(data, tmp, k3);
    tmp = x + h * k3;
    m.CalcDerivatives(data, tmp, k4);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
}

TEST(HealthMonitor, StateLayoutAndNames) {
  // Defaults: every residual channel (residuals.h) has a first-order HPF and LPF.
  const HealthMonitor d{HealthMonitorParams{}};
  EXPECT_EQ(d.StateSize(), 2 + 2 * kResidualChannelCount);  // health 2 | 16 channels × (1 + 1)
  for (int c = 0; c < kResidualChannelCount; ++c) {
    EXPECT_EQ(d.layout().channel_offset[c], 2 + 2 * c) << c;
    EXPECT_EQ(d.layout().channel_size[c], 2) << c;
  }
  const std::vector<std::string> dn = d.StateNames();
  ASSERT_EQ(dn.size(), static_cast<size_t>(d.StateSize()));
  EXPECT_EQ(dn[6], "wheel_speed_threshold.front-left.hpf.x1");
  EXPECT_EQ(dn[2 + 2 * ChannelIndex(ResidualFamily::kMotorCurrent, 5) + 1],
            "motor_current_threshold.rear-right.lpf.x1");
  EXPECT_EQ(dn.back(), "effort_threshold.right.lpf.x1");
  // The paper's two residuals only (actuator_residuals off): the old 6-state layout.
  HealthMonitorParams p = MonitorPreset("paper");
  const HealthMonitor a(p);
  EXPECT_EQ(a.StateSize(), 6);  // health 2 | heading HPF 1 + LPF 1 | velocity 1 + 1
  EXPECT_EQ(a.layout().channel_offset[0], 2);
  EXPECT_EQ(a.layout().channel_offset[1], 4);
  EXPECT_EQ(a.layout().channel_size[kPaperChannelCount], 0);  // channels not run have no block
  p.heading_threshold.hpf = FilterSpec::HighPass(2, 0.5);
  p.velocity_threshold.lpf = FilterSpec::LowPass(2, 1.0);
  const HealthMonitor b(p);
  EXPECT_EQ(b.StateSize(), 8);
  EXPECT_EQ(b.layout().channel_offset[1], 5);
  const std::vector<std::string> names = b.StateNames();
  ASSERT_EQ(names.size(), 8u);
  EXPECT_EQ(names[0], "health_filter.x1");
  EXPECT_EQ(names[3], "heading_threshold.hpf.x2");
  EXPECT_EQ(names[4], "heading_threshold.lpf.x1");
  EXPECT_EQ(names[7], "velocity_threshold.lpf.x2");
}

// monitor.detector chooses which test's alarm the verdicts read (docs/model.md 7.9); every test
// is computed at every sample. R_ψ = 0.1 rad at a steady-state start: the adaptive tolerance is
// c + κ H |R| ≤ 0.01745 + 0.03 < 0.1 (alarm), the static level 1 rad is not reached, and the
// CUSUM's G = R/c − ν = 5.73 − 0.5 = 5.23 alarms for h = 1 and not for h = 100.
TEST(HealthMonitor, DetectorChoosesWhichTestAlarms) {
  MonitorInputs in = Nominal(0.0);
  in.heading_residual_rad = 0.1;
  for (Detector d : {Detector::kAdaptive, Detector::kStatic, Detector::kCusum})
    for (double h : {100.0, 1.0}) {
      SCOPED_TRACE(std::string(ToString(d)) + ", h = " + std::to_string(h));
      HealthMonitorParams p;
      p.detector = d;
      p.heading_static.level = 1.0;
      p.heading_threshold.c = DegToRad(1.0);
      p.heading_threshold.kappa = 0.3;
      p.heading_threshold.cusum = {0.5, h};
      const HealthMonitor m{p};
      HealthMonitorData data;
      Eigen::VectorXd x(m.StateSize());
      m.CalcInitialState(in, x);
      const MonitorSample s = m.OnSample(data, 0, 0.0, x, in);
      EXPECT_TRUE(s.heading.adaptive.alarm);
      EXPECT_FALSE(s.heading.static_alarm);
      EXPECT_EQ(s.heading.adaptive.cusum_alarm, h == 1.0);
      const bool expected = d == Detector::kAdaptive ? true : d == Detector::kStatic ? false : h == 1.0;
      EXPECT_EQ(s.heading.alarm, expected);
    }
}

TEST(HealthMonitor, SteadyStateInitialisationHasNoTransient) {
  // ΔR_tol,0 = c + κ H_0 |R_0| for both the default (command input, the calibrated c and κ) and
  // the paper preset (residual input: c = 2°, κ = 1), and every filter at rest (the nominal
  // inputs carry no map slope or roughness: terrain factor 1).
  for (const char* preset : {"default", "paper"}) {
    const HealthMonitorParams p = MonitorPreset(preset);
    const HealthMonitor m{p};
    HealthMonitorData data;
    const MonitorInputs in0 = Nominal(0.0);
    Eigen::VectorXd x(m.StateSize()), xdot(m.StateSize());
    m.CalcInitialState(in0, x);
    const MonitorSample s = m.OnSample(data, 0, 0.0, x, in0);
    EXPECT_NEAR(s.health_filtered, s.health_raw, kTight) << preset;
    EXPECT_NEAR(s.heading.adaptive.th_d, 0.0, kTight) << preset;
    const double c = std::string(preset) == "paper" ? DegToRad(2.0) : p.heading_threshold.c;
    const double kappa = std::string(preset) == "paper" ? 1.0 : p.heading_threshold.kappa;
    EXPECT_NEAR(s.heading.adaptive.tolerance, c + kappa * s.health_filtered * 0.001, kTight) << preset;
    EXPECT_FALSE(s.heading.adaptive.alarm) << preset;
    EXPECT_FALSE(s.velocity.adaptive.alarm) << preset;
    for (int ch = kPaperChannelCount; ch < p.ChannelsUsed(); ++ch)
      EXPECT_FALSE(s.channel(ch).adaptive.alarm) << preset << " " << ChannelName(ch);
    m.CalcDerivatives(data, x, xdot);
    EXPECT_LT(xdot.norm(), 1e-12) << preset;
  }
  const MonitorInputs in0 = Nominal(0.0);
  Eigen::VectorXd x(HealthMonitor{}.StateSize());
  // Zero initialisation: the health filter starts at H = 0.
  HealthMonitorParams pz;
  pz.initial_state = FilterInit::kZero;
  const HealthMonitor mz(pz);
  HealthMonitorData dz;
  mz.CalcInitialState(in0, x);
  EXPECT_EQ(x.norm(), 0.0);
  EXPECT_EQ(mz.OnSample(dz, 0, 0.0, x, in0).health_filtered, 0.0);
}

TEST(HealthMonitor, HeadingStepRaisesAlarmAndHealthFilterLags) {
  // Raw signals (no vital smoothing) so the lag measured is the health filter's alone.
  HealthMonitorParams raw;
  raw.vitals = VitalParams::Paper();  // the raw-signal form this test was written for
  raw.vitals.accel_smoothing_s = raw.vitals.distance_rate_smoothing_s = 0.0;
  raw.vitals.heading_rate_smoothing_s = raw.vitals.voltage_rate_smoothing_s = 0.0;
  raw.heading_static.level = DegToRad(5.0);  // the paper preset's static level (§7.7), under the 10° step
  const HealthMonitor m{raw};
  HealthMonitorData data;
  const double T = 0.02;
  const long kf = 250;  // fault at t = 5 s
  Eigen::VectorXd x(m.StateSize());
  MonitorInputs in = Nominal(0.0);
  m.CalcInitialState(in, x);
  MonitorSample first_fault, last;
  double h_before = 0.0;
  bool any_alarm_before = false;
  for (long k = 0; k <= 400; ++k) {
    const double t = k * T;
    in = Nominal(t);
    if (k >= kf) {
      in.heading_residual_rad = 10.0 * M_PI / 180.0;  // gyro offset seen by the residual
      in.yaw_rate_rad_s = 0.6;                          // vitals degraded: ψ̇ vital ~0.68
    }
    const MonitorSample s = m.OnSample(data, k, t, x, in);
    if (k < kf) {
      any_alarm_before = any_alarm_before || s.heading.adaptive.alarm || s.velocity.adaptive.alarm ||
                         s.heading.static_alarm || s.velocity.static_alarm;
      h_before = s.health_filtered;
    }
    if (k == kf) first_fault = s;
    last = s;
    Integrate(m, data, x, T);
  }
  EXPECT_FALSE(any_alarm_before);
  EXPECT_TRUE(first_fault.heading.adaptive.alarm);  // abrupt fault: alarm at the onset sample
  EXPECT_TRUE(first_fault.heading.static_alarm);     // 10° > 5°
  EXPECT_FALSE(first_fault.velocity.adaptive.alarm);
  // H_f at the onset sample has not yet seen the degraded vitals (strictly proper filter).
  // (1e-6: the filter is still settling from its k = 0 start by ~1e-8 per sample.)
  EXPECT_NEAR(first_fault.health_filtered, h_before, 1e-6);
  EXPECT_LT(first_fault.health_raw, h_before - 0.2);
  // Three seconds later the filtered health has settled near the degraded H_raw.
  EXPECT_NEAR(last.health_filtered, last.health_raw, 1e-3);
  EXPECT_LT(last.health_filtered, h_before - 0.2);
}

TEST(HealthMonitor, JacobianIsConstantAndMatchesFiniteDifferences) {
  HealthMonitorParams p;
  p.heading_threshold.hpf = FilterSpec::HighPass(2, 0.5);
  const HealthMonitor m(p);
  HealthMonitorData data;
  const int n = m.StateSize();
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -0.3, 0.8), f0(n), f1(n);
  m.CalcInitialState(Nominal(0.0), f0);
  m.OnSample(data, 0, 0.0, f0, Nominal(0.0));  // some held inputs
  Eigen::MatrixXd J(n, n);
  m.CalcJacobian(J);
  m.CalcDerivatives(data, x, f0);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x;
    xp(j) += 1e-6;
    m.CalcDerivatives(data, xp, f1);
    EXPECT_LT(((f1 - f0) / 1e-6 - J.col(j)).norm(), 1e-5 * (1 + J.norm())) << "column " << j;
  }
  std::vector<Eigen::Triplet<double>> t;
  m.AppendJacobianTriplets(10, t);
  Eigen::MatrixXd from_t = Eigen::MatrixXd::Zero(10 + n, 10 + n);
  for (const auto& e : t) from_t(e.row(), e.col()) += e.value();
  EXPECT_TRUE(from_t.bottomRightCorner(n, n).isApprox(J));
  EXPECT_EQ(from_t.topRows(10).norm(), 0.0);
}

#if ROVERHM_COUNT_ALLOCATIONS
TEST(HealthMonitor, SampleAndDerivativesDoNotAllocate) {
  const HealthMonitor m{HealthMonitorParams{}};
  HealthMonitorData data;
  Eigen::VectorXd x(m.StateSize()), xdot(m.StateSize());
  m.CalcInitialState(Nominal(0.0), x);
  m.OnSample(data, 0, 0.0, x, Nominal(0.0));
  const MonitorInputs in = Nominal(0.02);
  const long before = g_new_calls.load();
  const MonitorSample s = m.OnSample(data, 1, 0.02, x, in);
  m.CalcDerivatives(data, x, xdot);
  const long after = g_new_calls.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_GE(s.health_raw, 0.0);
  // The counter works (so the assertion above can fail).
  auto* probe = new std::vector<int>(4);
  EXPECT_GT(g_new_calls.load(), after);
  delete probe;
}

#endif  // ROVERHM_COUNT_ALLOCATIONS

TEST(HealthMonitor, CommonModeVoltageIgnoresHeadingCorrections) {
  HealthMonitorParams paper;
  paper.vitals = VitalParams::Paper();  // σ = 0.4 paper form, raw signals
  const HealthMonitor m{paper};
  HealthMonitorData data;
  Eigen::VectorXd x(m.StateSize());
  MonitorInputs in = Nominal(0.0);
  m.CalcInitialState(in, x);
  m.OnSample(data, 0, 0.0, x, in);
  in = Nominal(0.02);
  in.v_left_V = 6.5;  // pure differential correction, ±0.5 V in 20 ms
  in.v_right_V = 5.5;
  const MonitorSample s = m.OnSample(data, 1, 0.02, x, in);
  EXPECT_EQ(s.signals.voltage_rate_V_s, 0.0);
  EXPECT_NEAR(s.vitals.voltage_rate, GaussianVital(0.0, 0.4, GaussianForm::kPaper), kTight);
}

// Model/data: one immutable model runs two interleaved runs, each with its own data and state,
// and each gives sample for sample what it gives alone; the data alone carries a run (a copy of
// it resumes a run). The two runs differ (a heading step in one), so mixing their data would show.
TEST(HealthMonitor, OneModelRunsInterleavedRunsThroughTheirOwnData) {
  const HealthMonitor m{HealthMonitorParams{}};
  const double T = 0.02;
  auto inputs = [](int run, long k) {
    MonitorInputs in = Nominal(k * 0.02);
    if (run == 1 && k >= 20) in.heading_residual_rad = 0.2;
    in.v_left_V += run * 0.01 * k;  // a voltage ramp: the differentiator history matters
    return in;
  };
  // Alone.
  std::vector<std::vector<MonitorSample>> alone(2);
  for (int run = 0; run < 2; ++run) {
    HealthMonitorData data;
    Eigen::VectorXd x(m.StateSize());
    for (long k = 0; k < 40; ++k) {
      alone[run].push_back(m.Step(data, k, k * T, x, inputs(run, k)));
      Integrate(m, data, x, T);
    }
  }
  // Interleaved on the same model; run 1 restarted at k = 25 from a copy of its data and state.
  HealthMonitorData data[2];
  Eigen::VectorXd x[2] = {Eigen::VectorXd(m.StateSize()), Eigen::VectorXd(m.StateSize())};
  HealthMonitorData saved_data;
  Eigen::VectorXd saved_x;
  for (long k = 0; k < 40; ++k)
    for (int run = 0; run < 2; ++run) {
      if (run == 1 && k == 25) {
        data[1] = saved_data;
        x[1] = saved_x;
      }
      const MonitorSample s = m.Step(data[run], k, k * T, x[run], inputs(run, k));
      EXPECT_EQ(s.health_filtered, alone[run][k].health_filtered) << run << " " << k;
      EXPECT_EQ(s.heading.adaptive.tolerance, alone[run][k].heading.adaptive.tolerance) << run << " " << k;
      EXPECT_EQ(s.heading.adaptive.alarm, alone[run][k].heading.adaptive.alarm) << run << " " << k;
      EXPECT_EQ(s.signals.voltage_rate_V_s, alone[run][k].signals.voltage_rate_V_s) << run << " " << k;
      Integrate(m, data[run], x[run], T);
      if (run == 1 && k == 24) {
        saved_data = data[1];
        saved_x = x[1];
      }
    }
  EXPECT_TRUE(alone[1][20].heading.adaptive.alarm);  // the runs differ where it shows
  EXPECT_FALSE(alone[0][20].heading.adaptive.alarm);
}

TEST(HealthMonitorParams, ValidateNamesThePart) {
  HealthMonitorParams p;
  p.health.eta = 0.0;
  try {
    HealthMonitor m(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("monitor.health.eta = 0"), std::string::npos) << e.what();
  }
  p = HealthMonitorParams{};
  p.velocity_static.level = -1;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
