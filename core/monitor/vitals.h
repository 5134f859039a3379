// Rover vitals (paper §III; docs/model.md §6): four measured signals mapped to [0, 1], ~0 when the
// rover behaves nominally and ~1 when its behaviour suggests performance degradation.
//
//   vital                                   input x                       function
//   forward acceleration                    a_x         [m/s²]            Gaussian, σ_a = 0.4
//   rate of change of distance to target    ḋ_t         [m/s]             logistic, k = 20, x0 = 0.1
//   heading rate                            ψ̇           [rad/s]           Gaussian, σ_ψ̇ = 0.4
//   rate of change of commanded voltage     V̇_c         [V/s]             Gaussian, σ_V̇ = 0.4
//
// Gaussian forms:
//   kPaper       V(x) = clip₀¹( 1 − exp(−x²/2σ²) / (σ√(2π)) )      (paper eqs. for a_x, ψ̇, V_c)
//   kNormalised  V(x) = 1 − exp(−x²/2σ²)
// The paper keeps the normal-density factor 1/(σ√(2π)): for σ = 0.4 it is 0.99736, so V(0) ≈
// 0.0026 instead of 0; for σ < 1/√(2π) ≈ 0.3989 it exceeds 1 and V goes negative near x = 0,
// which is why the paper form is clipped to [0, 1]. Calibration (fitting σ) needs the
// normalised form, whose V(0) = 0 for every σ.
// Logistic:
//   V(ḋ) = 1 / (1 + exp(−k (ḋ − x0)));  at the nominal ḋ = −0.25 m/s, V = 1/(1 + e⁷) ≈ 9e−4.
//
// Reading of V_c. The paper's section title and conclusions name the *rate of change* of the
// commanded voltage, while its formula is written in V_c; with σ = 0.4 V a raw voltage of
// several volts at cruise would hold the vital at 1, so the rate V̇_c is the only reading that is
// ~0 in nominal driving, and the one used here. Which voltage (VoltageSignal):
//   kCommonMode (default)  V_c = (V_left + V_right)/2, V̇_c = dV_c/dt. With the mixer
//       V_left = u_V + u_ψ, V_right = u_V − u_ψ this is exactly the speed-loop command u_V
//       (while unsaturated): the part that reacts when the rover compensates for a halted or
//       dragging wheel or extra friction (the paper's stated purpose for this vital), without
//       the differential u_ψ, which carries heading noise × heading gains (docs/model.md §6.3).
//   kMaxAbsSide  V̇_c = max(|dV_left/dt|, |dV_right/dt|)   (the vital is even, so the sign is moot)
//   kLeft, kRight  one side's dV/dt.
//
// Discrete-time signals (VitalSignalDifferentiator), at sample k with T = t_k − t_{k−1}:
//   ḋ_t,k = (|p_k − w_k| − |p_{k−1} − w_k|) / T, w_k the waypoint active at sample k: both
//           distances are to the CURRENT target. Without a switch this is (d_k − d_{k−1})/T; when
//           the active waypoint changes between k−1 and k, the previous position is measured
//           against the NEW waypoint, so the jump in distance at collection is not
//           differentiated into a spike (a 2 m jump over 20 ms would read +100 m/s).
//   V̇_c,k = (V_c,k − V_c,k−1) / T from consecutive commanded (held) voltages.
//   ψ̇_k   = measured yaw rate (kGyro, default), or WrapAngle(ψ_m,k − ψ_m,k−1)/T
//           (kDifferencedHeading).
//   a_x,k = measured forward acceleration.
// Optional smoothing per signal (time constant τ ≥ 0; 0 = none, the paper's setting):
//   s̃_k = (τ s̃_{k−1} + T s_k) / (τ + T)  — the backward-Euler first-order low-pass, the same form
//   as the PID derivative filter; for a differenced signal this is D_k = (τ D_{k−1} + Δ_k)/(τ + T).
// At the first sample (no previous one) every differenced rate is 0; a_x and the gyro yaw
// rate pass through (they are measured directly).
#pragma once

#include <string>

