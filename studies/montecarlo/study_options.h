// The command-line options every ensemble command shares (montecarlo, calibrate, tune): which
// study, which config overlay, how many runs, on how many threads — parsed and applied in one
// place so the three commands mean the same by them.
#pragma once

#include <string>

#include "studies/io/cli_fwd.h"
#include "studies/io/provenance.h"
#include "studies/montecarlo/study_spec.h"

namespace roverhm {

struct StudySelection {
  std::string study_path;   // positional STUDY.yaml
  std::string config_path;  // --config: run-config YAML over every group
  long runs = 0;            // --runs: per group (0 = the study file's)
  int threads = 0;          // --threads (0 = all cores)
  bool quick = false;       // --quick: at most quick_runs per group
  bool quiet = false;       // --quiet

  // Study file, with --config and --runs/--quick applied.
  StudySpec Load() const;
  // --threads, or the number of cores.
  int Threads() const;
  // The provenance of outputs of `spec` (= Load()) made by `cmd`: the groups' presets, the study
  // file, its base, the --config overlay and the flags given (studies/io/provenance.h).
  Provenance ProvenanceOf(const StudySpec& spec, const CLI::App& cmd) const;
};

// Adds `study` (help text `study_help`), --config, --runs, --threads, --quick and --quiet.
void AddStudySelectionOptions(CLI::App* cmd, StudySelection& s, const std::string& study_help);

}  // namespace roverhm
