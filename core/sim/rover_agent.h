// RoverAgent: one rover block of a coupled mission — plant (RoverModel on a 24-state segment
// of the mission state), sensors, sensor and actuator faults, LOS guidance and heading/speed
// control with zero-order-hold motor voltages.
//
// The same class plays the paper's two roles (Fig. 1):
//   * the faulty "real system": noisy sensors, faults injected at their onsets;
//   * the fault-free observer: ideal sensors of itself, no faults, and either its own GNC on
//     the same mission (closed loop) or the real rover's voltages (open loop, see
//     MissionSystem).
// Sample-time sequence (t_k): truth from the plant state → measurement (+ sensor faults) →
// navigation estimate (core/navigation; raw = the samples themselves) → guidance on the
// measured position → control on the estimated heading, yaw rate and speed → new held
// voltages (saturated at the supply).
// The plant's scratch (RoverWorkspace: the suspension solver's warm start and the evaluation
// counters) is the caller's, passed to every plant evaluation: the lead system keeps one per
// rover and passes the same one at the samples and between them.
#pragma once

#include <memory>
#include <vector>

#include "core/control/rover_controller.h"
#include "core/faults/fault.h"
#include "core/guidance/los_guidance.h"
#include "core/navigation/navigation_estimator.h"
#include "core/plant/rover_model.h"
#include "core/sensors/sensor_model.h"
#include "core/sim/mission.h"

namespace roverhm {

struct RoverAgentConfig {
  double sample_period_s = 0.02;  // T_s of sensors and control (docs/model.md §1.4), > 0
  SensorParams sensors;
  NavigationParams navigation;
  LosGuidanceParams guidance;
  RoverControllerParams control;
  std::vector<FaultSpec> faults;
  uint64_t seed = 1;       // noise seed (study seed)
  uint64_t run_index = 0;  // Monte Carlo run index
  void Validate() const;
};

// Actuator authority of the two loops (docs/model.md "Derived quantities"), the gains' scale:
//   speed    b_v = n eta_0 Kt / (R r m_eff),      m_eff  = m + n J / r^2            (m/s^2 per V)
//   heading  b_psi = n eta_0 Kt T / (2 R r Iz_eff), Iz_eff = Iz + n J (T/2)^2 / r^2 (rad/s^2 per V)
// with n wheels, R, Kt, J, eta_0 of MotorParameters, r the wheel radius and T the track: the
// acceleration one volt of (common or differential) command gives a stalled rover, from
// F = n eta_0 Kt V / (R r) at zero back-EMF.
double SpeedLoopAuthority_m_s2_per_V(const RoverParameters& p);
double HeadingLoopAuthority_rad_s2_per_V(const RoverParameters& p);

// Controller for `p`, with gains tuned at the rover `tuned_for` (see rover_agent.cc for the
// tuning) and scaled to `p` so the loops keep their closed-loop poles to first order:
//   speed gains   = tuned x b_v(tuned_for) / b_v(p),   heading gains = tuned x b_psi(tuned_for) / b_psi(p);
//   V_ff = Ke / r (the back-EMF of the reference speed);  PID limits and saturation = +-V_supply.
// At p == tuned_for the scales are exactly 1, so the tuned gains are returned unchanged.
RoverControllerParams DefaultControllerParams(const RoverParameters& p,
                                              const RoverParameters& tuned_for = DefaultRoverParameters());
// Guidance with acceptance radius = half the rover length (paper §II-B).
LosGuidanceParams DefaultGuidanceParams(const RoverParameters& p);

struct AgentSample {
  TrueSignals truth;
  Measurement measurement;
  NavigationEstimate navigation;  // what the controllers read
  GuidanceOutput guidance;
  ControlOutput control;
  bool contacts_valid = true;
};

class RoverAgent {
 public:
  // `offset`: where this rover's 24 states start in the mission state vector.
  RoverAgent(std::shared_ptr<const RoverModel> model, const MissionSpec& mission,
             const RoverAgentConfig& config, int offset);

