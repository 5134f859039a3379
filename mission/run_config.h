// RunConfig: everything that defines one simulated mission with health monitoring — the
// single source of truth read from YAML (and overridden by command-line flags in studies/),
// written back in resolved form into every summary so any run can be replayed.
//
// YAML layout: the top-level keys preset, seed, run_index and the sections mission, terrain,
// rover, observer, sensors, faults, navigation, guidance, control, monitor, scoring, integrator;
// every key optional, unknown keys rejected with the list of valid ones, errors name
// file:line:col and the key. The complete key list (type, unit, range, default, meaning) is
// docs/config_keys.md, printed by `roverhm run --list-keys` from the one field table that also
// drives ReadRunConfig, WriteRunConfig, the range checks of ValidateFields and the Monte Carlo
// vary keys (studies/montecarlo/study_spec.h). The table is assembled here from the tables the
// sections' structs declare next to themselves (core/config/field_table.h; the monitor's in
// core/monitor, HealthMonitorFields), plus the fields of structs that live in mission/ and
// integrators/.
//
// Layers: a file read with ReadRunConfig changes only the keys it names, on top of the
// configuration it is given (defaults, an earlier file, a study's base). Four keys reset part
// of the configuration first: preset (the monitor and navigation sections,
// observer.follow_waypoints and observer.knowledge: `preset: paper` is the paper's wiring),
// mission.kind (a different kind brings its own start, waypoints and duration; kind waypoints
// then needs a waypoints list), rover.preset (rover, guidance and control defaults, and
// observer.soil.peak_friction_coefficient) and observer.knowledge
// (observer.{map,soil,start}.source). `faults:` replaces the whole fault list. Old spellings of moved keys (monitor.detection.* → scoring.detection.*, ...) are read
// with a warning naming the new key; they are listed at the end of docs/config_keys.md.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "core/config/config_key.h"
#include "core/config/field_table.h"
#include "core/config/yaml_reader.h"
#include "core/estimation/soil_estimator.h"
#include "core/faults/fault.h"
#include "core/monitor/detection_metrics.h"
#include "core/monitor/fault_isolation.h"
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

// How runs are scored (not part of the monitor: the same monitored run can be scored with other
// windows): detection metrics (core/monitor/detection_metrics.h) and fault isolation
// (core/monitor/fault_isolation.h).
struct ScoringParams {
  DetectionParams detection;
  IsolationParams isolation;
  void Validate() const;  // names "scoring.detection.<field>", "scoring.isolation.<field>"
  bool operator==(const ScoringParams& o) const {
    return detection == o.detection && isolation == o.isolation;
  }
};

// What the observer knows of the world it drives in (docs/model.md, "What the onboard model
// knows"). Each item is either what a rover's onboard model has (the default, `realistic`) or
// the truth of the run (`oracle`: the paper's idealised observer, and ablations):
//   map    the onboard map of the true terrain (terrain/onboard_map.h: footprint means at
//          map_spacing_m posts, as an orbital DTM) | the true terrain itself;
//   soil   the nominal peak friction coefficient soil_peak_friction_coefficient (default the
//          rover preset's) | the run's rover.peak_friction_coefficient. Rolling resistance is
//          the rover's C_rr either way (no key or study varies it; observer.mismatch
//          friction_scale is its error);
//   start  at rest where the real rover's navigation puts it at t_0 (sample 0's measured
//          position and estimated heading) | the true start pose.
// Apart from the three items (not set by `observer.knowledge`): whether the observer learns its
// soil as it drives (soil_estimate: an online estimate of mu_max and C_rr from the real rover's
// measurements, core/estimation/soil_estimator.h, started at the soil above) | keeps it fixed
// (the default: docs/model.md 2.12).
// observer.mismatch applies on top in both cases.
struct ObserverKnowledge {
  bool onboard_map = true;
  double map_spacing_m = 1.0;  // requested post spacing of the onboard map, > 0
  bool nominal_soil = true;
  double soil_peak_friction_coefficient = DefaultRoverParameters().traction.peak_friction_coefficient;
  bool soil_estimate = false;
  SoilEstimatorParams soil_estimator;
  bool start_from_navigation = true;
  // Every item realistic (true) or every item the truth (false): `observer.knowledge`.
  void SetAll(bool realistic);
  bool IsOracle() const { return !onboard_map && !nominal_soil && !start_from_navigation; }
  void Validate() const;  // throws naming observer.<key>
};