namespace roverhm {

enum class GaussianForm { kPaper, kNormalised };
enum class VoltageSignal { kCommonMode, kMaxAbsSide, kLeft, kRight };
enum class HeadingRateSource { kGyro, kDifferencedHeading };

const char* ToString(GaussianForm f);       // "paper" | "normalised"
const char* ToString(VoltageSignal s);      // "common-mode" | "max-abs-side" | "left" | "right"
const char* ToString(HeadingRateSource s);  // "gyro" | "differenced-heading"
// Parse the strings above; throw std::invalid_argument naming `option` and the allowed values.
GaussianForm ParseGaussianForm(const std::string& s, const std::string& option);
VoltageSignal ParseVoltageSignal(const std::string& s, const std::string& option);
HeadingRateSource ParseHeadingRateSource(const std::string& s, const std::string& option);

struct VitalParams {
  double sigma_accel = 0.4;           // σ_a [m/s²] > 0                     (paper)
  double sigma_heading_rate = 0.4;    // σ_ψ̇ [rad/s] > 0                    (paper)
  double sigma_voltage_rate = 0.4;    // σ_V̇ [V/s] > 0                      (paper)
  double k_distance_rate = 20.0;      // k [s/m] > 0, logistic steepness    (paper)
  double x0_distance_rate_m_s = 0.1;  // x0 [m/s], finite, logistic midpoint (paper)
  GaussianForm gaussian_form = GaussianForm::kPaper;
  VoltageSignal voltage_signal = VoltageSignal::kCommonMode;
  HeadingRateSource heading_rate_source = HeadingRateSource::kGyro;
  // Smoothing time constants τ ≥ 0 of the discrete signals (0 = raw). The paper does not say
  // how noisy its signals are; with the default sensor noise (core/sensors/sensor_model.h:
  // 1 cm position, 0.2° heading) the raw differenced signals hold ḋ_t and V̇_c vitals near 1
  // (ḋ_t noise ≈ 0.7 m/s from 1 cm over 20 ms), so the defaults smooth them. Measured on the
  // fault-free straight mission (`roverhm run`): mean health over 2–5 s rises from ≈0.2 raw to
  // ≈0.84 with these values. Set all four to 0 for the raw paper form.
  double accel_smoothing_s = 0.2;
  double distance_rate_smoothing_s = 0.5;
  double heading_rate_smoothing_s = 0.2;
  double voltage_rate_smoothing_s = 0.5;
  // Throws std::invalid_argument naming "<name>.<field>" and its value.
  void Validate(const std::string& name = "vitals") const;
  bool operator==(const VitalParams& o) const;
};

// Signals fed to the vitals at one sample.
struct VitalInputs {
  double forward_accel_m_s2 = 0.0;  // a_x
  double distance_rate_m_s = 0.0;   // ḋ_t
  double heading_rate_rad_s = 0.0;  // ψ̇
  double voltage_rate_V_s = 0.0;    // V̇_c
};

// Vital values in [0, 1], in the paper's order (a_x, ḋ_t, ψ̇, V_c).
struct VitalValues {
  double forward_accel = 0.0;
  double distance_rate = 0.0;
  double heading_rate = 0.0;
  double voltage_rate = 0.0;
  double Sum() const { return forward_accel + distance_rate + heading_rate + voltage_rate; }
};

// Gaussian vital of x with width sigma > 0 in the given form.
double GaussianVital(double x, double sigma, GaussianForm form);
// Logistic vital 1/(1 + exp(−k(x − x0))); no overflow for any finite input.
double LogisticVital(double x, double k, double x0);
VitalValues CalcVitals(const VitalParams& p, const VitalInputs& in);

// Raw measured quantities at one sample, from which VitalInputs are formed.
struct VitalRawSample {
  double forward_accel_m_s2 = 0.0;   // measured a_x (gravity-compensated)
  double x_m = 0.0, y_m = 0.0;       // position used by guidance (NED)
  double target_x_m = 0.0, target_y_m = 0.0;  // active waypoint
  int target_index = 0;              // active waypoint index (logging; the ḋ_t rule needs only w)
  double heading_rad = 0.0;          // measured ψ_m (kDifferencedHeading)
  double yaw_rate_rad_s = 0.0;       // measured yaw rate (kGyro)
  double v_left_V = 0.0, v_right_V = 0.0;  // commanded (saturated, held) voltages
};

// Small stateful differentiator: consecutive samples → VitalInputs (formulas in the header
// comment). Allocation-free; cheap to copy.
class VitalSignalDifferentiator {
 public:
  VitalSignalDifferentiator() = default;
  explicit VitalSignalDifferentiator(const VitalParams& p) : p_(p) {}
  void Reset() { primed_ = false; }
  // Sample at time t_s (strictly after the previous one; throws std::invalid_argument if not).
  VitalInputs Update(double t_s, const VitalRawSample& s);
  // The same with the observer's raw sample at t_s (the fault-free expectation); the signals
  // read it according to VitalParams (today: not at all).
  VitalInputs Update(double t_s, const VitalRawSample& s, const VitalRawSample& observer);
  bool primed() const { return primed_; }
  const VitalParams& params() const { return p_; }

 private:
  VitalParams p_;
  bool primed_ = false;
  double t_prev_ = 0.0;
  VitalRawSample prev_;
  VitalInputs out_;  // last (smoothed) output
};

}  // namespace roverhm
