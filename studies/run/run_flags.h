// Command-line flags shared by `simulate` and `run`; each overrides one RunConfig key after
// the YAML file (if any) is read. Unset flags leave the config untouched.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "mission/run_config.h"

namespace roverhm {

struct RunFlags {
  std::string config_path;
  std::optional<std::string> scenario, fault, fault_wheel, terrain, observer, linear_solver;
  std::optional<double> fault_onset_s, fault_magnitude, duration_s, rtol;
  std::optional<long> seed;
  std::string out_dir = "out/run";
  bool force = false;
  bool quiet = false;

  void Register(CLI::App* cmd);
  // config file (if given) + flags → resolved configuration.
  RunConfig Resolve() const;
};

}  // namespace roverhm
