// HealthMonitor: vitals → P → H → adaptive thresholds on every residual → alarms (paper §III–V,
// docs/model.md §1, §6, §7, §7a). Pure model code: the lead system integrates its continuous
// states with the plant (CVODE) and calls OnSample at every sensor sample.
//
// Residual channels (core/monitor/residuals.h): the paper's R_ψ and R_V, and — unless
// actuator_residuals is off — the actuator-level ones (wheel speed and motor current per wheel,
// control effort per side), each with its own threshold block and static level.
// Continuous state (dim StateSize()), a named layout (also the CSV column names):
//   [ health filter (2) | threshold block of channel 0 (HPF | LPF) | channel 1 | … ]
// All three parts are linear in their states with held inputs, so ∂ẋ/∂x is a constant
// block-diagonal matrix and ∂ẋ/∂(plant state) = 0 (inputs only change at samples).
//
// Per sample k (t_k, states x(t_k) integrated over the previous interval):
//   signals   VitalSignalDifferentiator (a_x, ḋ_t, ψ̇, V̇_c)
//   vitals    V_i;   P = min(1, η ΣV_i);   H_raw,k = 1 − h(P_eff)
//   H_f,k     = health-filter output at t_k (C x_f: strictly proper, reflects H_raw up to k−1)
//   residuals R_ψ,k = wrap(ψ_m − ψ_obs), R_V,k = V_m − V_obs, actuator residuals (the caller)
//   terrain   S_k, Q_k: the observer's map under the rover (MonitorInputs::map, map_features.h)
//   thresholds ThresholdBlock::OnSample with H = H_f,k (see adaptive_threshold.h for the hold):
//             the adaptive tolerance and alarm, and the CUSUM's statistic and alarm
//   static    |R| > level
//   alarm     the detector's (monitor.detector): the adaptive threshold's (default), the static
//             level's or the CUSUM's — the alarm every verdict, isolation and report reads
//   hold      health filter input H_raw,k; threshold inputs U_k, w_k; over [t_k, t_{k+1}).
//
// Model and data (as RoverModel / RoverWorkspace, ThresholdBlock / ThresholdHeld): a
// HealthMonitor is immutable — parameters, filters, state layout — and can be shared by runs and
// threads; each run owns a HealthMonitorData with its discrete state (the vital signals'
// history, the inputs held over the current interval). Call sequence for the lead:
//   HealthMonitorData data;                                // or monitor.Reset(data)
//   monitor.CalcInitialState(in_0, x_mon);                 // before any integration
//   sample_0 = monitor.OnSample(data, 0, t_0, x_mon, in_0);
//   loop: integrate [t_k, t_{k+1}) with CalcDerivatives(data, ...) (held inputs constant),
//         sample_{k+1} = monitor.OnSample(data, k+1, t_{k+1}, x_mon(t_{k+1}), in_{k+1}).
// Step(data, k, ...) does the first two lines at k = 0 and then OnSample.
// Initial state (MonitorInitialState kSteadyState, default): every filter at rest for the first
// sample's inputs, so the first outputs equal their inputs (H_f,0 = H_raw,0, th_d,0 = 0,
// ΔR_tol,0 = c + κ H_raw,0 |R_0|) and no start-up transient looks like a fault; kZero starts all
// filters at 0 (H_f = 0 at start, which lowers th_l: alarm-prone start-up).
//
// CalcDerivatives and OnSample do not allocate.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/config/field_table.h"
#include "core/monitor/adaptive_threshold.h"
#include "core/monitor/health.h"
#include "core/monitor/linear_filter.h"
#include "core/monitor/residuals.h"
#include "core/monitor/vitals.h"

