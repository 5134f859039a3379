#include "studies/bench/bench_command.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "calibration/threshold_scoring.h"
#include "mission/run_config.h"
#include "studies/bench/mission_bench.h"
#include "studies/bench/tolerance_study.h"
#include "studies/montecarlo/result_store.h"
#include "studies/montecarlo/study_runner.h"
#include "studies/io/atomic_file.h"
#include "studies/io/finite_output.h"
#include "studies/io/provenance.h"

namespace roverhm {

namespace {

struct BenchOptions {
  double duration_s = 60.0;
  int repeat = 3;
  std::string out_dir = "results/bench";
  bool quick = false;
  // --tolerance: the tolerance study alone (studies/bench/tolerance_study.h).
  bool tolerance = false;
  bool duration_given = false;  // --duration on the command line (else the study's 25 s, quick 20 s)
  long runs = 17;               // per (mission, fault) group
  int threads = 2;
  std::vector<double> rtols;    // empty: the study's candidates (quick: 1e-3, 1e-4)
  std::vector<std::string> restarts;  // empty: the study's (every-sample, on-jump)
};

void RunBench(const BenchOptions& bo_in, const Provenance& provenance) {
  BenchOptions bo = bo_in;
  if (bo.quick) {
    bo.duration_s = std::min(bo.duration_s, 5.0);
    bo.repeat = 1;
  }
  if (!(bo.duration_s > 0)) throw std::invalid_argument("--duration must be > 0");
  if (bo.repeat < 1) throw std::invalid_argument("--repeat must be >= 1");
  std::filesystem::create_directories(bo.out_dir);

  // 1. The rover missions: plant alone and the coupled monitor system.
  const RunConfig run_defaults;
  std::printf("roverhm bench: rover missions (straight, %.0f s limit, default tolerances rtol %.0e, "
              "atol scale %.0e, restart %s; pos err = max distance to an rtol 1e-8 reference run "
              "restarting at every sample), best of %d\n",
              bo.duration_s, run_defaults.integrator.rtol, run_defaults.atol_scale,
              ToString(run_defaults.restart.policy), bo.repeat);
  const auto mission_rows = RunMissionBench(bo.duration_s, bo.repeat);
  std::printf("%s", MissionBenchTable(mission_rows).c_str());
  const RunConfig defaults;
  const double Ts_us = 1e6 * defaults.sample_period_s;
  std::printf("per-sample budgets at T_s = %.0f ms: plant 2000x real time = %.1f us, coupled 1000x = %.1f us; "
              "'floor' = ideal sensors at rtol 1e-3 and atol scale 1e-3\n",
              Ts_us / 1e3, Ts_us / 2000, Ts_us / 1000);
  WriteFileAtomically(bo.out_dir + "/bench_missions.csv", MissionBenchCsv(mission_rows));
  std::printf("wrote %s/bench_missions.csv\n", bo.out_dir.c_str());

  // 2. Monte Carlo throughput: the same fault-free straight missions (rover + observer +
  // monitor, the full --duration, no early stop) on 1 and 2 worker threads, each run committed
  // to an SQLite store as in `roverhm montecarlo`.
  const long mc_runs = bo.quick ? 4 : 16;
  const std::string study_text = "seed: 1\nconfig:\n  mission: {kind: straight, duration_s: " +
                                 std::to_string(bo.duration_s) + ", stop_when_complete: false}\n"
                                 "groups:\n  - {name: nominal, runs: " + std::to_string(mc_runs) + "}\n";
  const StudySpec spec = ParseStudySpec(study_text, "bench", ".");
  std::printf("\nMonte Carlo throughput (%ld straight missions of %.0f s, rover + observer + monitor):\n",
              mc_runs, bo.duration_s);
  std::string mc_csv = "threads,runs,wall_s,runs_per_min,simulated_s_per_wall_s,parallel_efficiency\n";
  double wall_1 = 0;
  for (int threads : {1, 2}) {
    const std::string db = bo.out_dir + "/bench_mc_" + std::to_string(threads) + ".sqlite";
    for (const char* suf : {"", "-wal", "-shm"}) std::filesystem::remove(db + suf);
    StudyExecution ex;
    {
      ResultStore store(db);
      StudyExecutionOptions eo;
      eo.threads = threads;
      eo.progress = false;
      ex = ExecuteRuns(spec, spec.RunIndices(), store, eo);
    }
    for (const char* suf : {"", "-wal", "-shm"}) std::filesystem::remove(db + suf);
    if (threads == 1) wall_1 = ex.wall_s;
    const double eff = wall_1 / (threads * ex.wall_s);
    std::printf("  %d thread(s): %.2f s, %.1f runs/min, %.0f simulated s per wall s, parallel efficiency %.0f%%\n",
                threads, ex.wall_s, 60.0 * ex.executed / ex.wall_s, ex.simulated_s / ex.wall_s, 100 * eff);
    char line[160];
    std::snprintf(line, sizeof line, "%d,%ld,%.6g,%.6g,%.6g,%.4f\n", threads, ex.executed, ex.wall_s,
                  60.0 * ex.executed / ex.wall_s, ex.simulated_s / ex.wall_s, eff);
    mc_csv += line;
  }
  WriteFileAtomically(bo.out_dir + "/bench_montecarlo.csv", mc_csv);

  // 3. Threshold tuning: scoring one candidate over stored runs (calibration/threshold_scoring.h).
  const int score_runs = bo.quick ? 100 : 1000;
  const double score_s = BenchmarkScoring(score_runs, 3000);
  std::printf("\nScoring one threshold candidate over %d stored runs x 3000 samples: %.3f s (one core)\n",
              score_runs, score_s);
  char line[96];
  std::snprintf(line, sizeof line, "runs,samples,seconds\n%d,3000,%.6g\n", score_runs, score_s);
  WriteFileAtomically(bo.out_dir + "/bench_scoring.csv", line);
  WriteJsonAtomically(bo.out_dir + "/bench_provenance.json", provenance.ToJson());
  std::printf("wrote %s/bench_montecarlo.csv, %s/bench_scoring.csv, %s/bench_provenance.json\n", bo.out_dir.c_str(),
              bo.out_dir.c_str(), bo.out_dir.c_str());
}

// `bench --tolerance`: the study, its table on stdout, tolerance.csv and the README section.
void RunToleranceBench(const BenchOptions& bo, const Provenance& provenance) {
  ToleranceStudyOptions o;
  o.runs_per_group = bo.quick ? 1 : bo.runs;
  o.duration_s = bo.duration_given ? bo.duration_s : (bo.quick ? 20.0 : ToleranceStudyOptions{}.duration_s);
  if (!bo.rtols.empty()) o.rtols = bo.rtols;
  else if (bo.quick) o.rtols = {1e-3, 1e-4};
  if (!bo.restarts.empty()) {
    o.restarts.clear();
    for (const std::string& r : bo.restarts) o.restarts.push_back(ParseRestartCandidate(r));
  }
  o.threads = bo.threads;
  o.progress = true;
  o.Validate();
  std::printf("roverhm bench --tolerance%s: which rtol does detection need?\n", bo.quick ? " (quick)" : "");
  std::fflush(stdout);
  const ToleranceStudyReport rep = RunToleranceStudy(o);
  std::printf("%s", ToleranceTable(rep).c_str());
  std::filesystem::create_directories(bo.out_dir);
  WriteFileAtomically(bo.out_dir + "/tolerance.csv", ToleranceCsv(rep));
  WriteJsonAtomically(bo.out_dir + "/tolerance_provenance.json", provenance.ToJson());
  const std::string readme_path = bo.out_dir + "/README.md";
  std::string readme;
  if (std::filesystem::exists(readme_path)) {
    std::ifstream in(readme_path, std::ios::binary);
    readme.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw std::runtime_error("cannot read " + readme_path);
  }
  WriteFileAtomically(readme_path, ReplaceToleranceSection(readme, ToleranceReadmeSection(rep)));
  std::printf("wrote %s/tolerance.csv, %s/tolerance_provenance.json and the tolerance section of %s\n",
              bo.out_dir.c_str(), bo.out_dir.c_str(), readme_path.c_str());
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Benchmark the integration of the rover missions "
                                              "(solvers, restart policies, the floor), Monte Carlo "
                                              "throughput and threshold scoring");
  cmd->add_option("--duration", opts->duration_s, "Simulated mission length in seconds")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--repeat", opts->repeat, "Repetitions per variant; the best wall time is kept")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--out", opts->out_dir, "Directory for bench CSV files")->capture_default_str();
  cmd->add_flag("--quick", opts->quick,
                "CI size: 5 s mission, one repetition (with --tolerance: 12 runs of 20 s at rtol 1e-3, 1e-4)");
  CLI::Option* tol = cmd->add_flag(
      "--tolerance", opts->tolerance,
      "Run only the tolerance study: first alarms and R_psi, R_V, H errors at each candidate rtol "
      "against rtol 1e-8 over a Monte Carlo ensemble (every fault type, both missions; 25 s "
      "missions unless --duration); writes tolerance.csv and a README.md section");
  cmd->add_option("--runs", opts->runs, "With --tolerance: runs per (mission, fault) group (12 groups)")
      ->capture_default_str()->check(CLI::Range(1L, 100000L))->needs(tol);
  cmd->add_option("--threads", opts->threads, "With --tolerance: worker threads")
      ->capture_default_str()->check(CLI::Range(1, 256))->needs(tol);
  cmd->add_option("--rtols", opts->rtols,
                  "With --tolerance: candidate rtols (default 1e-3,3e-4,1e-4,3e-5,1e-5,1e-6)")
      ->delimiter(',')->check(CLI::PositiveNumber)->needs(tol);
  cmd->add_option("--restarts", opts->restarts,
                  "With --tolerance: restart policies, each run at every candidate rtol: every-sample, "
                  "on-jump (default bound) or on-jump:BOUND (default every-sample,on-jump)")
      ->delimiter(',')->needs(tol);
  cmd->callback([opts, cmd]() {
    Provenance provenance{cmd->get_name(), {}};
    provenance.AddFlags(*cmd);
    if (opts->tolerance) {
      opts->duration_given = cmd->count("--duration") > 0;
      RunToleranceBench(*opts, provenance);
    } else {
      RunBench(*opts, provenance);
    }
  });
}

}  // namespace roverhm
