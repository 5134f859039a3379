// How small a fault can the monitor see, on which mission, how soon? Reads a detectability
// study (studies/detectability/default.yaml), runs its Monte Carlo bisections on the worker
// pool into DIR/study.sqlite, and writes the map into DIR: summary.{md,csv,json} and one heat
// map per fault type (map_<fault>.png/.svg). Refusal and exit codes as `roverhm montecarlo`.
#include "studies/detectability/detectability_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "studies/detectability/detectability_report.h"
#include "studies/detectability/detectability_study.h"
#include "studies/io/atomic_file.h"
#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"
#include "studies/montecarlo/study_store.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

struct DetectabilityOptions {
  std::string study_path;
  std::string out_dir;
  long runs = 0;
  int threads = 0;
  bool quick = false, quiet = false, resume = false, force = false, report_only = false;
};

void Detectability(DetectabilityOptions o, const CLI::App& cmd) {
  if (o.resume && o.force)
    throw std::invalid_argument("--resume and --force contradict each other: --resume continues the "
                                "study stored in --out, --force discards it; give one");
  DetectabilitySpec spec = LoadDetectabilitySpec(o.study_path);
  ResizeDetectabilityStudy(spec, o.runs, o.quick);
  Provenance provenance{cmd.get_name(), {}};
  for (const StudyGroup& g : spec.nuisance.groups) provenance.AddPresets(g.config);
  provenance.Add("base", spec.nuisance.base_path);
  provenance.Add("study", o.study_path);
  provenance.AddFlags(cmd);
  if (o.out_dir.empty()) o.out_dir = "results/detectability/" + fs::path(o.study_path).stem().string();
  const int threads =
      o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string title = "roverhm detectability " + fs::path(spec.source).filename().string();

  const DirectoryLock lock("--out", o.out_dir);
  RemoveStaleTemporaries(o.out_dir);
  std::unique_ptr<ResultStore> store;
  if (o.report_only) {
    if (!fs::exists(StudyStorePath(o.out_dir)))
      throw std::invalid_argument("--report-only: no study in " + o.out_dir);
    store = std::make_unique<ResultStore>(StudyStorePath(o.out_dir));
    CheckStoreFingerprint(*store, spec.Fingerprint(), "--report-only");
  } else {
    store = OpenStudyStore({o.out_dir, o.resume, o.force}, spec.Fingerprint());
    store->SetMeta("source", spec.source);
    store->SetMeta("seed", std::to_string(spec.seed));
    store->SetMeta("kind", "detectability");
  }
  std::fprintf(stderr,
               "detectability: %s: %zu fault types x %zu settings (onset x mission x roughness) x %zu windows x 2 "
               "alarm families, %ld runs per evaluation, %d bisection steps, %d thread(s); %ld runs stored\n",
               spec.source.c_str(), spec.faults.size(), spec.settings.size(), spec.windows_s.size(), spec.runs,
               spec.bisection_steps, threads, store->Count());
  StudyExecutionOptions eo;
  eo.threads = threads;
  eo.progress = !o.quiet;
  if (o.report_only) eo.stop_after = 0;  // derive the answers from the stored runs only
  const DetectabilityResult result = RunDetectabilityStudy(spec, *store, eo);
  if (result.executed > 0)
    std::fprintf(stderr, "detectability: %ld runs in %.1f s on %d thread(s): %.1f runs/min\n", result.executed,
                 result.wall_s, threads, 60.0 * static_cast<double>(result.executed) / result.wall_s);
  WriteDetectabilityReport(spec, result, provenance, o.out_dir, title);
  if (!o.quiet)
    for (const std::string& line : DetectabilityAnswers(spec, result)) std::cout << line << "\n";
  std::cout << "detectability: map in " << o.out_dir << "/ (summary.md, summary.csv, summary.json, map_<fault>.png); "
            << "store " << StudyStorePath(o.out_dir) << "\n";
  if (result.stored_runs > 0 && result.failed_runs == result.stored_runs)
    throw WorkFailedError("detectability: every one of the " + std::to_string(result.stored_runs) +
                          " stored runs failed or was invalid; see the records in " + StudyStorePath(o.out_dir));
}

}  // namespace

void AddDetectabilityCommand(CLI::App& app) {
  auto o = std::make_shared<DetectabilityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detectability",
      "Minimum detectable fault map: per fault type and cell (onset x mission x terrain roughness), the "
      "smallest magnitude detected within each window in >= p* of the runs (motor failure: the detection "
      "probability), by log-spaced bisection with Monte Carlo runs per step, on the montecarlo worker pool "
      "and SQLite store (DIR/study.sqlite); then summary.{md,csv,json} and a heat map per fault type.");
  cmd->add_option("study", o->study_path, "Detectability study file (YAML; see studies/detectability/default.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--runs", o->runs, "Monte Carlo runs per evaluated magnitude (overrides the study file's runs)")
      ->check(CLI::Range(1L, 999L));
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 256));
  cmd->add_flag("--quick", o->quick, "CI size: at most quick_runs (study file, default 2) runs per evaluation and at most quick_bisection_steps (default 1) steps");
  cmd->add_flag("--quiet", o->quiet, "No progress bar and no answers on stdout");
  cmd->add_option("--out", o->out_dir, "Study directory (default results/detectability/<study name>)");
  cmd->add_flag("--resume", o->resume,
                "Continue the study stored in --out (same study definition): run only the missing runs");
  cmd->add_flag("--force", o->force,
                "Discard a study already stored in --out and start over, or write into a non-empty "
                "--out that holds no study (not with --resume)");
  cmd->add_flag("--report-only", o->report_only,
                "Only (re)write the map from the runs stored in --out (same study definition); runs not stored "
                "count as missing");
  cmd->callback([o, cmd]() { Detectability(*o, *cmd); });
}

}  // namespace roverhm
