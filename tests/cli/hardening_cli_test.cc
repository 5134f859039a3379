// `roverhm` as a process, for the exit-code contract (studies/io/exit_codes.h): 0 only when the
// work was done, 2 when it ran but failed (outputs kept), 3 when an output is protected (exists
// without --force, or another process holds its lock), 1 for bad usage or input, which includes
// output paths that cannot be written, found before any work. Also: stale temporaries of a
// killed run do not block the next one; identify names the column and cause of a bad log.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/scratch_dir.h"
#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kRoverhm = std::string(ROVERHM_BINARY_DIR) + "/roverhm";

struct Outcome {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class HardeningCli : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::temp_directory_path() /
           ("roverhm_cli_harden_" + std::string(info.name()) + "_" + std::to_string(::getpid()));
  }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  // Runs roverhm with `args` (shell words), capturing stdout, stderr and the exit code.
  Outcome Roverhm(const std::string& args) const {
    const std::string o = Path("stdout.txt"), e = Path("stderr.txt");
    const int rc = std::system((kRoverhm + " " + args + " > " + o + " 2> " + e).c_str());
    Outcome r;
    r.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = Slurp(o);
    r.err = Slurp(e);
    return r;
  }

};

TEST_F(HardeningCli, UsageErrorsAreOneAndHelpIsZero) {
  EXPECT_EQ(Roverhm("--help").code, kExitDone);
  EXPECT_THAT(Roverhm("--help").out, HasSubstr("Exit codes"));
  EXPECT_EQ(Roverhm("run --help").code, kExitDone);
  EXPECT_EQ(Roverhm("run --no-such-flag").code, kExitBadInput);
  EXPECT_EQ(Roverhm("").code, kExitBadInput);  // a subcommand is required
  const Outcome bad = Roverhm("run " + Write("bad.yaml", "mission: {duration_s: -3}\n") + " --out " + Path("o"));
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_THAT(bad.err, HasSubstr("duration_s"));
}

TEST_F(HardeningCli, SolverFailureIsTwoAndKeepsTheOutputs) {
  const std::string cfg = Write("one_step.yaml", "integrator: {max_steps: 1}\nmission: {duration_s: 2}\n");
  for (const char* command : {"run", "simulate"}) {
    const std::string out = Path(std::string("out_") + command);
    const Outcome r = Roverhm(std::string(command) + " " + cfg + " --out " + out + " --quiet");
    EXPECT_EQ(r.code, kExitWorkFailed) << command << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("solver failed")) << command;
    EXPECT_TRUE(fs::exists(out + "/timeseries.csv")) << command;
    EXPECT_TRUE(fs::exists(out + "/summary.json")) << command;
  }
}

TEST_F(HardeningCli, MissionThatCannotStartIsTwo) {
  const std::string cfg = Write("off.yaml", "mission: {start: {x_m: 1000}, duration_s: 2}\n");
  const Outcome r = Roverhm("run " + cfg + " --out " + Path("off") + " --quiet");
  EXPECT_NE(r.code, kExitDone) << r.out;
  EXPECT_EQ(r.code, kExitWorkFailed) << r.err;
  EXPECT_THAT(r.err, HasSubstr("could not start"));
}

TEST_F(HardeningCli, ExistingOutputIsThreeAndLockedOutputNamesTheHolder) {
  const std::string cfg = Write("short.yaml", "mission: {duration_s: 1}\n");
  const std::string out = Path("out");
  ASSERT_EQ(Roverhm("run " + cfg + " --out " + out + " --quiet").code, kExitDone);
  EXPECT_FALSE(fs::exists(out + "/" + DirectoryLock::kFileName)) << "the lock file is removed on exit";
  const Outcome again = Roverhm("run " + cfg + " --out " + out + " --quiet");
  EXPECT_EQ(again.code, kExitRefused);
  EXPECT_THAT(again.err, HasSubstr("--force"));
  {
    // This test process is the other writer: roverhm must refuse even with --force.
    const DirectoryLock held("--out", out);
    const Outcome locked = Roverhm("run " + cfg + " --out " + out + " --force --quiet");
    EXPECT_EQ(locked.code, kExitRefused);
    EXPECT_THAT(locked.err, HasSubstr("is being written by another roverhm process (pid " +
                                      std::to_string(::getpid()) + ")"));
  }
  EXPECT_EQ(Roverhm("run " + cfg + " --out " + out + " --force --quiet").code, kExitDone);
}