// Largest number of samples (mission.duration_s / sensors.sample_period_s) of one run: the
// time series keeps a row per sample (1e6 rows ≈ 5.5 h at the default 50 Hz).
constexpr double kMaxSampleCount = 1e6;

struct RunConfig {
  std::string preset = "default";  // the wiring these values started from (RunConfigPreset)
  uint64_t seed = 1;
  uint64_t run_index = 0;
  MissionSpec mission = MakeMission(MissionKind::kStraight);
  bool stop_when_complete = true;
  TerrainConfig terrain;
  std::string rover_preset = "default";
  RoverParameters rover = DefaultRoverParameters();
  // The derived keys (docs/model.md "Derived quantities": rover.body.inertia_*, the
  // wheel-referred motor constants, the control gains, feed-forward and voltage limit,
  // guidance.acceptance_radius_m) a layer has set: DeriveRunConfig leaves them as set and
  // recomputes the others. rover.preset clears it.
  std::set<std::string> explicit_derived_keys;
  ObserverMode observer = ObserverMode::kClosedLoop;
  // The closed-loop observer also takes a waypoint as collected when the real rover reports it
  // collected (MissionSystemOptions::observer_follows_waypoints).
  bool observer_follows_waypoints = true;
  ObserverMismatch mismatch;
  ObserverKnowledge observer_knowledge;
  SensorParams sensors;
  double sample_period_s = 0.02;
  std::vector<FaultSpec> faults;
  NavigationParams navigation;
  LosGuidanceParams guidance = DefaultGuidanceParams(DefaultRoverParameters());
  RoverControllerParams control = DefaultControllerParams(DefaultRoverParameters());
  HealthMonitorParams monitor;
  ScoringParams scoring;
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

// Recomputes every derived quantity of `config` from its rover's physical parameters (the
// inertia m k^2, the wheel and pivot layout, N kt, N ke, N^2 J_rotor + J_output, then the
// controller of DefaultControllerParams tuned at the rover preset's rover and the acceptance
// radius), except the derived keys in explicit_derived_keys. ReadRunConfig and the Monte Carlo
// sampler call it after setting keys; code that changes config.rover calls it too. Throws
// std::invalid_argument naming the key when the geometry describes no mechanism.
void DeriveRunConfig(RunConfig& config);
// Reads a YAML file (or an already loaded map) into `config` on top of its current values,
// then validates (`complete`: Validate(); a layer that later layers or sampled values complete:
// ValidateFields()). Throws ConfigError with file:line:col of the offending key.
void ReadRunConfig(YamlMap& root, RunConfig& config, bool complete = true);
RunConfig LoadRunConfig(const std::string& path);
// Resolved configuration as YAML text (round-trips through ReadRunConfig).
std::string WriteRunConfig(const RunConfig& config);

// The field table of RunConfig (every key, in the order ReadRunConfig reads them).
const FieldTable<RunConfig>& RunConfigFields();
// Every documented key, in file order, including monitor.*, scoring.* and faults[].*.
std::vector<ConfigKey> RunConfigKeys();
// The old spellings still read (with a warning).
std::vector<RenamedKey> RunConfigRenamedKeys();
// RunConfigKeys() and RunConfigRenamedKeys() as the Markdown document docs/config_keys.md.
std::string RunConfigKeysMarkdown();
// The `monitor:` section of `p` alone, as a run-configuration overlay (calibrate and tune write
// it; it round-trips through ReadRunConfig).
std::string WriteMonitorConfig(const HealthMonitorParams& p);

// Applies the top-level preset by name to `c`: "default" (the defaults) or "paper" (the paper's
// wiring: MonitorPreset("paper"), controllers on the raw samples, an observer that collects its
// own waypoints). It resets the monitor and navigation sections and observer.follow_waypoints,
// nothing else (scoring, observer mode and mismatch stay). Throws std::invalid_argument listing
// the valid names.
void ApplyRunConfigPreset(const std::string& name, RunConfig& c);

// Applies a rover preset by name ("default", "glasgow-motor"); throws listing the valid names.
RoverParameters RoverPreset(const std::string& name);

}  // namespace roverhm
