#include "studies/montecarlo/study_options.h"

#include <algorithm>
#include <thread>

#include <CLI/CLI.hpp>

namespace roverhm {

StudySpec StudySelection::Load() const {
  StudySpec spec = LoadStudySpec(study_path);
  if (!config_path.empty()) ApplyConfigFile(spec, config_path);
  ResizeStudy(spec, runs, quick);
  return spec;
}

int StudySelection::Threads() const {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

Provenance StudySelection::ProvenanceOf(const StudySpec& spec, const CLI::App& cmd) const {
  Provenance p;
  p.command = cmd.get_name();
  for (const StudyGroup& g : spec.groups) p.AddPresets(g.config);
  // defaults < base < the study's config and groups < --config overlay (study_spec.h)
  p.Add("base", spec.base_path);
  p.Add("study", study_path);
  p.Add("overlay", config_path);
  p.AddFlags(cmd);
  return p;
}

void AddStudySelectionOptions(CLI::App* cmd, StudySelection& s, const std::string& study_help) {
  cmd->add_option("study", s.study_path, study_help)->required()->check(CLI::ExistingFile);
  cmd->add_option("--config", s.config_path,
                  "Run-config YAML applied over every group's config, before the vary samples (e.g. a "
                  "calibration.yaml or tuned.yaml); fault-free groups stay fault-free")
      ->check(CLI::ExistingFile);
  cmd->add_option("--runs", s.runs, "Runs per group (overrides the study file)")->check(CLI::Range(1L, 1000000L));
  cmd->add_option("--threads", s.threads, "Worker threads per process (default: all cores)")->check(CLI::Range(1, 256));
  cmd->add_flag("--quick", s.quick, "CI size: at most quick_runs (study file, default 3) runs per group");
  cmd->add_flag("--quiet", s.quiet, "No progress bar and no report table on stdout");
}

}  // namespace roverhm
