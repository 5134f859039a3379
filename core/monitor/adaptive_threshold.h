// Adaptive threshold on one residual R (paper §V, Fig. 5; docs/model.md §7), and the sequential
// test (CUSUM) that can replace it as the monitor's detector (monitor.detector, §7.9).
//
//   ΔR_tol = LPF( th_c + th_d + th_l ),   th_c = c·T,   th_d = g·|HPF(U)|,   th_l = κ·H·|R|
//   T = 1 + β_s·S + β_q·Q       (terrain factor; S, Q the map's slope and roughness under the
//                                rover, core/monitor/map_features.h; docs/model.md §7.8)
//
// g (demand_gain) is this toolkit's: the paper's th_d is |HPF(U)| (g = 1). So is the terrain
// factor (β_s = β_q = 0, the default before calibration, is the paper's constant th_c = c).
//
// U is the high-pass input: R itself (kResidual, default — the paper's Fig. 5 wires R into the
// HPF) or a command signal (kCommand — the paper's text says "the input, U"). H is the filtered
// health. An alarm is raised at a sample where |R| > ΔR_tol. The paper gives no value of c for
// either residual; the defaults are this toolkit's (see HeadingDefaults/VelocityDefaults).
//
// Where the sample-and-hold sits (this fixes the discrete behaviour). |·| and the product κ·H·|R|
// are nonlinear and H, R, U are sampled, so the block is split into two linear continuous
// filters joined by a sampled nonlinearity. At sample k (time t_k) with states x_h(t_k), x_l(t_k)
// integrated over [t_{k−1}, t_k):
//   1. U_k                                         (for unwrap_angle: U_k = U_{k−1} + wrap(U_k − U_{k−1}))
//   2. th_d,k = |C_h x_h(t_k) + D_h U_k|           HPF output at t_k⁺, i.e. with the NEW held input
//                                                  (D_h = 1, so a step in U shows at once)
//   3. th_l,k = κ H_k |R_k|,   w_k = c + th_d,k + th_l,k
//   4. ΔR_tol,k = C_l x_l(t_k) + D_l w_k            LPF output at t_k (D_l = 0 for the low-pass,
//                                                  so ΔR_tol,k depends on w_0 … w_{k−1} only)
//   5. alarm_k = |R_k| > ΔR_tol,k
//   6. hold U_k and w_k over [t_k, t_{k+1}):   ẋ_h = A_h x_h + B_h U_k,   ẋ_l = A_l x_l + B_l w_k.
// So the HPF sees a staircase U, the LPF sees a staircase w, both are integrated exactly (by
// CVODE, or by their ZOH Φ, Γ for replay), and a step in R at sample k is compared with a
// tolerance that has not yet seen it: the first sample of an abrupt fault can always alarm.
//
// Initial state (first sample, inputs R_0, U_0, H_0): kSteadyState puts the HPF at rest for U_0
// (th_d,0 = 0) and the LPF at rest for w_0 = c + κ H_0 |R_0| (ΔR_tol,0 = w_0); kZero starts both
// at 0 (ΔR_tol,0 = 0, th_d,0 = |U_0|: a start-up transient).
//
// unwrap_angle (heading): the HPF's job is the dynamic range of U, and a ±π wrap of an angle
// residual or heading command is not dynamics; with the flag the HPF input is unwrapped
// sample to sample. th_l always uses the wrapped |R|.
//
// CUSUM (Basseville & Nikiforov, Detection of Abrupt Changes, 1993, chapter 2, §2.2). At each
// sample, after step 3, the residual is normalised by the threshold's own scale — the parts of
// the tolerance that do not depend on R (th_l does, and would let a fault widen its own scale):
//   z_k = R_k / (th_c,k + th_d,k)                    (z = ±∞ when the scale is 0 and R ≠ 0,
//                                                     0 when both are 0)
// and two one-sided tests run in parallel, one per sign of a change in the mean of z:
//   g⁺_k = max(0, g⁺_{k−1} + z_k − ν),   g⁻_k = max(0, g⁻_{k−1} − z_k − ν),   G_k = max(g⁺_k, g⁻_k)
//   alarm_k = G_k > h;   after an alarm sample both restart at 0.
// This is the book's two-sided CUSUM for a change of ±2ν in the mean of an independent unit-
// variance Gaussian sequence (§2.2.5; the recursive decision function g_k = (g_{k−1} + s_k)⁺ and
// stopping time t_a = min{k : g_k ≥ h} of §2.2.1 with the log-likelihood ratio increment
// s_k = (μ₁/σ²)(y_k − μ₁/2) of §2.1 for μ₀ = 0, σ = 1, μ₁ = 2ν, divided through by μ₁): ν is the
// drift ("reference value", half the change the test is tuned to), h the decision threshold in
// the same units. The restart after an alarm is the book's reading of CUSUM as a repeated
// sequential probability ratio test (§2.2.2): each alarm ends one test and starts the next. The
// nominal z is neither independent nor Gaussian, so ν and h are not set from the book's ARL
// formulas but fitted on nominal runs to a false-alarm budget (calibration/detector_fit.h).
// A fault whose |z| stays above ν is detected after about h/(|z| − ν) samples, however far below
// the adaptive level it sits; one with |z| − ν > h alarms on its first sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/config/field_table.h"
#include "core/monitor/linear_filter.h"
#include "core/monitor/map_features.h"

