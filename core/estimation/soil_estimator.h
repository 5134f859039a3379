// SoilEstimator: the observer's online estimate of the soil it drives on — the peak wheel-soil
// friction μ_max and the rolling-resistance coefficient C_rr (docs/model.md §2.12) — from the
// real rover's measured wheel speeds, motor currents, forward speed, forward acceleration and
// yaw rate, and the normal loads and slips of the observer's own model at the same sample.
//
// The equation. A wheel's spin equation J ω̇ = τ_w(i, ω) − r F_t − b ω − τ_rr, with the laws of
// core/plant/wheel_laws.h, is linear in the two soil constants:
//
//     y_i = [τ_w(i_i, ω_i) − b ω_i − J ω̇_i] / (r N_i)
//         = μ_max · tanh(s_i/s₀) + C_rr · tanh(r ω_i/v_rr)  =  θᵀ φ_i,      θ = [μ_max, C_rr]
//
// τ_w from the observer's motor model at the measured current and wheel speed; ω̇ the difference
// of two consecutive encoder samples over T_s, so y and φ are the means of the interval's two
// end samples (trapezoid: second-order in T_s); s_i the regularised slip of the measured rim
// speed r ω_i against the wheel's ground speed v_t,i = v̂ − ψ̇ y_i (ψ̇ the measured yaw rate, y_i
// the wheel's lateral position, v̂ the forward speed: the speed sensor corrected with the
// integrated accelerometer, a complementary filter of gain K = 1 − exp(−ω_v T_s), which brings
// the default 5 mm/s speed noise to ≈ 1.4 mm/s); N_i the observer's normal load (its model on
// its map). The equation is in units of a friction coefficient: y = 0.05 at cruise on flat ground.
//
// What is observable (why one pair for the whole rover, and why μ_max only in turns). The soil
// is one material under the 0.42 m track, and in a skid-steered turn the two sides slip in
// opposite directions: both sides' equations carry the same μ_max, so one estimate uses twice
// the information a per-side estimate would. C_rr is seen at every sample (tanh(r ω/v_rr) ≈ ±1
// whenever the wheel turns). μ_max multiplies tanh(s/s₀), and on a straight leg s ≈ 0.01, the
// same size as the slip error of the speed noise (≈ 0.006): regressing on it would attenuate
// μ_max toward 0 (errors in the regressor). So a wheel's equation informs μ_max only while the
// observer's own slip at that wheel — noise-free, and an instrument of the real one — exceeds
// `slip_gate` (turns, accelerations: |s| 0.1–1); below it the equation updates C_rr alone with
// μ_max held at its estimate (y − μ̂ φ_μ = C_rr φ_C).
//
// Common mode only. Soil acts on all wheels alike; a wheel fault (motor failure or degradation,
// friction) makes one wheel's equation wrong — its torque or its resistance is not the model's —
// and leaves the others exact, because each equation is that wheel's own physics (the healthy
// wheels working harder to drag a failed one still obey it). Per side, the estimator uses only
// the wheel whose prediction error y_i − θ̂ᵀφ_i is the median of the side's three, so one wrong
// wheel per side never enters. And what the estimate changes in the observer acts on every
// wheel of a side alike, which the structured per-wheel residuals cancel
// (core/monitor/residuals.h): a single-wheel fault stays at full size in them whatever the
// estimate does.
//
// Recursive least squares with bounded forgetting, in information form (Λ = P⁻¹), at every
// sample with the (up to) two side equations:
//     time update   Λ⁻ = λ Λ + (1 − λ) Λ₀,   θ⁻ = θ,        λ = exp(−T_s/τ)
//     measurement   Λ = Λ⁻ + Σ φ φᵀ/σ²,      θ = θ⁻ + Λ⁻¹ Σ φ (y − φᵀθ⁻)/σ²
// A datum's weight decays as exp(−Δt/τ): under steady excitation the estimate follows a soil
// change, and absorbs a change of the equations, with time constant τ (docs/model.md §2.12
// derives the trade-off). The information never falls below the prior's Λ₀ = diag(1/σ_μ²,
// 1/σ_C²), so a direction the data do not excite (μ_max on a straight leg) neither winds its
// covariance up nor drifts: the estimate stays where the last turn left it. Started at the
// observer's nominal soil θ₀ with Λ = Λ₀, so the first turns move it quickly. θ is clipped to
// [kMinPeakFriction, kMaxPeakFriction] × [0, kMaxRollingResistance] (a model the plant accepts).
//
// Low speed. Starting from rest (and stopping) the equations are not the steady ones the noise σ
// describes: the slip s = (rω − v)/max(|rω|, |v|, ε) is regularised at near-zero speeds and swings
// with the encoder and speed noise, tanh(rω/v_rr) crosses zero, and the J ω̇ term of the launch
// (one encoder difference) dominates y. Fed to the estimator, the first samples of a start moved
// μ̂ from 0.6 to 0.40 and Ĉ_rr from 0.05 to 0.18 within 0.2 s (serpentine, true μ = 0.5), and the
// observer's soil jumped with them. So the estimator does nothing — no equation, no forgetting —
// while the filtered ground speed |v̂| is below `min_speed_m_s` (default 0.05 m/s, a third of the
// default cruise speed): it holds θ and Λ, and starts with the first interval above it.
//
// Model/Data: SoilEstimator is immutable (parameters and the observer's rover constants);
// its per-run state is a SoilEstimatorData, updated at samples (discrete: the observer holds
// the estimate over the sample interval, so CVODE's state and Jacobian are unchanged).
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "core/config/field_table.h"
#include "core/plant/rover_model.h"
#include "core/sensors/sensor_model.h"

