// Replay of the health monitor on stored per-sample traces, without CVODE.
//
// Every continuous state of the monitor (health filter, each threshold block's HPF and LPF) is
// linear time-invariant with inputs held between samples (health_monitor.h, adaptive_threshold.h):
//   ẋ(t) = A x(t) + b_k   on [t_k, t_{k+1}),   b_k = ẋ(x = 0; inputs held at sample k),
// A = ∂ẋ/∂x constant (CalcJacobian), b_k the model's own CalcDerivatives at x = 0 (= B u_k). Its
// exact solution over one period T is the zero-order-hold step
//   x_{k+1} = Φ x_k + Γ b_k,   Φ = e^{AT},   Γ = ∫₀ᵀ e^{Aσ} dσ,
//   from exp([A I; 0 0]·T) = [Φ Γ; 0 I]
// (Van Loan's block exponential, evaluated with Eigen's Padé scaling-and-squaring exponential).
// At each sample the replay calls the models' own OnSample (HealthMonitor::OnSample,
// ThresholdBlock::OnSample) and CalcInitialState, so no monitor formula is repeated here: a replay
// is the CVODE-coupled run with the integration replaced by its exact solution, and agrees with it
// to the integrator's tolerance (with each other to rounding).
//
// Three replays, from the most to the least complete:
//   MonitorReplay    the whole monitor: per-sample MonitorInputs (raw measurements, residuals) →
//                    MonitorSample, including the vital signal differentiator.
//   HealthReplay     from the vital input signals (VitalInputs, the differentiator's smoothed
//                    output as logged per sample): V_i → P → H_raw → health filter → H_f,k. Used to
//                    recompute the health with recalibrated σ, k, x0 (the signals do not depend on
//                    them).
//   ThresholdReplay  one residual's adaptive threshold from R_k, U_k (ThresholdInput::kCommand),
//                    H_f,k and the map features S_k, Q_k: ΔR_tol,k, the alarm and the CUSUM. The thresholds never feed back into the plant,
//                    the observer or the health, so candidate thresholds can be scored on stored
//                    traces (tuning, ROC curves).
//
// Scaled thresholds (ROC curves, tuning). With the threshold scaled by s > 0 a sample alarms when
//   |R_k| > s·ΔR_tol,k        (s·ΔR_tol is the threshold of c·s, κ·s and the HPF input U·s)
// and only while the monitor is active (active_k ≠ 0). For a run with fault onset t_f (NaN when
// fault-free: every sample counts as "before onset"):
//   FindFirstAlarms    first alarm time with t_k < t_f, and first with t_k ≥ t_f, at scale s;
//                      the detection delay is after_onset_s − t_f (detection_metrics.h). Also
//                      the crossing time interpolated between that alarm sample k and the sample
//                      before it, linearly in the exceedance e = |R| − s·ΔR_tol
//                      (e_{k−1} ≤ 0 < e_k):
//                        t̃ = max(t_f, t_{k−1} + (t_k − t_{k−1})·e_{k−1}/(e_{k−1} − e_k)),
//                      or t̃ = t_k when sample k−1 is inactive or absent. Unlike t_k it moves
//                      continuously with the threshold (for tuning; within one sample of t_k).
//   CalcCriticalScale  s* = max{ |R_k|/ΔR_tol,k : t_k < t_f, active_k }  (0 if no such sample,
//                      +∞ if a sample alarms at every scale: ΔR_tol,k < 0, or ΔR_tol,k = 0 < |R_k|;
//                      a 2nd-order LPF may undershoot below 0): the run alarms before onset at
//                      scale s exactly when s < s*. A false-alarm rate over runs as a function of
//                      s is therefore the fraction of runs with s* > s.
//
// Sample period. ThresholdReplay and HealthReplay take a fixed T (traces are sampled at
// t_k = t_0 + k·T). MonitorReplay takes the sample times and recomputes Φ, Γ only when
// T = t_k − t_{k−1} differs from the cached period by more than kPeriodRelativeTolerance·T
// (t_0 + k·T rounds differently from sample to sample; a relative change of 1e-9 in T moves
// x_{k+1} by ~1e-9·|ẋ|T, far below the monitor's resolution).
//
// Allocation: Step, CalcSeries (when its outputs have the capacity), FindFirstAlarms and
// CalcCriticalScale do not allocate; constructors and MonitorReplay's period changes do.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/monitor/adaptive_threshold.h"
#include "core/monitor/health.h"
#include "core/monitor/health_monitor.h"
#include "core/monitor/vitals.h"
#include "core/system/zero_order_hold.h"