namespace roverhm {

enum class ThresholdInput { kResidual, kCommand };
const char* ToString(ThresholdInput s);  // "residual" | "command"
ThresholdInput ParseThresholdInput(const std::string& s, const std::string& option);

enum class FilterInit { kSteadyState, kZero };
const char* ToString(FilterInit s);  // "steady-state" | "zero"
FilterInit ParseFilterInit(const std::string& s, const std::string& option);

// Ranges of a threshold's levels (c, static levels) in the residual's unit and of its gains
// (κ, g): ≥ 0, and ≤ 1e3, beyond any residual of a rover (1e3 rad, m/s, rad/s, A or V: a larger
// level or gain never lets the residual alarm, which `actuator_residuals: false` says plainly).
inline constexpr ValueRange kThresholdLevelRange = Between(0, 1e3);
inline constexpr ValueRange kThresholdGainRange = Between(0, 1e3);

// Ranges of the terrain gains (β_s per unit slope, β_q per metre of roughness) and of the CUSUM's
// drift ν and decision threshold h (units of the normalised residual z).
inline constexpr ValueRange kTerrainGainRange = Between(0, 1e3);
inline constexpr ValueRange kCusumDriftRange = Between(0, 1e3);
inline constexpr ValueRange kCusumThresholdRange = Between(0, 1e9, true);

// The CUSUM of one residual (header comment).
struct CusumParams {
  double drift = 0.5;      // ν ≥ 0
  double threshold = 5.0;  // h > 0
  bool operator==(const CusumParams& o) const { return drift == o.drift && threshold == o.threshold; }
};

struct ThresholdParams {
  double c = 0.0;         // th_c, in the residual's unit (rad, m/s, rad/s, A, V); paper gives none
  double kappa = 1.0;     // κ, gain of th_l (dimensionless)
  double demand_gain = 1.0;  // g, gain of th_d (U has the residual's unit)
  FilterSpec hpf = FilterSpec::HighPass(1, 0.5);  // must be high-pass
  FilterSpec lpf = FilterSpec::LowPass(1, 1.0);   // must be low-pass
  ThresholdInput input = ThresholdInput::kResidual;
  bool unwrap_angle = false;  // unwrap the HPF input (angle residuals/commands)
  double terrain_slope_gain = 0.0;            // β_s [1 per unit slope]
  double terrain_roughness_gain_per_m = 0.0;  // β_q [1/m]
  CusumParams cusum;
  // T = 1 + β_s S + β_q Q, the factor of c at a sample with these map features.
  double TerrainFactor(const MapFeatures& m) const {
    return 1.0 + terrain_slope_gain * m.slope + terrain_roughness_gain_per_m * m.roughness_m;
  }
  // The ranges of ThresholdFields() and the filter kinds; throws std::invalid_argument naming
  // "<name>.<field>" and its value.
  void Validate(const std::string& name) const;
  bool operator==(const ThresholdParams& o) const;

