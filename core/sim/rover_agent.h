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

// Controller gains tuned for the paper's 0.25 m/s on `p` (see rover_agent.cc for the tuning).
RoverControllerParams DefaultControllerParams(const RoverParameters& p);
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

  // f(x; inputs()) − f(x; inputs before the last OnSample) on this rover's segment of
  // jump_full (RoverModel::CalcInputJump); the other entries are left alone.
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
  AgentSample sample_;
  Waypoint start_;
  double start_heading_rad_;
  RoverOutputs outputs_;  // the plant's outputs at the last sample
};

}  // namespace roverhm