namespace roverhm {

constexpr double kPeriodRelativeTolerance = 1e-9;

// The whole monitor on a sequence of samples. Usage:
//   MonitorReplay replay(params);
//   for (k ...) samples.push_back(replay.Step(t[k], inputs[k]));
// The first Step after construction or Reset() starts a run (HealthMonitor::Step at k = 0: a
// fresh HealthMonitorData and CalcInitialState from that sample's inputs); later Steps advance
// the state by the ZOH of the elapsed period and apply HealthMonitor::OnSample.
class MonitorReplay {
 public:
  explicit MonitorReplay(const HealthMonitorParams& params);  // validates

  void Reset();
  // Sample at t_s, strictly after the previous one (throws std::invalid_argument otherwise).
  MonitorSample Step(double t_s, const MonitorInputs& in);

  const HealthMonitor& monitor() const { return monitor_; }
  // Monitor state x(t_k) at the last sample (dim monitor().StateSize()), layout as HealthMonitor.
  const Eigen::VectorXd& state() const { return x_; }
  // The run's discrete state after the last sample.
  const HealthMonitorData& data() const { return data_; }
  long sample_count() const { return k_; }

 private:
  HealthMonitor monitor_;
  HealthMonitorData data_;
  Eigen::MatrixXd A_;
  ZeroOrderHold zoh_;
  double zoh_period_s_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd x_, b_, x_next_, zero_;
  long k_ = 0;
  double t_prev_s_ = 0.0;
};

// Whole-run convenience: the samples of MonitorReplay over (t_s[k], inputs[k]).
std::vector<MonitorSample> ReplayMonitor(const HealthMonitorParams& params,
                                         const std::vector<double>& t_s,
                                         const std::vector<MonitorInputs>& inputs);

// Per-run state of a HealthReplay (caller-owned: one per run in flight).
struct HealthReplayState {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, LinearFilter::kMaxOrder, 1> x;  // health filter
  double held_health_raw = 1.0;                                               // H_raw,k
  bool started = false;
};

struct HealthReplaySample {
  VitalValues vitals;
  HealthValue health;            // P, H_raw
  double health_filtered = 1.0;  // H_f,k (used by the thresholds)
};

// Vitals and health from logged vital input signals, at a fixed period. Per sample k:
//   V = CalcVitals(signals_k);  P, H_raw = CalcHealth(V);  H_f,k = C x_f(t_k)  (health filter
//   output, strictly proper);  hold H_raw,k;  x_f(t_{k+1}) by the ZOH.
// First sample: FilterInit::kSteadyState puts the filter at rest for H_raw,0 (H_f,0 = H_raw,0),
// kZero at 0 — as HealthMonitor::CalcInitialState with MonitorInitialState of the same name.
class HealthReplay {
 public:
  HealthReplay(const VitalParams& vitals, const HealthParams& health, double period_s,
               FilterInit init = FilterInit::kSteadyState);  // validates

  void Reset(HealthReplayState& state) const { state.started = false; }
  HealthReplaySample Step(const VitalInputs& signals, HealthReplayState& state) const;

  double period_s() const { return period_s_; }