  // Defaults (docs/model.md §7): U = the command of the residual's quantity; c, κ, the cut-offs,
  // the terrain gains, the CUSUM and the static levels are the development-set calibration
  // (core/monitor/calibrated_defaults.cc, results/calibration).
  // Heading: U = commanded heading, unwrap_angle on, demand_gain 0.25 (docs/model.md §7.2).
  static ThresholdParams HeadingDefaults();
  // Velocity: U = the guidance speed reference.
  static ThresholdParams VelocityDefaults();
  // Actuator families (docs/model.md §7a): U = the observer's value of the same quantity.
  static ThresholdParams WheelSpeedDefaults();
  static ThresholdParams MotorCurrentDefaults();
  static ThresholdParams EffortDefaults();
  // The paper's Fig. 5 wiring (U = R, κ = 1) with this toolkit's original constants:
  // c = 2° (≈10σ of the 0.2° heading noise) and c = 0.02 m/s (4σ of the 0.005 m/s speed noise).
  static ThresholdParams PaperFigureHeading();
  static ThresholdParams PaperFigureVelocity();
};

// The YAML keys of ThresholdParams (a `monitor.<family>_threshold` section; the unit of c is
// the residual's, set by the monitor's table for each family).
const FieldTable<ThresholdParams>& ThresholdFields();

// One step of the two-sided CUSUM recursion (header comment) without the restart:
// g⁺ ← max(0, g⁺ + z − ν), g⁻ ← max(0, g⁻ − z − ν); returns G = max(g⁺, g⁻).
inline double CusumUpdate(double z, double drift, double& up, double& down) {
  up = std::max(0.0, up + z - drift);
  down = std::max(0.0, down - z - drift);
  return std::max(up, down);
}

// Fixed level for comparison with the adaptive threshold: alarm when |R| > level.
struct StaticThreshold {
  double level = 0.0;  // residual unit, in kThresholdLevelRange
  bool Alarm(double residual) const;
  // Throws std::invalid_argument "<name> = <level> is invalid (allowed: ...)".
  void Validate(const std::string& name) const;
  bool operator==(const StaticThreshold& o) const { return level == o.level; }
};

// Discrete state of one block: the inputs held over the current interval and the CUSUM's
// statistics.
struct ThresholdHeld {
  double hpf_input = 0.0;  // U_k
  double lpf_input = 0.0;  // w_k = th_c,k + th_d,k + th_l,k
  double cusum_up = 0.0;   // g⁺_k (0 after an alarm)
  double cusum_down = 0.0; // g⁻_k
  bool primed = false;     // false before the first sample (no U_{k−1} to unwrap against)
};

struct ThresholdSample {
  double residual = 0.0;   // R_k
  double th_c = 0.0;       // c·T_k
  double th_d = 0.0;       // |HPF(U)| at t_k⁺
  double th_l = 0.0;       // κ H_k |R_k|
  double tolerance = 0.0;  // ΔR_tol,k (LPF output at t_k)
  bool alarm = false;      // |R_k| > ΔR_tol,k
  double normalised = 0.0; // z_k = R_k / (th_c,k + th_d,k)
  double cusum = 0.0;      // G_k = max(g⁺_k, g⁻_k), before the restart
  bool cusum_alarm = false;  // G_k > h
};

// One residual's threshold generator: immutable structure (filters, c, κ); the held inputs
// live in a ThresholdHeld owned by the caller. Continuous state layout (dim StateSize()):
//   [ HPF states (hpf.order) | LPF states (lpf.order) ].
class ThresholdBlock {
 public:
  ThresholdBlock() : ThresholdBlock(ThresholdParams{}) {}
  explicit ThresholdBlock(const ThresholdParams& p);  // validates (name "threshold")

  int StateSize() const { return hpf_.StateSize() + lpf_.StateSize(); }
  int HpfOffset() const { return 0; }
  int LpfOffset() const { return hpf_.StateSize(); }
  const ThresholdParams& params() const { return p_; }
  const LinearFilter& hpf() const { return hpf_; }
  const LinearFilter& lpf() const { return lpf_; }

  // ẋ_h = A_h x_h + B_h U_held, ẋ_l = A_l x_l + B_l w_held.  x, xdot: (dim StateSize()).
  void CalcDerivatives(const Eigen::Ref<const Eigen::VectorXd>& x, const ThresholdHeld& held,
                       Eigen::Ref<Eigen::VectorXd> xdot) const;
  // ∂ẋ/∂x = blockdiag(A_h, A_l) into J (StateSize() × StateSize()); constant.
  void CalcJacobian(Eigen::Ref<Eigen::MatrixXd> J) const;
  // Appends the structural nonzeros of ∂ẋ/∂x with their (constant) values, shifted by offset.
  void AppendJacobianTriplets(int offset, std::vector<Eigen::Triplet<double>>& out) const;

  // Steps 1–6 of the header comment, and the CUSUM. x: the block's state at t_k (dim
  // StateSize()). `command` is used only for ThresholdInput::kCommand. Updates `held`.
  ThresholdSample OnSample(const Eigen::Ref<const Eigen::VectorXd>& x, double residual,
                           double command, double health, const MapFeatures& terrain,
                           ThresholdHeld& held) const;
  // Initial state for the first sample's inputs (see header comment). x: (dim StateSize()).
  void CalcInitialState(double residual, double command, double health, const MapFeatures& terrain,
                        FilterInit init, Eigen::Ref<Eigen::VectorXd> x) const;

  static bool Alarm(double residual, double tolerance) { return std::abs(residual) > tolerance; }

 private:
  double HpfInput(double residual, double command, const ThresholdHeld& held) const;
  ThresholdParams p_;
  LinearFilter hpf_, lpf_;
};

}  // namespace roverhm
