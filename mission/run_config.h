// RunConfig: everything that defines one simulated mission with health monitoring — the
// single source of truth read from YAML (and overridden by command-line flags in studies/),
// written back in resolved form into every summary so any run can be replayed.
//
// YAML layout (every key optional; unknown keys are rejected with the list of valid ones):
//   seed: 1                 # noise seed (Monte Carlo: the study seed)
//   run_index: 0            # Monte Carlo run index (noise streams derive from seed+index)
//   mission:   {kind: straight|serpentine|waypoints, duration_s, stop_when_complete,
//               start: {x_m, y_m, heading_deg}, waypoints: [[x_m, y_m], ...]}
//   terrain:   {source: synthetic|<DTM path>, synthetic: {seed, size_x_m, size_y_m,
//               spacing_m, fbm_rms_m, crater_count, rock_count},
//               dtm: {band, crop_m: [x_min, x_max, y_min, y_max], no_data_fill: none|nearest|laplace}}
//   rover:     {preset: default|glasgow-motor, mass_kg, gravity_m_s2, wheel_radius_m,
//               peak_friction_coefficient, motor: {resistance_ohm, inductance_H,
//               torque_constant_Nm_per_A, back_emf_constant_Vs_per_rad, viscous_friction_Nms_per_rad}}
//   observer:  {mode: closed_loop|open_loop|none (no observer, no monitor), mismatch: {mass_scale, motor_resistance_scale,
//               motor_torque_scale, friction_scale}}     # observer model error, 1 = exact
//   sensors:   {sample_period_s, heading_noise_rad, yaw_rate_noise_rad_s,
//               forward_accel_noise_m_s2, position_noise_m, speed_noise_m_s,
//               wheel_speed_noise_rad_s, heading_bias_rad, yaw_rate_bias_rad_s,
//               forward_accel_bias_m_s2}
//   faults:    [{type: none|gyro-offset|gyro-drift|motor-failure|motor-degradation|friction,
//                onset_s, magnitude (SI) or magnitude_deg (gyro faults),
//                wheel: front-left|middle-left|rear-left|front-right|middle-right|rear-right}]
//   guidance:  {mode: direct|lookahead, acceptance_radius_m, lookahead_m, cruise_speed_m_s}
//   control:   {heading: {kp, ki, kd, derivative_filter_s}, speed: {kp, ki, kd,
//               derivative_filter_s}, speed_feedforward_V_per_m_s, heading_prefilter_wn_rad_s}
//   monitor:   see core/monitor/monitor_yaml.h
//   integrator: {method: cvode-bdf|dormand-prince|rk4, rtol, atol_scale,
//               linear_solver: dense|band|klu, jacobian: auto|analytic|dq, max_step_s,
//               max_steps, initial_step_s}
#pragma once

#include <string>
#include <vector>

#include "core/config/yaml_reader.h"
#include "core/faults/fault.h"
#include "core/monitor/health_monitor.h"
#include "core/plant/rover_parameters.h"
#include "core/sensors/sensor_model.h"
#include "core/sim/mission.h"
#include "core/sim/mission_system.h"
#include "core/sim/rover_agent.h"
#include "integrators/integrator.h"
#include "terrain/dtm_loader.h"
#include "terrain/synthetic_terrain.h"

namespace roverhm {

struct TerrainConfig {
  std::string source = "synthetic";  // "synthetic" or a DTM path (PDS3 .IMG, GeoTIFF)
  SyntheticTerrainOptions synthetic;
  DtmLoadOptions dtm;
};

// Multiplicative model error of the observer (1 = the observer's model equals the plant).
struct ObserverMismatch {
  double mass_scale = 1.0;
  double motor_resistance_scale = 1.0;
  double motor_torque_scale = 1.0;  // Kt and Ke together
  double friction_scale = 1.0;      // wheel viscous friction and rolling resistance
  void Validate() const;
  bool IsExact() const;
};

struct RunConfig {
  uint64_t seed = 1;
  uint64_t run_index = 0;
  MissionSpec mission = MakeMission(MissionKind::kStraight);
  bool stop_when_complete = true;
  TerrainConfig terrain;
  std::string rover_preset = "default";
  RoverParameters rover = DefaultRoverParameters();
  ObserverMode observer = ObserverMode::kClosedLoop;
  ObserverMismatch mismatch;
  SensorParams sensors;
  double sample_period_s = 0.02;
  std::vector<FaultSpec> faults;
  LosGuidanceParams guidance = DefaultGuidanceParams(DefaultRoverParameters());
  RoverControllerParams control = DefaultControllerParams(DefaultRoverParameters());
  HealthMonitorParams monitor;
  IntegratorOptions integrator = DefaultMissionIntegratorOptions();
  double atol_scale = 1e-5;  // per-component absolute tolerances = scale × natural size

  // The solver configuration chosen by measurement (see `roverhm bench`).
  static IntegratorOptions DefaultMissionIntegratorOptions();
  void Validate() const;
  // The fault with the earliest onset (type none ignored), or nullptr when fault-free.
  const FaultSpec* FirstFault() const;
  // Earliest onset among the faults, or a negative value when fault-free.
  double FirstFaultOnset() const;
};

// Reads a YAML file (or an already loaded map) into `config` on top of its current values.
void ReadRunConfig(YamlMap& root, RunConfig& config);
RunConfig LoadRunConfig(const std::string& path);
// Resolved configuration as YAML text (round-trips through ReadRunConfig).
std::string WriteRunConfig(const RunConfig& config);

// Applies a rover preset by name ("default", "glasgow-motor"); throws listing the valid names.
RoverParameters RoverPreset(const std::string& name);

}  // namespace roverhm