 private:
  VitalParams vitals_;
  HealthParams health_;
  LinearFilter filter_;
  double period_s_;
  FilterInit init_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, LinearFilter::kMaxOrder,
                LinearFilter::kMaxOrder>
      phi_, gamma_;
};

// Per-run state of a ThresholdReplay (caller-owned).
struct ThresholdReplayState {
  static constexpr int kMaxSize = 2 * LinearFilter::kMaxOrder;
  // [HPF | LPF] at the next sample in the first block.StateSize() entries, zero-padded (a fixed
  // size keeps the ZOH product small, unrolled and free of dynamic-size bookkeeping).
  Eigen::Matrix<double, kMaxSize, 1> x = Eigen::Matrix<double, kMaxSize, 1>::Zero();
  ThresholdHeld held;
  bool started = false;
};

// One channel of a run as ThresholdReplay reads it (every vector of the residual's length n,
// except those that may be empty: `command` for ThresholdInput::kResidual, and `slope`,
// `roughness_m` for a run without map features, read as S = Q = 0).
struct ChannelSeries {
  const std::vector<double>& residual;     // R_k
  const std::vector<double>& command;      // U_k (kCommand)
  const std::vector<double>& health;       // H_f,k
  const std::vector<double>& slope;        // S_k
  const std::vector<double>& roughness_m;  // Q_k
};

// One residual's adaptive threshold and CUSUM at a fixed period. Per sample k:
// ThresholdBlock::OnSample at x(t_k) (first sample: ThresholdBlock::CalcInitialState from its
// inputs with `init`), then the ZOH step to t_{k+1} with the inputs it held.
class ThresholdReplay {
 public:
  ThresholdReplay(const ThresholdParams& params, double period_s,
                  FilterInit init = FilterInit::kSteadyState);  // validates

  void Reset(ThresholdReplayState& state) const { state.started = false; }
  // `command` is used only for ThresholdInput::kCommand.
  ThresholdSample Step(double residual, double command, double health, const MapFeatures& map,
                       ThresholdReplayState& state) const;
  // A whole run: tolerance[k] = ΔR_tol,k; unless null, cusum[k] = G_k of the CUSUM run
  // WITHOUT its restart (CusumUpdate on the z_k of every sample) and scale[k] = th_c,k + th_d,k,
  // the CUSUM's normaliser. Up to the first k with G_k > h the statistic is the monitor's for
  // every h, so a run alarms (first) at the first k with cusum[k] > h — what scoring, which reads
  // first alarms only, needs for any h. Throws std::invalid_argument on a length mismatch. The
  // outputs are resized.
  void CalcSeries(const ChannelSeries& in, std::vector<double>& tolerance,
                  std::vector<double>* cusum = nullptr, std::vector<double>* scale = nullptr) const;

  const ThresholdBlock& block() const { return block_; }
  double period_s() const { return period_s_; }

 private:
  ThresholdBlock block_;
  double period_s_;
  FilterInit init_;
  using Matrix =
      Eigen::Matrix<double, ThresholdReplayState::kMaxSize, ThresholdReplayState::kMaxSize>;
  Matrix phi_ = Matrix::Zero(), gamma_ = Matrix::Zero();  // zero-padded to kMaxSize
};

struct FirstAlarms {
  double before_onset_s = std::numeric_limits<double>::quiet_NaN();  // first alarm t_k < t_f
  double after_onset_s = std::numeric_limits<double>::quiet_NaN();   // first alarm t_k ≥ t_f
  double after_onset_interpolated_s = std::numeric_limits<double>::quiet_NaN();  // t̃
};

// Alarms |R_k| > scale·tolerance_k at active samples (header comment). t_s, residual, tolerance
// of equal length; `active` of that length or empty (= always active); onset_s NaN when
// fault-free; scale finite > 0. Throws std::invalid_argument on a length mismatch or bad scale.
FirstAlarms FindFirstAlarms(const std::vector<double>& t_s, const std::vector<double>& residual,
                            const std::vector<double>& tolerance,
                            const std::vector<std::uint8_t>& active, double onset_s,
                            double scale = 1.0);
// s* of the header comment, with the same arguments.
double CalcCriticalScale(const std::vector<double>& t_s, const std::vector<double>& residual,
                         const std::vector<double>& tolerance,
                         const std::vector<std::uint8_t>& active, double onset_s);

}  // namespace roverhm
