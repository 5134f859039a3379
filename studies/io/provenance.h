// Provenance of an output: which roverhm wrote it (version and git commit) and from which
// configuration layers, in the order they were applied. Every summary.json carries it as
// `"provenance": Provenance::ToJson()`, every markdown report (summary.md) ends with
// Provenance::ToMarkdown() (accuracy_report.txt too), a YAML file a command writes for reuse
// (calibration.yaml, tuned.yaml, observer.yaml) has Provenance::ToLine() in its comment header,
// and the CSV-only outputs of `bench` get bench_provenance.json / tolerance_provenance.json beside
// them (accuracy: accuracy_provenance.json).
//
//   provenance.roverhm_version   the CMake project version (CMakeLists.txt `project(... VERSION)`)
//   provenance.git_commit        `git describe --always --dirty` of the source tree when the
//                                build was configured ("-dirty": uncommitted changes then); a
//                                source tree outside a git checkout builds with "unknown".
//                                Configure-time: re-run cmake after committing to refresh it.
//   provenance.command           the subcommand ("run", "montecarlo", ...)
//   provenance.config_layers     [{kind, source}], in the order applied, each layer changing
//                                only the keys it names:
//     preset        source = the top-level `preset:` the run configuration started from
//     rover.preset  source = the `rover.preset:` the rover section started from
//     file          a run-configuration file (CONFIG arguments, in the order given)
//     study         a study file (montecarlo, detectability, calibrate, tune)
//     base          the study file's `base:` run configuration (a path relative to the study)
//     overlay       the `--config` run configuration applied over every group
//     log           the telemetry log a command reads (monitor, identify)
//     built-in      a layer the command itself applies (reproduce: "observer.knowledge: oracle")
//     flags         the options given on the command line, in the order given ("--runs 3 --quick")
//   For a study the presets are those of its groups' resolved configurations (one entry per
//   distinct name); the presets are listed first because a file's `preset:` key resets the
//   sections it names before that file's other keys apply.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/io/cli_fwd.h"

namespace roverhm {

struct RunConfig;

struct ConfigLayer {
  std::string kind;    // header comment: preset | rover.preset | file | study | base | overlay | log
                       // | built-in | flags
  std::string source;  // the preset's name, the file's path, or the flags as given
  bool operator==(const ConfigLayer& o) const { return kind == o.kind && source == o.source; }
};

struct Provenance {
  std::string command;
  std::vector<ConfigLayer> config_layers;  // in the order applied

  // {"roverhm_version", "git_commit", "command", "config_layers": [{"kind", "source"}, ...]}
  nlohmann::json ToJson() const;
  // "## Provenance" section: version, commit, command and the numbered layers.
  std::string ToMarkdown() const;
  // One line for the comment header of a written YAML file: "roverhm 0.1.0, commit abc1234,
  // `roverhm tune`; layers: study studies/x.yaml; flags --quick".
  std::string ToLine() const;
  // Appends a layer; an empty source (no such file given, no flags) adds nothing.
  void Add(const std::string& kind, const std::string& source);
  // The preset and rover.preset layers of a resolved run configuration (once per distinct name).
  void AddPresets(const RunConfig& config);
  // The flags layer: every option given on `cmd`'s command line except its positionals, in the
  // order given, "--name value[,value...]" (a flag without a value: "--name").
  void AddFlags(const CLI::App& cmd);
};

// The CMake project version, "0.1.0".
const char* RoverhmVersion();
// `git describe --always --dirty` at configure time, or "unknown" (header comment).
const char* RoverhmGitCommit();

}  // namespace roverhm