// 6 runs of 10 s missions (~2 s of work): long enough for a second process to meet the lock.
const char* kStudy = R"(seed: 5
config:
  mission: {duration_s: 10}
groups:
  - {name: nominal, runs: 6}
)";

TEST_F(HardeningCli, SecondMonteCarloWriterRefusesWhileTheFirstRuns) {
  const std::string study = Write("study.yaml", kStudy), out = Path("mc");
  const pid_t first = fork();
  if (first == 0) {
    execl(kRoverhm.c_str(), kRoverhm.c_str(), "montecarlo", study.c_str(), "--out", out.c_str(),
          "--threads", "1", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string lock_file = out + "/" + DirectoryLock::kFileName;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(lock_file) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(lock_file));
  const Outcome second = Roverhm("montecarlo " + study + " --out " + out + " --resume --quiet");
  int status = 0;
  waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitDone);
  EXPECT_EQ(second.code, kExitRefused) << second.err;
  EXPECT_THAT(second.err, HasSubstr("is being written by another roverhm process (pid " +
                                    std::to_string(first) + ")"));
  // Once the first is done the study can be resumed (nothing left to run) and re-reported.
  EXPECT_EQ(Roverhm("montecarlo " + study + " --out " + out + " --resume --quiet").code, kExitDone);
}

TEST_F(HardeningCli, MonteCarloProtectsDirectoriesAndStudies) {
  const std::string study = Write("study.yaml", "seed: 1\nconfig: {mission: {duration_s: 1}}\ngroups:\n  - {name: a, runs: 1}\n");
  // A non-empty directory without a store is not overwritten without --force.
  const std::string foreign = Path("foreign");
  fs::create_directories(foreign);
  std::ofstream(foreign + "/notes.txt") << "mine\n";
  const Outcome refused = Roverhm("montecarlo " + study + " --out " + foreign + " --quiet");
  EXPECT_EQ(refused.code, kExitRefused);
  EXPECT_THAT(refused.err, HasSubstr("holds no study"));
  EXPECT_FALSE(fs::exists(foreign + "/study.sqlite"));
  EXPECT_EQ(Slurp(foreign + "/notes.txt"), "mine\n");
  // --resume with --force is a contradiction.
  const Outcome both = Roverhm("montecarlo " + study + " --out " + Path("mc") + " --resume --force --quiet");
  EXPECT_EQ(both.code, kExitBadInput);
  EXPECT_THAT(both.err, HasSubstr("--resume and --force"));
  // --report-only checks the fingerprint like --resume.
  ASSERT_EQ(Roverhm("montecarlo " + study + " --out " + Path("mc") + " --quiet").code, kExitDone);
  const std::string other = Write("other.yaml", "seed: 2\nconfig: {mission: {duration_s: 1}}\ngroups:\n  - {name: a, runs: 1}\n");
  const Outcome report = Roverhm("montecarlo " + other + " --out " + Path("mc") + " --report-only --quiet");
  EXPECT_EQ(report.code, kExitBadInput);
  EXPECT_THAT(report.err, HasSubstr("different study definition"));
  EXPECT_EQ(Roverhm("montecarlo " + study + " --out " + Path("mc") + " --report-only --quiet").code, kExitDone);
}