  int offset() const { return offset_; }
  const RoverModel& model() const { return *model_; }
  const std::shared_ptr<const RoverModel>& shared_model() const { return model_; }
  const RoverAgentConfig& config() const { return config_; }
  const RoverInputs& inputs() const { return inputs_; }
  const PlantFaultState& plant_faults() const { return plant_faults_; }
  const AgentSample& last_sample() const { return sample_; }
  // The plant's outputs (normal loads, slips, torques) at the last sample.
  const RoverOutputs& last_outputs() const { return outputs_; }
  // The soil the plant is evaluated on (the model's NominalSoil() until SetSoil): from the next
  // evaluation on, held until changed. The observer's online soil estimate sets it at each
  // sample, after OnSample (ObserverMonitorBlock); the real rover keeps its own. SetSoil records
  // the change f(x; inputs(), soil) − f(x; inputs(), previous soil) at x_full for
  // CalcHeldInputJump (until the next OnSample).
  const SoilContact& soil() const { return soil_; }
  void SetSoil(const SoilContact& soil, const Eigen::Ref<const Eigen::VectorXd>& x_full, RoverWorkspace& ws);

  // Writes the resting start state into x_full's segment.
  void InitialiseState(Eigen::Ref<Eigen::VectorXd> x_full, RoverWorkspace& ws) const;

  void CalcDerivatives(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                       Eigen::Ref<Eigen::VectorXd> xdot_full, RoverWorkspace& ws) const;
  void CalcJacobian(const Eigen::Ref<const Eigen::VectorXd>& x_full,
                    Eigen::Ref<Eigen::MatrixXd> J_full, RoverWorkspace& ws) const;

  // Sample k: sensors, guidance, control. With `forced` (open-loop observer), the held
  // voltages are copied from it instead of computed.
  // follow_target_index ≥ 0: the guidance follows that active waypoint (another rover's)
  // instead of collecting on its own position; < 0: it collects on its own.
  const AgentSample& OnSample(long k, double t, const Eigen::Ref<const Eigen::VectorXd>& x_full,
                              RoverWorkspace& ws, const RoverInputs* forced = nullptr,
                              int follow_target_index = -1);

  // f(x; inputs(), soil()) − f(x; inputs and soil before the last OnSample) on this rover's
  // segment of jump_full: the voltages' (RoverModel::CalcInputJump) plus the soil's recorded by
  // SetSoil; the other entries are left alone.
  void CalcHeldInputJump(Eigen::Ref<Eigen::VectorXd> jump_full) const;

  // Fault `index` of config().faults starts at t: update the plant fault state (wheel faults)
  // and apply the discrete onset (locked wheel stops).
  void OnFaultOnset(int index, Eigen::Ref<Eigen::VectorXd> x_full);

  // Truth at the current state (no noise), with the plant's outputs into `out`.
  TrueSignals CalcTruth(const Eigen::Ref<const Eigen::VectorXd>& x_full, RoverWorkspace& ws,
                        RoverOutputs* out) const;

 private:
  std::shared_ptr<const RoverModel> model_;
  RoverAgentConfig config_;
  int offset_;
  SensorModel sensors_;
  NavigationEstimator navigation_;
  LosGuidance guidance_;
  RoverController controller_;
  RoverInputs inputs_;
  RoverInputs previous_inputs_;  // held before the last OnSample
  PlantFaultState plant_faults_;
  SoilContact soil_;
  Eigen::Matrix<double, RoverState::kSize, 1> soil_jump_ = Eigen::Matrix<double, RoverState::kSize, 1>::Zero();
  AgentSample sample_;
  Waypoint start_;
  double start_heading_rad_;
  RoverOutputs outputs_;  // the plant's outputs at the last sample
};

}  // namespace roverhm
