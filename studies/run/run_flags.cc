#include "studies/run/run_flags.h"

#include <iostream>

#include <CLI/CLI.hpp>

#include "core/config/number_text.h"
#include "core/guidance/angles.h"

namespace roverhm {

namespace {

// CLI11's number validators call an empty value "out of range"; say what it is.
const CLI::Validator kNonEmpty(
    [](std::string& s) { return s.empty() ? std::string("empty value (expected a number)") : std::string(); },
    "", "NonEmpty");

const CLI::Validator kSeed(
    [](std::string& s) {
      if (s.empty()) return std::string("empty value (expected " + Uint64RangeText() + ")");
      return ParseUint64(s) ? std::string() : "'" + s + "' is not " + Uint64RangeText();
    },
    "UINT64", "Seed");

// --fault TYPE without --fault-magnitude: the size of the fault the paper's test cases use.
double DefaultMagnitude(FaultType type) {
  switch (type) {
    case FaultType::kGyroOffset: return DegToRad(10.0);
    case FaultType::kGyroDrift: return DegToRad(0.5);
    case FaultType::kMotorDegradation: return 0.5;
    case FaultType::kFriction: return 1.0;
    default: return 0.0;
  }
}

std::string Flag(const std::string& name, const std::optional<double>& v) {
  return name + " " + RoundTripText(*v);
}

}  // namespace

void RunFlags::Register(CLI::App* cmd) {
  cmd_ = cmd;
  cmd->add_option("config", config_paths,
                  "YAML configuration files, applied in order: each changes only the keys it names "
                  "(key list: --list-keys)")
      ->check(CLI::ExistingFile);
  cmd->add_flag_callback(
      "--list-keys",
      [] {
        std::cout << RunConfigKeysMarkdown();
        throw CLI::Success();
      },
      "Print every configuration key (type, unit, range, default) as Markdown and exit");
  cmd->add_option("--scenario", scenario, "Mission: straight|serpentine (replaces the config's mission)")
      ->check(CLI::IsMember({"straight", "serpentine"}));
  cmd->add_option("--fault", fault,
                  "Type of the first fault (faults[0]): " + FaultTypeList() + "; none removes every fault");
  cmd->add_option("--fault-onset", fault_onset_s, "Onset of faults[0] in seconds (new fault: 5)")
      ->check(kNonEmpty)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--fault-magnitude", fault_magnitude,
                  "Size of faults[0]: degrees for gyro-offset (default 10), deg/s for gyro-drift "
                  "(default 0.5), fraction of torque lost for motor-degradation (default 0.5), "
                  "fractional friction increase for friction (default 1 = doubled); not for "
                  "motor-failure")
      ->check(kNonEmpty);
  cmd->add_option("--fault-wheel", fault_wheel,
                  "Wheel of a wheel fault (faults[0]): front-left|middle-left|rear-left|front-right|"
                  "middle-right|rear-right (new fault: front-left)");
  cmd->add_option("--seed", seed, "Sensor-noise seed, 0 .. 2^64-1")->check(kSeed);
  cmd->add_option("--terrain", terrain, "synthetic (embedded default) or a DTM path (PDS3 .IMG, GeoTIFF)");
  cmd->add_option("--duration", duration_s, "Simulated time limit in seconds")
      ->check(kNonEmpty)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--observer", observer, "Observer mode: closed_loop|open_loop|none")
      ->check(CLI::IsMember({"closed_loop", "open_loop", "none"}));
  cmd->add_option("--rtol", rtol, "CVODE relative tolerance")->check(kNonEmpty)->check(CLI::PositiveNumber);
  cmd->add_option("--linear-solver", linear_solver, "CVODE linear solver: dense|klu")
      ->check(CLI::IsMember({"dense", "klu"}));
  cmd->add_option("--out", out_dir, "Output directory")->capture_default_str();
  cmd->add_flag("--force", force, "Overwrite a non-empty output directory");
  cmd->add_flag("--quiet", quiet, "No progress output");
}

Provenance RunFlags::ProvenanceOf(const RunConfig& resolved) const {
  Provenance p;
  p.command = cmd_ ? cmd_->get_name() : "";
  p.AddPresets(resolved);
  for (const std::string& path : config_paths) p.Add("file", path);
  if (cmd_) p.AddFlags(*cmd_);
  return p;
}

RunConfig RunFlags::Resolve() const {
  RunConfig c;
  for (const std::string& path : config_paths) {
    YamlMap root = YamlMap::LoadFile(path);
    ReadRunConfig(root, c, /*complete=*/false);  // later files and the flags complete it
  }
  // A built-in scenario replaces the mission (start, waypoints, default duration).
  if (scenario) c.mission = MakeMission(ParseMissionKind(*scenario, "--scenario"));

  const std::optional<FaultType> type =
      fault ? std::optional<FaultType>(ParseFaultType(*fault, "--fault")) : std::nullopt;
  const bool has_fault = !c.faults.empty() && c.faults.front().type != FaultType::kNone;
  if (type == FaultType::kNone || (!type && !has_fault)) {
    const std::string why = type ? "with --fault none" : "without a fault (give --fault TYPE or a fault in the config)";
    if (fault_magnitude) throw std::invalid_argument(Flag("--fault-magnitude", fault_magnitude) + ": " + why);
    if (fault_onset_s) throw std::invalid_argument(Flag("--fault-onset", fault_onset_s) + ": " + why);
    if (fault_wheel) throw std::invalid_argument("--fault-wheel " + *fault_wheel + ": " + why);
    if (type) c.faults.clear();
  } else {
    if (c.faults.empty()) c.faults.push_back(FaultSpec{});
    FaultSpec& f = c.faults.front();
    if (type && *type != f.type) {
      f.type = *type;
      f.magnitude = DefaultMagnitude(f.type);
    }
    if (fault_magnitude && f.type == FaultType::kMotorFailure)
      throw std::invalid_argument(Flag("--fault-magnitude", fault_magnitude) +
                                  ": motor-failure has no magnitude (the motor gives no torque)");
    if (fault_wheel && IsSensorFault(f.type))
      throw std::invalid_argument("--fault-wheel " + *fault_wheel + ": " + ToString(f.type) +
                                  " is a sensor fault and has no wheel");
    if (fault_onset_s) f.onset_s = *fault_onset_s;
    if (fault_magnitude) f.magnitude = IsSensorFault(f.type) ? DegToRad(*fault_magnitude) : *fault_magnitude;
    if (fault_wheel) f.wheel = ParseWheel(*fault_wheel);
    if (const auto p = f.Check("faults[0]")) {
      std::string flag;
      if (p->field == "onset_s" && fault_onset_s) flag = Flag("--fault-onset", fault_onset_s) + ": ";
      if (p->field == "magnitude" && fault_magnitude) flag = Flag("--fault-magnitude", fault_magnitude) + ": ";
      throw std::invalid_argument(flag + p->message);
    }
  }
  if (seed) {
    const std::optional<uint64_t> v = ParseUint64(*seed);
    if (!v) throw std::invalid_argument("--seed: '" + *seed + "' is not " + Uint64RangeText());
    c.seed = *v;
  }
  if (terrain) c.terrain.source = *terrain;
  if (duration_s) c.mission.duration_s = *duration_s;
  if (observer) c.observer = ParseObserverMode(*observer, "--observer");
  if (rtol) c.integrator.rtol = *rtol;
  if (linear_solver) c.integrator.linear_solver = ParseLinearSolverKind(*linear_solver, "--linear-solver");
  c.Validate();
  return c;
}

}  // namespace roverhm
