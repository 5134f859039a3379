#include "studies/run/run_flags.h"

#include "core/guidance/angles.h"

namespace roverhm {

void RunFlags::Register(CLI::App* cmd) {
  cmd->add_option("config", config_path, "YAML configuration (see mission/run_config.h)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenario", scenario, "Mission: straight|serpentine")
      ->check(CLI::IsMember({"straight", "serpentine"}));
  cmd->add_option("--fault", fault, "Fault injected into the rover: " + FaultTypeList());
  cmd->add_option("--fault-onset", fault_onset_s, "Fault onset time in seconds (default 5)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fault-magnitude", fault_magnitude,
                  "Fault size: degrees for gyro-offset (default 10), deg/s for gyro-drift "
                  "(default 0.5), fraction of torque lost for motor-degradation (default 0.5), "
                  "fractional friction increase for friction (default 1 = doubled)");
  cmd->add_option("--fault-wheel", fault_wheel,
                  "Wheel of a wheel fault: front-left|middle-left|rear-left|front-right|"
                  "middle-right|rear-right (default front-left)");
  cmd->add_option("--seed", seed, "Sensor-noise seed")->check(CLI::NonNegativeNumber);
  cmd->add_option("--terrain", terrain, "synthetic (embedded default) or a DTM path (PDS3 .IMG, GeoTIFF)");
  cmd->add_option("--duration", duration_s, "Simulated time limit in seconds")->check(CLI::PositiveNumber);
  cmd->add_option("--observer", observer, "Observer mode: closed_loop|open_loop|none")
      ->check(CLI::IsMember({"closed_loop", "open_loop", "none"}));
  cmd->add_option("--rtol", rtol, "CVODE relative tolerance")->check(CLI::PositiveNumber);
  cmd->add_option("--linear-solver", linear_solver, "CVODE linear solver: dense|band|klu|block-dense")
      ->check(CLI::IsMember({"dense", "band", "klu", "block-dense"}));
  cmd->add_option("--out", out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--force", force, "Overwrite a non-empty output directory");
  cmd->add_flag("--quiet", quiet, "No progress output");
}

RunConfig RunFlags::Resolve() const {
  RunConfig c;
  if (!config_path.empty()) c = LoadRunConfig(config_path);
  // A built-in scenario replaces the mission (start, waypoints, default duration).
  if (scenario) c.mission = MakeMission(ParseMissionKind(*scenario, "--scenario"));
  if (fault) {
    FaultSpec f;
    f.type = ParseFaultType(*fault, "--fault");
    f.onset_s = fault_onset_s.value_or(5.0);
    switch (f.type) {
      case FaultType::kGyroOffset: f.magnitude = DegToRad(fault_magnitude.value_or(10.0)); break;
      case FaultType::kGyroDrift: f.magnitude = DegToRad(fault_magnitude.value_or(0.5)); break;
      case FaultType::kMotorDegradation: f.magnitude = fault_magnitude.value_or(0.5); break;
      case FaultType::kFriction: f.magnitude = fault_magnitude.value_or(1.0); break;
      default: f.magnitude = fault_magnitude.value_or(0.0); break;
    }
    if (fault_wheel) f.wheel = Index(ParseWheel(*fault_wheel));
    f.Validate();
    c.faults.clear();
    if (f.type != FaultType::kNone) c.faults.push_back(f);
  } else if (fault_onset_s || fault_magnitude || fault_wheel) {
    if (c.faults.empty())
      throw std::invalid_argument("--fault-onset/--fault-magnitude/--fault-wheel need --fault "
                                  "(or a fault in the config file)");
    FaultSpec& f = c.faults.front();
    if (fault_onset_s) f.onset_s = *fault_onset_s;
    if (fault_magnitude)
      f.magnitude = IsSensorFault(f.type) ? DegToRad(*fault_magnitude) : *fault_magnitude;
    if (fault_wheel) f.wheel = Index(ParseWheel(*fault_wheel));
    f.Validate();
  }
  if (seed) c.seed = static_cast<uint64_t>(*seed);
  if (terrain) c.terrain.source = *terrain;
  if (duration_s) c.mission.duration_s = *duration_s;
  if (observer) c.observer = ParseObserverMode(*observer, "--observer");
  if (rtol) c.integrator.rtol = *rtol;
  if (linear_solver) c.integrator.linear_solver = ParseLinearSolverKind(*linear_solver, "--linear-solver");
  c.Validate();
  return c;
}

}  // namespace roverhm