namespace roverhm {

// The `observer.soil.*` estimator keys (ranges: SoilEstimatorFields()).
struct SoilEstimatorParams {
  double time_constant_s = 20.0;           // τ of the forgetting, λ = exp(−T_s/τ)
  double slip_gate = 0.05;                 // |s_obs| above which an equation informs μ_max
  double prior_peak_friction_sd = 0.2;     // σ_μ of Λ₀ (the nominal μ_max's uncertainty)
  double prior_rolling_resistance_sd = 0.05;  // σ_C of Λ₀
  double equation_noise = 0.01;            // σ of y (current and encoder noise: ≈ 0.008)
  double speed_bandwidth_rad_s = 4.0;      // ω_v of the ground-speed complementary filter
  double min_speed_m_s = 0.05;             // v_min: no update while |v̂| < v_min (start, stops)
  // Throws std::invalid_argument naming "<name>.<field>" and its value.
  void Validate(const std::string& name = "observer.soil") const;
  bool operator==(const SoilEstimatorParams& o) const;
};
const FieldTable<SoilEstimatorParams>& SoilEstimatorFields();

// Per-run state of the estimator.
struct SoilEstimatorData {
  Eigen::Vector2d theta = Eigen::Vector2d::Zero();        // [μ_max, C_rr]
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();  // Λ
  double speed_m_s = 0.0;                                 // v̂
  double accel_m_s2 = 0.0;                                // a_x of the previous sample
  // Per wheel, the previous sample's end of the interval equation.
  struct Wheel {
    double static_load = 0.0;  // τ_w − b ω [N m]
    double omega_rad_s = 0.0;
    double normal_N = 0.0;
    double traction_shape = 0.0, rolling_shape = 0.0;  // tanh(s/s₀), tanh(rω/v_rr)
    double observer_slip = 0.0;
  };
  std::array<Wheel, kWheelCount> wheel{};
  long samples = 0;                // samples seen
  long friction_equations = 0;     // side equations that informed μ_max
  long resistance_equations = 0;   // side equations that informed C_rr only
  std::array<int, 2> used_wheel{-1, -1};  // the median wheel of each side at the last update

  SoilContact Soil() const { return {theta(0), theta(1)}; }
  // Standard deviations sqrt(diag Λ⁻¹) (valid for white equation noise of σ).
  Eigen::Vector2d StandardDeviation() const;
};

// What the estimator reads at one sample.
struct SoilSample {
  double sample_period_s = 0.02;
  const Measurement* real = nullptr;       // the real rover's measurement (SI)
  const RoverOutputs* observer = nullptr;  // the observer's plant outputs (normal loads, slips)
};

// Bounds of the estimate (a soil the plant model accepts; the studies' soils are 0.45–0.75).
inline constexpr double kMinPeakFriction = 0.05, kMaxPeakFriction = 2.0, kMaxRollingResistance = 0.5;

// One side equation y = θᵀφ with its weight, for SoilRegressionUpdate.
struct SoilEquation {
  double y = 0.0;
  Eigen::Vector2d phi = Eigen::Vector2d::Zero();
};

// The bounded-forgetting RLS step above on `equations` (may be empty: time update only), with
// λ, prior information Λ₀ and noise σ; θ is not clipped here.
void SoilRegressionUpdate(double lambda, const Eigen::Matrix2d& prior_information, double sigma,
                          const SoilEquation* equations, int count, Eigen::Vector2d& theta,
                          Eigen::Matrix2d& information);

class SoilEstimator {
 public:
  // `observer`: the observer's rover parameters (its motor model, wheel geometry, traction
  // shapes); `nominal`: θ₀ (the observer's assumed soil).
  SoilEstimator(const SoilEstimatorParams& params, const RoverParameters& observer, const SoilContact& nominal);

  const SoilEstimatorParams& params() const { return params_; }
  const SoilContact& nominal() const { return nominal_; }

  // θ = θ₀, Λ = Λ₀; the first Update only records its sample.
  void Initialise(SoilEstimatorData& data) const;
  // Sample k: the interval [t_{k−1}, t_k] equations and the RLS step (from the second sample).
  void Update(SoilEstimatorData& data, const SoilSample& sample) const;

 private:
  SoilEstimatorParams params_;
  RoverParameters rover_;
  SoilContact nominal_;
  Eigen::Matrix2d prior_information_;
};

}  // namespace roverhm