namespace roverhm {

// Which test raises a residual's alarm (`monitor.detector`, docs/model.md §7.9). Every test is
// computed at every sample; the detector's alarm is the one the alarm columns, the verdicts and
// the isolation read.
enum class Detector { kAdaptive, kStatic, kCusum };
const char* ToString(Detector d);  // "adaptive" | "static" | "cusum"
Detector ParseDetector(const std::string& s, const std::string& option);

// The built-in static level of a family: the committed calibration of the default rover on the
// development set (docs/model.md §9.1; defined in health_monitor.cc, beside nothing else that
// a recalibration changes, so that updating them recompiles one file).
StaticThreshold DefaultStaticThreshold(ResidualFamily f);

struct HealthMonitorParams {
  Detector detector = Detector::kAdaptive;
  MapFeatureParams terrain;
  VitalParams vitals;
  HealthParams health;
  ThresholdParams heading_threshold = ThresholdParams::HeadingDefaults();
  ThresholdParams velocity_threshold = ThresholdParams::VelocityDefaults();
  // Static comparison levels (paper gives none): DefaultStaticThreshold.
  StaticThreshold heading_static = DefaultStaticThreshold(ResidualFamily::kHeading);    // rad
  StaticThreshold velocity_static = DefaultStaticThreshold(ResidualFamily::kVelocity);  // m/s
  // Actuator-level residuals (docs/model.md §7a); false: the paper's two residuals only.
  bool actuator_residuals = true;
  ThresholdParams wheel_speed_threshold = ThresholdParams::WheelSpeedDefaults();
  ThresholdParams motor_current_threshold = ThresholdParams::MotorCurrentDefaults();
  ThresholdParams effort_threshold = ThresholdParams::EffortDefaults();
  StaticThreshold wheel_speed_static = DefaultStaticThreshold(ResidualFamily::kWheelSpeed);      // rad/s
  StaticThreshold motor_current_static = DefaultStaticThreshold(ResidualFamily::kMotorCurrent);  // A
  StaticThreshold effort_static = DefaultStaticThreshold(ResidualFamily::kEffort);               // V
  FilterInit initial_state = FilterInit::kSteadyState;
  // The ranges of HealthMonitorFields(); throws std::invalid_argument naming the key
  // ("monitor.vitals.sigma_accel = ...").
  void Validate() const;
  bool operator==(const HealthMonitorParams& o) const;
  // The threshold parameters and static level of a residual family.
  const ThresholdParams& Threshold(ResidualFamily f) const;
  ThresholdParams& Threshold(ResidualFamily f);
  const StaticThreshold& Static(ResidualFamily f) const;
  StaticThreshold& Static(ResidualFamily f);
  // Channels the monitor runs: kResidualChannelCount, or kPaperChannelCount without actuators.
  int ChannelsUsed() const { return actuator_residuals ? kResidualChannelCount : kPaperChannelCount; }

};

// The YAML keys of HealthMonitorParams (the `monitor:` section of a run configuration):
// actuator_residuals, vitals.*, health.*, <family>_threshold.* (c in the family's unit),
// static_thresholds.<family>_<unit>, initial_state.
const FieldTable<HealthMonitorParams>& HealthMonitorFields();
// The key of a family's threshold section ("heading_threshold") and of its static level under
// static_thresholds ("heading_rad", "velocity_m_s", ...).
std::string ThresholdKey(ResidualFamily f);
std::string StaticLevelKey(ResidualFamily f);

// "default": the struct's defaults. "paper": the paper's literal monitor — heading and velocity
// thresholds with the HPF fed the residual (Fig. 5) and κ = 1 (PaperFigureHeading/Velocity), no
// actuator residuals, the raw vitals (VitalParams::Paper()); the monitor part of the run
// configuration's `preset: paper`. Throws std::invalid_argument for another name.
HealthMonitorParams MonitorPreset(const std::string& name);

// Measured and derived signals at one sample.
struct MonitorInputs {
  double forward_accel_m_s2 = 0.0;     // measured a_x (gravity-compensated)
  double x_m = 0.0, y_m = 0.0;         // position used by guidance (NED)
  double target_x_m = 0.0, target_y_m = 0.0;  // active waypoint; distance d = |p − w|
  int target_index = 0;                // index of the active waypoint
  double heading_rad = 0.0;            // measured ψ_m
  double yaw_rate_rad_s = 0.0;         // measured yaw rate (gyro)
  double v_left_V = 0.0, v_right_V = 0.0;  // commanded (saturated, held) voltages
  double heading_residual_rad = 0.0;   // R_ψ = WrapAngle(ψ_m − ψ_obs)
  double velocity_residual_m_s = 0.0;  // R_V = V_m − V_obs
  // High-pass inputs for ThresholdInput::kCommand (unused otherwise), e.g. the heading and
  // speed references of the rover's guidance.
  double heading_command_rad = 0.0;
  double velocity_command_m_s = 0.0;
  // The observer's own raw sample at this instant (its ideal measurements, guidance target and
  // commanded voltages): the fault-free expectation of every vital input.
  VitalRawSample observer;
  // Actuator-level residuals R = real − observer and the observer's value of the same quantity
  // (the HPF command U), for channels kPaperChannelCount… in channel order (residuals.h).
  static constexpr int kActuatorChannels = kResidualChannelCount - kPaperChannelCount;
  std::array<double, kActuatorChannels> actuator_residual{};
  std::array<double, kActuatorChannels> actuator_expected{};
  // The observer's map under the rover (CalcMapFeatures at the observer's position; zero when
  // nobody computed them: a terrain-blind threshold).
  MapFeatures map;

