#include "studies/montecarlo/montecarlo_command.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "studies/io/atomic_file.h"
#include "studies/io/cli_number.h"
#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"
#include "studies/montecarlo/result_store.h"
#include "studies/montecarlo/study_options.h"
#include "studies/montecarlo/study_report.h"
#include "studies/montecarlo/study_runner.h"
#include "studies/montecarlo/study_store.h"
#include "studies/run/run_outputs.h"

namespace roverhm {

namespace {

namespace fs = std::filesystem;

struct MonteCarloOptions {
  StudySelection study;
  std::string out_dir;
  bool resume = false, force = false, report_only = false;
  std::optional<uint64_t> config_of;
};

std::string StorePath(const std::string& dir) { return StudyStorePath(dir); }
std::string ShardPath(const std::string& dir, int rank) {
  return dir + "/study.rank-" + std::to_string(rank) + ".sqlite";
}

// A stored study must have been written by this study definition (study file, base config,
// --config overlay: the fingerprint), whatever reads it (`flag`: --resume, --report-only).
void CheckFingerprint(const ResultStore& store, const StudySpec& spec, const std::string& flag) {
  CheckStoreFingerprint(store, spec.Fingerprint(), flag);
}

// Rank 0, holding the directory lock: creates or reopens the store (study_store.h) and merges
// the shards a killed MPI run left. Returns the store.
std::unique_ptr<ResultStore> PrepareStore(const MonteCarloOptions& o, const StudySpec& spec) {
  auto store = OpenStudyStore({o.out_dir, o.resume, o.force}, spec.Fingerprint());
  store->SetMeta("source", spec.source);
  store->SetMeta("seed", std::to_string(spec.seed));
  store->SetMeta("roc_scales", nlohmann::json(spec.roc_scales).dump());
  for (const std::string& s : LeftoverShards(o.out_dir)) {
    const long n = store->MergeShard(s);
    std::fprintf(stderr, "montecarlo: merged %ld runs left in %s by an interrupted MPI study\n", n, s.c_str());
  }
  return store;
}

// Writes the report; then a study none of whose stored runs is ok did not do its work (exit 2).
void WriteReport(const ResultStore& store, const StudySpec& spec, const Provenance& provenance,
                 const std::string& dir, bool quiet) {
  const std::vector<RunRecord> runs = store.LoadAll();
  store.ExportCsv(dir + "/runs.csv");
  StudyReport report = MakeStudyReport(runs, spec.roc_scales, spec.targets);
  report.planned_runs = spec.TotalRuns();
  WriteStudyReport(report, provenance, dir, "roverhm montecarlo " + fs::path(spec.source).filename().string());
  if (!quiet) std::cout << report.ToMarkdown();
  if (report.Incomplete())
    std::fprintf(stderr, "montecarlo: the report is incomplete: %ld of %ld planned runs are stored (--resume runs the rest)\n",
                 report.total_runs, report.planned_runs);
  std::cout << "montecarlo: report in " << dir << "/ (summary.md, summary.csv, summary.json, runs.csv, "
            << "roc, health, delay plots); store " << StorePath(dir) << "\n";
  std::map<std::string, long> statuses;
  bool any_ok = false;
  for (const RunRecord& r : runs) {
    ++statuses[ToString(r.status)];
    any_ok = any_ok || r.ok();
  }
  if (runs.empty() || any_ok) return;
  std::string counts;
  for (const auto& [status, n] : statuses) counts += (counts.empty() ? "" : ", ") + status + " " + std::to_string(n);
  throw WorkFailedError("montecarlo: every one of the " + std::to_string(runs.size()) +
                        " stored runs failed or was invalid (" + counts + "); see " + dir +
                        "/runs.csv for each run's reason");
}

void MonteCarlo(MonteCarloOptions o, const CLI::App& cmd) {
  if (o.resume && o.force)
    throw std::invalid_argument("--resume and --force contradict each other: --resume continues the "
                                "study stored in --out, --force discards it; give one");
  const StudySpec spec = o.study.Load();
  const Provenance provenance = o.study.ProvenanceOf(spec, cmd);
  if (o.config_of) {
    std::cout << WriteRunConfig(MakeStudyRun(spec, *o.config_of).config);
    return;
  }
  if (o.out_dir.empty()) o.out_dir = "results/montecarlo/" + fs::path(o.study.study_path).stem().string();
  const int threads = o.study.Threads();
  const bool quiet = o.study.quiet;
  if (o.report_only) {
    if (!fs::exists(StorePath(o.out_dir))) throw std::invalid_argument("--report-only: no study in " + o.out_dir);
    const DirectoryLock lock("--out", o.out_dir);
    RemoveStaleTemporaries(o.out_dir);
    ResultStore store(StorePath(o.out_dir));
    CheckFingerprint(store, spec, "--report-only");
    WriteReport(store, spec, provenance, o.out_dir, quiet);
    return;
  }

  MpiWorld world;
  std::unique_ptr<DirectoryLock> lock;  // rank 0 writes the directory for the whole command
  std::unique_ptr<ResultStore> main_store;
  std::exception_ptr prepare_error;  // rethrown as is: its type carries the exit code
  if (world.rank() == 0) {
    try {
      lock = std::make_unique<DirectoryLock>("--out", o.out_dir);
      RemoveStaleTemporaries(o.out_dir);
      main_store = PrepareStore(o, spec);
    } catch (const std::exception&) {
      prepare_error = std::current_exception();
    }
  }
  if (!world.AllOk(prepare_error == nullptr)) {
    if (prepare_error) std::rethrow_exception(prepare_error);
    throw std::runtime_error("rank 0 could not prepare the result store");
  }
  if (!main_store) main_store = std::make_unique<ResultStore>(StorePath(o.out_dir));
  const std::set<uint64_t> stored = main_store->StoredIndices();
  const std::vector<uint64_t> mine = PendingRuns(spec, stored, world.rank(), world.size());
  if (world.rank() == 0)
    std::fprintf(stderr, "montecarlo: %s: %ld runs in %zu groups, %zu stored, %ld to run on %d rank(s) x %d thread(s)\n",
                 spec.source.c_str(), spec.TotalRuns(), spec.groups.size(), stored.size(),
                 spec.TotalRuns() - static_cast<long>(stored.size()), world.size(), threads);

  StudyExecutionOptions eo;
  eo.threads = threads;
  eo.progress = !quiet && world.rank() == 0;
  eo.label = world.size() > 1 ? "montecarlo rank 0" : "montecarlo";
  StudyExecution ex;
  std::exception_ptr error;  // whole: its class is the exit code
  try {
    if (world.size() > 1) {
      ResultStore shard(ShardPath(o.out_dir, world.rank()));
      ex = ExecuteRuns(spec, mine, shard, eo);
    } else {
      ex = ExecuteRuns(spec, mine, *main_store, eo);
    }
  } catch (...) {
    error = std::current_exception();
  }
  const bool all_ok = world.AllOk(error == nullptr);
  const double executed = world.SumAll(static_cast<double>(ex.executed));
  const double failed = world.SumAll(static_cast<double>(ex.failed));
  const double simulated = world.SumAll(ex.simulated_s);
  world.Barrier();
  if (world.rank() != 0) {
    if (error) std::rethrow_exception(error);
    return;
  }
  if (world.size() > 1)
    for (int r = 0; r < world.size(); ++r) main_store->MergeShard(ShardPath(o.out_dir, r));
  if (error) std::rethrow_exception(error);
  if (!all_ok) throw WorkFailedError("a rank failed (see its messages)");
  if (executed > 0) {
    const double wall = ex.wall_s;
    std::fprintf(stderr,
                 "montecarlo: %.0f runs (%.0f failed) in %.1f s: %.1f runs/min, %.0f simulated s per wall s\n",
                 executed, failed, wall, 60.0 * executed / wall, simulated / wall);
  }
  WriteReport(*main_store, spec, provenance, o.out_dir, quiet);
}

}  // namespace

void AddMonteCarloCommand(CLI::App& app) {
  auto o = std::make_shared<MonteCarloOptions>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo",
      "Monte Carlo robustness study: runs of a study file in parallel into an SQLite store "
      "(DIR/study.sqlite), then a report (detection and false-alarm rates with Wilson 95% "
      "intervals, delays, minimum health, ROC of adaptive vs static thresholds). Under "
      "`mpirun -np N` the runs are split across ranks.");
  AddStudySelectionOptions(cmd, o->study, "Study file (YAML; see README 'Monte Carlo studies')");
  cmd->add_option("--out", o->out_dir, "Study directory (default results/montecarlo/<study name>)");
  cmd->add_flag("--resume", o->resume,
                "Continue the study stored in --out (same study definition): run only the missing runs");
  cmd->add_flag("--force", o->force,
                "Discard a study already stored in --out and start over, or write into a non-empty "
                "--out that holds no study (not with --resume)");
  cmd->add_flag("--report-only", o->report_only,
                "Only (re)write the report from the runs stored in --out (same study definition)");
  AddUint64Option(cmd, "--config-of", o->config_of,
                  "Print the resolved run configuration of run INDEX (YAML for `roverhm run`) and exit");
  cmd->callback([o, cmd]() { MonteCarlo(*o, *cmd); });
}

}  // namespace roverhm
