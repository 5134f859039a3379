// Command-line flags shared by `simulate` and `run`.
//
// Precedence (each layer changes only the keys it names): defaults < CONFIG files in the
// order given < flags. The --fault-* flags act on the first fault of the configuration
// (faults[0]): --fault TYPE sets its type (a new fault with onset 5 s, wheel front-left if
// there is none; a changed type brings that type's default magnitude), --fault-onset,
// --fault-magnitude and --fault-wheel set one field each, --fault none removes every fault.
// Contradictory combinations are refused (--fault-magnitude or --fault-onset with --fault
// none or with a fault-free config, --fault-magnitude with motor-failure, --fault-wheel with a
// gyro fault).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mission/run_config.h"
#include "studies/io/cli_fwd.h"
#include "studies/io/provenance.h"

namespace roverhm {

struct RunFlags {
  std::vector<std::string> config_paths;  // applied in order
  std::optional<std::string> scenario, fault, fault_wheel, terrain, observer, linear_solver, seed;
  std::optional<double> fault_onset_s, fault_magnitude, duration_s, rtol;
  std::string out_dir = "out/run";
  bool force = false;
  bool quiet = false;

  // Adds the flags, and --list-keys (prints docs/config_keys.md and exits).
  void Register(CLI::App* cmd);
  // config files (in order) + flags → resolved, validated configuration. Throws ConfigError
  // (file:line:col) or std::invalid_argument naming the flag.
  RunConfig Resolve() const;
  // The provenance of outputs made from `resolved` (= Resolve()): its presets, the config files
  // in order, and the flags given on the command line of the subcommand Register() was given.
  Provenance ProvenanceOf(const RunConfig& resolved) const;

 private:
  const CLI::App* cmd_ = nullptr;  // set by Register
};

}  // namespace roverhm