TEST_F(HardeningCli, MonteCarloWhoseEveryRunFailedIsTwo) {
  const std::string study =
      Write("failing.yaml", "seed: 1\nconfig: {mission: {duration_s: 2}, integrator: {max_steps: 1}}\n"
                            "groups:\n  - {name: a, runs: 2}\n");
  const Outcome r = Roverhm("montecarlo " + study + " --out " + Path("mc") + " --quiet");
  EXPECT_EQ(r.code, kExitWorkFailed) << r.err;
  EXPECT_THAT(r.err, HasSubstr("every one of the 2 stored runs failed"));
  EXPECT_TRUE(fs::exists(Path("mc") + "/summary.md")) << "the report is written all the same";
}

TEST_F(HardeningCli, StaleTemporariesOfAKilledRunDoNotBlockTheNext) {
  // What a run killed between creating and renaming an output leaves: a temporary whose pid
  // (beyond any pid_max) is no live process.
  const std::string out = Path("out");
  fs::create_directories(out);
  const std::string stale = out + "/timeseries.csv.tmp.999999999.0";
  std::ofstream(stale) << "t,x\n0,";
  const std::string cfg = Write("short.yaml", "mission: {duration_s: 1}\n");
  const Outcome r = Roverhm("run " + cfg + " --out " + out + " --quiet");
  EXPECT_EQ(r.code, kExitDone) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(out + "/timeseries.csv"));
  // The same for a study directory.
  const std::string mc = Path("mc");
  fs::create_directories(mc);
  std::ofstream(mc + "/summary.md.tmp.999999999.3") << "# half";
  const std::string study = Write("study.yaml", "seed: 1\nconfig: {mission: {duration_s: 1}}\ngroups:\n  - {name: a, runs: 1}\n");
  EXPECT_EQ(Roverhm("montecarlo " + study + " --out " + mc + " --quiet").code, kExitDone);
  EXPECT_FALSE(fs::exists(mc + "/summary.md.tmp.999999999.3"));
}

// A study that would take hours: an output-path error must come before any of it runs.
const char* kHugeStudy = R"(seed: 1
config: {mission: {duration_s: 600}}
groups:
  - {name: a, runs: 100000}
)";

TEST_F(HardeningCli, BadOutputPathsAreFoundBeforeTheWork) {
  const std::string study = Write("huge.yaml", kHugeStudy);
  const std::string file = Write("a_file", "x");
  const Outcome mc = Roverhm("montecarlo " + study + " --out " + file + " --quiet");
  EXPECT_EQ(mc.code, kExitBadInput);
  EXPECT_THAT(mc.err, HasSubstr("not a directory"));
  const Outcome mc_sub = Roverhm("montecarlo " + study + " --out " + file + "/sub --quiet");
  EXPECT_EQ(mc_sub.code, kExitBadInput);
  EXPECT_THAT(mc_sub.err, HasSubstr("--out"));
  for (const char* command : {"calibrate", "tune"}) {
    const Outcome out_under_file =
        Roverhm(std::string(command) + " " + study + " --out " + file + "/x.yaml --report " + Path(command) + " --quiet");
    EXPECT_EQ(out_under_file.code, kExitBadInput) << command;
    EXPECT_THAT(out_under_file.err, HasSubstr("--out " + file + "/x.yaml")) << command;
    const Outcome out_is_dir =
        Roverhm(std::string(command) + " " + study + " --out " + dir_.string() + " --report " + Path(command) + " --quiet");
    EXPECT_EQ(out_is_dir.code, kExitBadInput) << command;
    EXPECT_THAT(out_is_dir.err, HasSubstr("is a directory")) << command;
    const Outcome report_is_file = Roverhm(std::string(command) + " " + study + " --out " + Path("x.yaml") +
                                           " --report " + file + " --quiet");
    EXPECT_EQ(report_is_file.code, kExitBadInput) << command;
    EXPECT_THAT(report_is_file.err, HasSubstr("not a directory")) << command;
    const Outcome unwritable = Roverhm(std::string(command) + " " + study + " --out /proc/roverhm.yaml --report " +
                                       Path(command) + " --quiet");
    EXPECT_EQ(unwritable.code, kExitBadInput) << command;
    EXPECT_THAT(unwritable.err, HasSubstr("/proc")) << command;
  }
}

