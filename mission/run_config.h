// RunConfig: everything that defines one simulated mission with health monitoring — the
// single source of truth read from YAML (and overridden by command-line flags in studies/),
// written back in resolved form into every summary so any run can be replayed.
//
// YAML layout: sections mission, terrain, rover, observer, sensors, faults, guidance, control,
// monitor, integrator; every key optional, unknown keys rejected with the list of valid ones,
// errors name file:line:col and the key. The complete key list (type, unit, range, default,
// meaning) is docs/config_keys.md, printed by `roverhm run --list-keys` from the one field table
// in run_config.cc that also drives ReadRunConfig and WriteRunConfig.
//
// Layers: a file read with ReadRunConfig changes only the keys it names, on top of the
// configuration it is given (defaults, an earlier file, a study's base). Two keys reset their
// section first: mission.kind (a different kind brings its own start, waypoints and duration;
// kind waypoints then needs a waypoints list) and rover.preset (rover, guidance and control
// defaults). `faults:` replaces the whole fault list.
#pragma once

#include <string>
#include <vector>

#include "core/config/yaml_reader.h"
#include "core/faults/fault.h"
#include "core/monitor/health_monitor.h"
#include "core/navigation/navigation_estimator.h"
#include "core/plant/rover_parameters.h"
#include "core/sensors/sensor_model.h"
#include "core/sim/mission.h"
#include "core/sim/mission_system.h"
#include "core/sim/rover_agent.h"
#include "integrators/hybrid_driver.h"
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

// Largest number of samples (mission.duration_s / sensors.sample_period_s) of one run: the
// time series keeps a row per sample (1e6 rows ≈ 5.5 h at the default 50 Hz).
constexpr double kMaxSampleCount = 1e6;

struct RunConfig {
  uint64_t seed = 1;
  uint64_t run_index = 0;
  MissionSpec mission = MakeMission(MissionKind::kStraight);
  bool stop_when_complete = true;
  TerrainConfig terrain;
  std::string rover_preset = "default";
  RoverParameters rover = DefaultRoverParameters();
  ObserverMode observer = ObserverMode::kClosedLoop;
  // The closed-loop observer also takes a waypoint as collected when the real rover reports it
  // collected (MissionSystemOptions::observer_follows_waypoints).
  bool observer_follows_waypoints = true;
  ObserverMismatch mismatch;
  SensorParams sensors;
  double sample_period_s = 0.02;
  std::vector<FaultSpec> faults;
  NavigationParams navigation;
  LosGuidanceParams guidance = DefaultGuidanceParams(DefaultRoverParameters());
  RoverControllerParams control = DefaultControllerParams(DefaultRoverParameters());
  HealthMonitorParams monitor;
  IntegratorOptions integrator = DefaultMissionIntegratorOptions();
  double atol_scale = 1e-5;  // per-component absolute tolerances = scale × natural size
  // When the driver restarts the integrator at a sample (integrators/hybrid_driver.h).
  RestartOptions restart;

  // The solver configuration chosen by measurement (see `roverhm bench`).
  static IntegratorOptions DefaultMissionIntegratorOptions();
  // Every key on its own (ranges, fault fields); throws std::invalid_argument naming the key.
  void ValidateFields() const;
  // ValidateFields() and the conditions between keys of a complete configuration: every fault
  // onset before mission.duration_s ("faults[0].onset_s = 70 is at or after the end of the
  // mission ..."), at most kMaxSampleCount samples.
  void Validate() const;
  // The fault with the earliest onset (type none ignored), or nullptr when fault-free.
  const FaultSpec* FirstFault() const;
  // Earliest onset among the faults, or a negative value when fault-free.
  double FirstFaultOnset() const;
};

// Reads a YAML file (or an already loaded map) into `config` on top of its current values,
// then validates (`complete`: Validate(); a layer that later layers or sampled values complete:
// ValidateFields()). Throws ConfigError with file:line:col of the offending key.
void ReadRunConfig(YamlMap& root, RunConfig& config, bool complete = true);
RunConfig LoadRunConfig(const std::string& path);
// Resolved configuration as YAML text (round-trips through ReadRunConfig).
std::string WriteRunConfig(const RunConfig& config);

// One documented key of the run configuration (a row of docs/config_keys.md).
struct RunConfigKey {
  std::string path;           // dotted YAML path; "faults[].onset_s" for the items of a list
  std::string type;           // number, integer, true|false, text, "a|b|c", a list shape
  std::string unit;           // SI unit, empty if dimensionless
  std::string range;          // allowed values as checked by the reader
  std::string default_value;  // as written by WriteRunConfig for RunConfig{}
  std::string doc;
};
// Every key, in file order, including monitor.* (core/monitor/monitor_yaml.h) and faults[].*.
std::vector<RunConfigKey> RunConfigKeys();
// RunConfigKeys() as the Markdown document docs/config_keys.md.
std::string RunConfigKeysMarkdown();

// Applies a rover preset by name ("default", "glasgow-motor"); throws listing the valid names.
RoverParameters RoverPreset(const std::string& name);

}  // namespace roverhm