  double DistanceToTarget() const;
  // Residual and HPF command of channel c (0 ≤ c < kResidualChannelCount).
  double Residual(int c) const;
  double Command(int c) const;
};

struct ResidualSample {
  ThresholdSample adaptive;        // R, th_c, th_d, th_l, ΔR_tol, adaptive alarm, CUSUM
  double static_threshold = 0.0;
  bool static_alarm = false;
  bool alarm = false;              // the detector's alarm (adaptive, static or CUSUM)
};

struct MonitorSample {
  long k = 0;
  double t_s = 0.0;
  double distance_to_target_m = 0.0;
  VitalInputs signals;
  VitalValues vitals;
  double probability = 0.0;        // P
  double health_raw = 1.0;         // H_raw
  double health_filtered = 1.0;    // H_f (used by the thresholds)
  ResidualSample heading;
  ResidualSample velocity;
  std::array<ResidualSample, MonitorInputs::kActuatorChannels> actuator;  // zero when off
  const ResidualSample& channel(int c) const;
  ResidualSample& channel(int c);
};

struct MonitorStateLayout {
  int health_offset = 0, health_size = 2;
  // Threshold block of channel c (size 0 for a channel the monitor does not run).
  std::array<int, kResidualChannelCount> channel_offset{}, channel_size{};
  int size = 0;
};

// Per-run data of a HealthMonitor: the discrete state one run carries from sample to sample.
// One per run in flight (value type; copy it to checkpoint a run); a default-constructed data
// starts a run.
struct HealthMonitorData {
  VitalSignalHistory signals;  // history of the vital-signal differentiator
  double health_input = 1.0;   // H_raw,k, held over [t_k, t_{k+1})
  std::array<ThresholdHeld, kResidualChannelCount> channel;  // each channel's held U_k, w_k
};

// The monitor model: immutable after construction, shareable between runs and threads.
class HealthMonitor {
 public:
  HealthMonitor() : HealthMonitor(HealthMonitorParams{}) {}
  explicit HealthMonitor(const HealthMonitorParams& p);  // validates

  int StateSize() const { return layout_.size; }
  const MonitorStateLayout& layout() const { return layout_; }
  // "health_filter.x1", "heading_threshold.hpf.x1", "wheel_speed_threshold.front-left.hpf.x1",
  // ... (dim StateSize()).
  std::vector<std::string> StateNames() const;
  const HealthMonitorParams& params() const { return p_; }

  // Forgets a run's discrete state (differentiator history, held inputs).
  void Reset(HealthMonitorData& data) const { data = HealthMonitorData{}; }
  // Initial continuous state for the first sample's inputs. x0: (dim StateSize()).
  void CalcInitialState(const MonitorInputs& first, Eigen::Ref<Eigen::VectorXd> x0) const;
  // Discrete update at sample k, time t (strictly increasing within a run): reads and updates
  // `data`. x: (dim StateSize()) at t.
  MonitorSample OnSample(HealthMonitorData& data, long k, double t,
                         const Eigen::Ref<const Eigen::VectorXd>& x, const MonitorInputs& in) const;
  // OnSample for a driver that owns the state: at k == 0 it first starts a run (Reset(data), and
  // x set to CalcInitialState of these inputs). The lead systems and the replay use it.
  MonitorSample Step(HealthMonitorData& data, long k, double t, Eigen::Ref<Eigen::VectorXd> x,
                     const MonitorInputs& in) const;

  // ẋ = f(x; inputs held in `data`).  x, xdot: (dim StateSize()).  Time-invariant.
  void CalcDerivatives(const HealthMonitorData& data, const Eigen::Ref<const Eigen::VectorXd>& x,
                       Eigen::Ref<Eigen::VectorXd> xdot) const;
  // Constant ∂ẋ/∂x into J (StateSize() × StateSize()); it does not depend on the data.
  void CalcJacobian(Eigen::Ref<Eigen::MatrixXd> J) const;
  // Structural nonzeros with their constant values, rows/cols shifted by `offset` (the
  // monitor's position in the lead system's state).
  void AppendJacobianTriplets(int offset, std::vector<Eigen::Triplet<double>>& out) const;

 private:
  static VitalRawSample RawOf(const MonitorInputs& in);
  const ThresholdBlock& Block(int c) const { return blocks_[static_cast<int>(ChannelAt(c).family)]; }
  HealthMonitorParams p_;
  LinearFilter health_filter_;
  std::array<ThresholdBlock, kResidualFamilyCount> blocks_;  // one per family (shared by channels)
  VitalSignalDifferentiator differentiator_;
  MonitorStateLayout layout_;
};

}  // namespace roverhm