TEST_F(HardeningCli, IdentifyNamesTheColumnAndCause) {
  const std::string cfg = Write("short.yaml", "mission: {duration_s: 3}\n");
  ASSERT_EQ(Roverhm("simulate " + cfg + " --out " + Path("sim") + " --quiet").code, kExitDone);
  const std::string log = Path("sim") + "/timeseries.csv";
  std::vector<std::string> lines;
  {
    std::ifstream in(log);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  ASSERT_GT(lines.size(), 10u);
  // The column layout of the header, to edit one field of one row.
  std::vector<std::string> header;
  {
    std::stringstream h(lines[0]);
    for (std::string f; std::getline(h, f, ',');) header.push_back(f);
  }
  auto column = [&](const std::string& name) {  // header fields are "name [unit]"
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i].substr(0, header[i].find(" [")) == name) return i;
    ADD_FAILURE() << "no column " << name;
    return size_t{0};
  };
  // A copy of the log with field `col` of data line `line` replaced (or, with col = npos, the
  // header's column `name` renamed).
  auto edited = [&](const std::string& name, size_t line, size_t col, const std::string& value) {
    std::string text;
    for (size_t i = 0; i < lines.size(); ++i) {
      std::string l = lines[i];
      if (i == line) {
        std::vector<std::string> f;
        std::stringstream ss(l);
        for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
        f[col] = value;
        l.clear();
        for (size_t k = 0; k < f.size(); ++k) l += (k ? "," : "") + f[k];
      }
      text += l + "\n";
    }
    return Write(name, text);
  };
  const size_t first_data = 1;  // one header line (units in brackets)
  struct Case {
    std::string file, expect;
  };
  const std::vector<Case> cases = {
      {edited("renamed.csv", 0, column("v_left"), "v_links [V]"), "no column 'v_left'"},
      {edited("backwards.csv", first_data + 5, column("t"), "0"), "column 't' is not increasing at sample 5"},
      {edited("volts.csv", first_data + 3, column("v_right"), "240"), "column v_right = 240"},
      {edited("nan.csv", first_data + 4, column("speed_meas"), "nan"), "column speed_meas is not finite at sample 4"},
      {edited("empty.csv", first_data + 4, column("speed_meas"), ""), "column 'speed_meas': empty cell"},
      {Write("one_row.csv", lines[0] + "\n" + lines[first_data] + "\n"), "column 't' has 1 rows"},
  };
  for (const Case& c : cases) {
    const Outcome r = Roverhm("identify " + c.file + " --out " + Path("observer.yaml") + " --force");
    EXPECT_EQ(r.code, kExitBadInput) << c.file << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.file)) << c.file;
    EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.file;
  }
  // The start pose (first row's x) off the terrain: the nominal model cannot be simulated.
  const Outcome off = Roverhm("identify " + edited("off.csv", first_data, column("x"), "1000") + " --out " +
                              Path("observer.yaml") + " --force");
  EXPECT_EQ(off.code, kExitBadInput) << off.err;
  EXPECT_THAT(off.err, HasSubstr("cannot be simulated on this log"));
  // The observer config claims half the mass and twice the resistance: the factors needed (2,
  // 0.5) lie outside the bounds given, so both end at a bound and nothing is identified.
  const std::string wrong = Write("wrong.yaml", "observer: {mismatch: {mass_scale: 0.5, motor_resistance_scale: 2}}\n");
  const Outcome bound = Roverhm("identify " + log + " " + wrong + " --fit mass,resistance --lower 0.8 --upper 1.25 --out " +
                                Path("observer.yaml") + " --report " + Path("idrep") + " --force");
  EXPECT_EQ(bound.code, kExitWorkFailed) << bound.err;
  EXPECT_THAT(bound.err, HasSubstr("every fitted factor ended at a bound"));
  EXPECT_TRUE(fs::exists(Path("idrep") + "/summary.json")) << "the report is written all the same";
  EXPECT_THAT(Slurp(Path("idrep") + "/summary.json"), HasSubstr("\"identified\": false"));
}

}  // namespace
}  // namespace roverhm
