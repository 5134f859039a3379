// SoilEstimator on constructed runs: samples built from the wheel laws themselves
// (core/plant/wheel_laws.h) for a known soil, so the estimator's equation holds exactly and what
// is tested is its recursion — exact against the batch least-squares solution, following a
// soil change with its time constant τ, and not absorbing a step fault on one wheel.
#include "core/estimation/soil_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "core/plant/wheel_laws.h"

namespace roverhm {
namespace {

constexpr double kSoilPeriod_s = 0.02;  // sample period [s]

// A constructed run: constant forward speed v, a yaw rate that sweeps ±ψ̇_a with period 10 s
// (so both sides' slips sweep through the traction curve, μ_max and C_rr are separately
// excited), constant wheel speeds, and each motor's current solved from the wheel's steady
// spin equation τ_w(i, ω) − b ω = r N (μ_max tanh(s/s₀) + f C_rr tanh(rω/v_rr)) with f the
// wheel's friction-fault factor and the motor's torque constant scaled by its degradation.
struct ConstructedRun {
  RoverParameters rover = DefaultRoverParameters();
  double speed_m_s = 0.1;
  double yaw_rate_amplitude_rad_s = 0.2;
  double rim_over_speed = 1.1;  // rω / v of every wheel
  SoilContact soil{0.6, 0.05};
  std::array<double, kWheelCount> friction_scale{1, 1, 1, 1, 1, 1};
  std::array<double, kWheelCount> torque_scale{1, 1, 1, 1, 1, 1};

  double YawRate(double t) const { return yaw_rate_amplitude_rad_s * std::sin(2.0 * M_PI * t / 10.0); }

