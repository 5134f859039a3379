// `roverhm montecarlo` as a process: a study killed with SIGKILL mid-run and resumed equals an
// uninterrupted one, and a 2-rank mpirun equals the threaded run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "studies/io/exit_codes.h"
#include "studies/montecarlo/result_store.h"
#include "studies/montecarlo/study_runner.h"
#include "studies/montecarlo/study_spec.h"
#include "tests/cli/roverhm_path.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

using cli_test::kRoverhm;

// 8 runs of 10 s missions: long enough (≈0.3 s per run) to kill the process between runs.
const char* kMonteCarloStudy = R"(seed: 5
config:
  mission: {duration_s: 10}
vary:
  mission.start.heading_deg: {uniform: [-5, 5]}
groups:
  - name: nominal
    runs: 4
  - name: motor
    runs: 4
    config: {faults: [{type: motor-failure, onset_s: 3}]}
    vary:
      faults[0].wheel: {choice: [front-left, rear-right]}
)";

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("roverhm_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path WriteStudy(const fs::path& dir) {
  const fs::path p = dir / "study.yaml";
  std::ofstream(p) << kMonteCarloStudy;
  return p;
}

pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// The reference: the same study executed in-process on 2 threads.
std::vector<RunRecord> Reference(const fs::path& study, const fs::path& dir) {
  const StudySpec s = LoadStudySpec(study.string());
  ResultStore store((dir / "reference.sqlite").string());
  StudyExecutionOptions o;
  o.threads = 2;
  o.progress = false;
  ExecuteRuns(s, s.RunIndices(), store, o);
  return store.LoadAll();
}

void ExpectSame(const std::vector<RunRecord>& a, const std::vector<RunRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].SameResult(b[i])) << "run " << a[i].run_index;
}

TEST(MonteCarloCli, KilledStudyResumesToTheUninterruptedResult) {
  const fs::path d = TempDir("kill");
  const fs::path study = WriteStudy(d);
  const std::string out = (d / "out").string();
  const pid_t pid = Spawn({kRoverhm, "montecarlo", study.string(), "--out", out, "--threads", "1", "--quiet"});
  // Wait until at least two runs are committed, then kill without warning.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  long stored = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(out + "/study.sqlite")) {
      try {
        stored = ResultStore(out + "/study.sqlite").Count();
      } catch (const std::exception&) {
        stored = 0;  // schema not created yet
      }
      if (stored >= 2) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), -SIGKILL) << "the study finished before it could be killed";
  const long after_kill = ResultStore(out + "/study.sqlite").Count();
  EXPECT_GE(after_kill, 2);
  EXPECT_LT(after_kill, 8);
  // Without --resume the stored study is protected.
  EXPECT_EQ(Wait(Spawn({kRoverhm, "montecarlo", study.string(), "--out", out, "--quiet"})), kExitRefused);
  ASSERT_EQ(Wait(Spawn({kRoverhm, "montecarlo", study.string(), "--out", out, "--resume", "--quiet"})), 0);
  ResultStore resumed(out + "/study.sqlite");
  EXPECT_EQ(resumed.Count(), 8);
  ExpectSame(resumed.LoadAll(), Reference(study, d));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  EXPECT_TRUE(fs::exists(out + "/runs.csv"));
}

TEST(MonteCarloCli, TwoRankMpirunEqualsTheThreadedRun) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed";
  if (!MpiWorld::Available()) GTEST_SKIP() << "roverhm built without MPI";
  const fs::path d = TempDir("mpi");
  const fs::path study = WriteStudy(d);
  const std::string out = (d / "out").string();
  ASSERT_EQ(Wait(Spawn({"mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", kRoverhm,
                        "montecarlo", study.string(), "--out", out, "--threads", "1", "--quiet"})),
            0);
  ResultStore merged(out + "/study.sqlite");
  EXPECT_EQ(merged.Count(), 8);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find("study.rank-"), std::string::npos) << "shard left: " << e.path();
  ExpectSame(merged.LoadAll(), Reference(study, d));
}

}  // namespace
}  // namespace roverhm