  // The current of wheel i at time t, by bisection on the monotone τ_w(i) (to 1e-13 A).
  void Sample(double t, Measurement& m, RoverOutputs& obs) const {
    const TractionParameters& tr = rover.traction;
    const MotorParameters& motor = rover.motor;
    const double r = rover.geometry.wheel_radius_m, normal = rover.Weight_N() / kWheelCount;
    m = Measurement{};
    m.t_s = t;
    m.speed_m_s = speed_m_s;
    m.forward_accel_m_s2 = 0.0;
    m.yaw_rate_rad_s = YawRate(t);
    for (int i = 0; i < kWheelCount; ++i) {
      const size_t w = static_cast<size_t>(i);
      const double rim = rim_over_speed * speed_m_s, omega = rim / r;
      const double vt = speed_m_s - m.yaw_rate_rad_s * rover.geometry.wheel_y_m[w];
      const double slip = WheelSlip(tr, rim, vt);
      const double load = r * normal *
                              (soil.peak_friction_coefficient * TractionShape(tr, slip) +
                               friction_scale[w] * soil.rolling_resistance_coefficient * RollingShape(tr, rim)) +
                          friction_scale[w] * motor.viscous_friction_Nms_per_rad * omega;
      double lo = -50.0, hi = 50.0;
      for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
        const double mid = 0.5 * (lo + hi);
        (MotorWheelTorque(motor, torque_scale[w], mid, omega) < load ? lo : hi) = mid;
      }
      m.wheel_speed_rad_s[w] = omega;
      m.motor_current_A[w] = 0.5 * (lo + hi);
      obs.wheels[w].normal_force_N = normal;
      obs.wheels[w].slip = slip;  // the observer's own slip: an instrument of the real one
    }
  }
};

// Runs the estimator from t = t0 over `seconds`, calling `before(t)` ahead of each sample.
template <class F>
double Drive(const SoilEstimator& est, SoilEstimatorData& data, ConstructedRun& run, double t0, double seconds,
             F&& before) {
  Measurement m;
  RoverOutputs obs;
  const long n = std::lround(seconds / kSoilPeriod_s);
  double t = t0;
  for (long k = 0; k < n; ++k) {
    t = t0 + static_cast<double>(k) * kSoilPeriod_s;
    before(t);
    run.Sample(t, m, obs);
    est.Update(data, {kSoilPeriod_s, &m, &obs});
  }
  return t + kSoilPeriod_s;
}

TEST(SoilRegressionUpdate, IsTheBatchWeightedLeastSquaresSolution) {
  // Noise-free equations y = θ*ᵀφ with scattered φ. Without forgetting (λ = 1) the recursion
  // must equal, to rounding, the batch regularised least squares
  //     θ = (Λ₀ + Σ φφᵀ/σ²)⁻¹ (Λ₀ θ₀ + Σ φ y/σ²);
  // with forgetting its information must be the batch's λ-weighted one with the prior floor,
  //     Λ_n = λ Λ_{n−1} + (1 − λ) Λ₀ + Σ φφᵀ/σ²,
  // and θ the truth.
  const Eigen::Vector2d truth(0.73, 0.041), theta0(0.6, 0.05);
  const Eigen::Matrix2d prior = Eigen::Vector2d(25.0, 400.0).asDiagonal();
  const double sigma = 0.01;
  for (const double lambda : {1.0, std::exp(-kSoilPeriod_s / 5.0)}) {
    Eigen::Vector2d theta = theta0;
    Eigen::Matrix2d info = prior;
    Eigen::Matrix2d batch_info = prior;
    Eigen::Vector2d batch_rhs = prior * theta0;  // the λ = 1 right-hand side
    for (int k = 0; k < 300; ++k) {
      SoilEquation eq[2];
      for (int e = 0; e < 2; ++e) {
        eq[e].phi = {std::sin(0.37 * k + 1.3 * e), 0.8 + 0.2 * std::cos(0.11 * k + e)};
        eq[e].y = eq[e].phi.dot(truth);
      }
      SoilRegressionUpdate(lambda, prior, sigma, eq, 2, theta, info);
      batch_info = lambda * batch_info + (1.0 - lambda) * prior;
      for (const SoilEquation& q : eq) {
        batch_info += q.phi * q.phi.transpose() / (sigma * sigma);
        batch_rhs += q.phi * q.y / (sigma * sigma);
      }
    }
    EXPECT_LT((info - batch_info).norm(), 1e-12 * batch_info.norm()) << "lambda " << lambda;
    if (lambda == 1.0) {
      EXPECT_LT((theta - batch_info.ldlt().solve(batch_rhs)).norm(), 1e-12);
    }
    // The prior's remaining pull Λ⁻¹Λ₀(θ₀ − θ*) is ~1e-6 here (25-400 against ~1e7 of data).
    EXPECT_LT((theta - truth).norm(), 1e-5) << "lambda " << lambda;
  }
}

TEST(SoilRegressionUpdate, WithoutEquationsOnlyRelaxesTheInformationTowardThePrior) {
  const Eigen::Matrix2d prior = Eigen::Vector2d(25.0, 400.0).asDiagonal();
  Eigen::Vector2d theta(0.7, 0.04);
  Eigen::Matrix2d info = Eigen::Vector2d(1e6, 1e6).asDiagonal();
  const double lambda = 0.9;
  SoilRegressionUpdate(lambda, prior, 0.01, nullptr, 0, theta, info);
  EXPECT_EQ(theta, Eigen::Vector2d(0.7, 0.04));
  EXPECT_NEAR(info(0, 0), 0.9 * 1e6 + 0.1 * 25.0, 1e-6);
  EXPECT_NEAR(info(1, 1), 0.9 * 1e6 + 0.1 * 400.0, 1e-6);
}

TEST(SoilEstimator, ConvergesToTheRunsSoilAndFollowsAChangeWithItsTimeConstant) {
  SoilEstimatorParams p;  // τ = 20 s
  ConstructedRun run;
  run.soil = {0.7, 0.06};
  const SoilEstimator est(p, run.rover, SoilContact{0.6, 0.05});
  SoilEstimatorData data;
  est.Initialise(data);
  // From the nominal 0.6 the first seconds of sweeping slip reach the run's soil: the prior's
  // information (1/0.2²) is small against one equation's (1/0.01²). Within τ it is there to
  // 1e-6 (the data are exact).
  double t = Drive(est, data, run, 0.0, p.time_constant_s, [](double) {});
  EXPECT_NEAR(data.theta(0), 0.7, 1e-6);
  EXPECT_NEAR(data.theta(1), 0.06, 1e-6);
  EXPECT_GT(data.friction_equations, 0);
  EXPECT_GT(data.resistance_equations, 0);
  // Saturate the information (3 τ more), then change the soil. Once the information is at its
  // steady state Λ∞ ≈ Σφφᵀ/σ² / (1 − λ), each step removes the fraction 1 − λ = T/τ of the
  // error: e(t) = e₀ exp(−t/τ). The sweep makes the excitation uneven over a period, so the
  // fraction left after τ is e⁻¹ = 0.37 within ±0.1.
  t = Drive(est, data, run, t, 3 * p.time_constant_s, [](double) {});
  run.soil = {0.5, 0.06};
  Drive(est, data, run, t, p.time_constant_s, [](double) {});
  const double left = (data.theta(0) - 0.5) / (0.7 - 0.5);
  EXPECT_NEAR(left, std::exp(-1.0), 0.1) << "mu " << data.theta(0);
  // And it reaches the new soil (to 2 %) within 4 τ.
  Drive(est, data, run, t + p.time_constant_s, 3 * p.time_constant_s, [](double) {});
  EXPECT_NEAR(data.theta(0), 0.5, 0.02 * 0.2);
}

TEST(SoilEstimator, DoesNotAbsorbAStepFaultOnOneWheel) {
  // A friction fault (×3 on b and C_rr) or a motor degradation (K_t × 0.5) on one wheel of each
  // side: each makes that wheel's equation wrong by far more than σ. The side's median wheel is
  // a healthy one, so over a full τ after the onset the estimate is the one a fault-free twin
  // of the run gives (to rounding): nothing of the fault is absorbed, at any time.
  for (const bool friction : {true, false}) {
    SoilEstimatorParams p;
    ConstructedRun run, twin;
    run.soil = twin.soil = {0.65, 0.05};
    const SoilEstimator est(p, run.rover, SoilContact{0.6, 0.05});
    SoilEstimatorData data, twin_data;
    est.Initialise(data);
    est.Initialise(twin_data);
    const double t = Drive(est, data, run, 0.0, 2 * p.time_constant_s, [](double) {});
    Drive(est, twin_data, twin, 0.0, 2 * p.time_constant_s, [](double) {});
    ASSERT_NEAR(data.theta(0), 0.65, 1e-6);
    if (friction) {
      run.friction_scale[0] = 3.0;  // front-left
      run.friction_scale[4] = 3.0;  // middle-right
    } else {
      run.torque_scale[1] = 0.5;  // middle-left
      run.torque_scale[5] = 0.5;  // rear-right
    }
    long healthy = 0, updates = 0;
    Measurement m;
    RoverOutputs obs;
    const long n = std::lround(p.time_constant_s / kSoilPeriod_s);
    for (long k = 0; k < n; ++k) {
      run.Sample(t + static_cast<double>(k) * kSoilPeriod_s, m, obs);
      est.Update(data, {kSoilPeriod_s, &m, &obs});
      const auto& scale = friction ? run.friction_scale : run.torque_scale;
      for (const int used : data.used_wheel) {
        ++updates;
        if (used >= 0 && scale[static_cast<size_t>(used)] == 1.0) ++healthy;
      }
    }
    Drive(est, twin_data, twin, t, p.time_constant_s, [](double) {});
    EXPECT_LT((data.theta - twin_data.theta).norm(), 1e-12) << (friction ? "friction" : "degradation");
    EXPECT_NEAR(data.theta(0), 0.65, 1e-6);
    // Every side update used a healthy wheel.
    EXPECT_EQ(healthy, updates) << (friction ? "friction" : "degradation");
  }
}

TEST(SoilEstimator, OnAStraightLegOnlyTheRollingResistanceMoves) {
  // No turn, no slip beyond the rim offset's: the observer's slip stays under the gate, so
  // μ_max keeps its start and only C_rr learns the run's value.
  SoilEstimatorParams p;
  p.slip_gate = 0.2;
  ConstructedRun run;
  run.yaw_rate_amplitude_rad_s = 0.0;
  run.soil = {0.6, 0.08};
  const SoilEstimator est(p, run.rover, SoilContact{0.6, 0.05});
  SoilEstimatorData data;
  est.Initialise(data);
  Drive(est, data, run, 0.0, p.time_constant_s, [](double) {});
  EXPECT_EQ(data.friction_equations, 0);
  EXPECT_DOUBLE_EQ(data.theta(0), 0.6);
  EXPECT_NEAR(data.theta(1), 0.08, 1e-6);
}

TEST(SoilEstimator, HoldsItsEstimateBelowTheMinimumSpeedAndStartsAboveIt) {
  // A run at 0.04 m/s, under the default v_min = 0.05 m/s, on a soil other than the nominal:
  // nothing moves, not even the information (no forgetting). The same run at 0.1 m/s learns it.
  SoilEstimatorParams p;
  ConstructedRun run;
  run.soil = {0.5, 0.08};
  run.speed_m_s = 0.04;
  const SoilEstimator est(p, run.rover, SoilContact{0.6, 0.05});
  SoilEstimatorData data;
  est.Initialise(data);
  const Eigen::Matrix2d start = data.information;
  double t = Drive(est, data, run, 0.0, 10.0, [](double) {});
  EXPECT_EQ(data.friction_equations + data.resistance_equations, 0);
  EXPECT_DOUBLE_EQ(data.theta(0), 0.6);
  EXPECT_DOUBLE_EQ(data.theta(1), 0.05);
  EXPECT_EQ(data.information, start);
  run.speed_m_s = 0.1;
  Drive(est, data, run, t, 5.0 * p.time_constant_s, [](double) {});
  EXPECT_GT(data.friction_equations, 0);
  // Exact equations once the speed filter has followed the step to 0.1 m/s (its lag biases the
  // first slips; that bias is forgotten with τ): after 5τ the estimate is at the run's soil.
  EXPECT_NEAR(data.theta(0), 0.5, 1e-3);
  EXPECT_NEAR(data.theta(1), 0.08, 1e-3);
}

TEST(SoilEstimatorParams, ValidateNamesTheField) {
  SoilEstimatorParams p;
  p.time_constant_s = 0.0;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("observer.soil.time_constant_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace roverhm
