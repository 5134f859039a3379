// `roverhm` as a process, for the exit-code contract (studies/io/exit_codes.h): 0 only when the
// work was done, 2 when it ran but failed (outputs kept), 3 when an output is protected (exists
// without --force, or another process holds its lock), 1 for bad usage or input, which includes
// output paths that cannot be written, found before any work. Also: stale temporaries of a
// killed run do not block the next one; identify names the column and cause of a bad log.
// Issue 22's hardening classes, one test each (telemetry logs as untrusted input, fault onsets
// against the log's span, --force on non-regular files, input-driven sizes, identify's
// refusals, 64-bit integers, YAML duplicates, incomplete reports and short writes, non-finite
// outputs) and the untidy-log rules of issue 23.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/sim/time_series.h"
#include "studies/io/directory_lock.h"
#include "studies/io/exit_codes.h"
#include "tests/cli/provenance_expect.h"
#include "tests/cli/roverhm_path.h"
#include "tests/read_text.h"
#include "tests/scratch_dir.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

using cli_test::kRoverhm;

struct Outcome {
  int code = -1;
  std::string out, err;
};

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
    r.out = ReadText(o);
    r.err = ReadText(e);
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
const char* kHardeningStudy = R"(seed: 5
config:
  mission: {duration_s: 10}
groups:
  - {name: nominal, runs: 6}
)";

TEST_F(HardeningCli, SecondMonteCarloWriterRefusesWhileTheFirstRuns) {
  const std::string study = Write("study.yaml", kHardeningStudy), out = Path("mc");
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
  EXPECT_EQ(ReadText(foreign + "/notes.txt"), "mine\n");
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
      {edited("backwards.csv", first_data + 5, column("t"), "0"), "row 6, column 't': time 0 s is not after"},
      {edited("volts.csv", first_data + 3, column("v_right"), "240"), "column v_right = 240"},
      {edited("nan.csv", first_data + 4, column("speed_meas"), "nan"), "row 5, column 'speed_meas': NaN"},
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
  EXPECT_THAT(ReadText(Path("idrep") + "/summary.json"), HasSubstr("\"identified\": false"));
  ExpectProvenance(nlohmann::json::parse(ReadText(Path("idrep") + "/summary.json"))["provenance"], "identify",
                   {{"log", log}, {"file", "wrong.yaml"}, {"flags", "--fit mass,resistance --lower 0.8"}},
                   "identify summary.json");
}

// A 4 s straight mission with a fault at 2 s, run once per test: its timeseries.csv is a log.
const char* kLogRun = "mission: {kind: straight, duration_s: 4}\nfaults:\n  - {type: motor-degradation, wheel: middle-left, magnitude: 0.6, onset_s: 2}\n";

// The lines of `path`, and a copy of them with every data row passed through `edit(row
// number from 0, fields)` (a false return drops the row), written to `name`.
std::vector<std::string> FileLines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  return f;
}

class UntidyLogCli : public HardeningCli {
 protected:
  void SetUp() override {
    HardeningCli::SetUp();
    cfg_ = Write("rover.yaml", RunYaml());
    ASSERT_EQ(Roverhm("run " + cfg_ + " --out " + Path("run") + " --quiet").code, kExitDone);
    lines_ = FileLines(Path("run") + "/timeseries.csv");
    ASSERT_GT(lines_.size(), 150u);
    const std::vector<std::string> header = Fields(lines_[0]);
    for (size_t i = 0; i < header.size(); ++i) column_[header[i].substr(0, header[i].find(" ["))] = i;
  }
  std::string Edited(const std::string& name,
                     const std::function<bool(size_t, std::vector<std::string>&)>& edit) const {
    std::string text = lines_[0] + "\n";
    for (size_t i = 1; i < lines_.size(); ++i) {
      std::vector<std::string> f = Fields(lines_[i]);
      if (!edit(i - 1, f)) continue;
      for (size_t k = 0; k < f.size(); ++k) text += (k ? "," : "") + f[k];
      text += "\n";
    }
    return Write(name, text);
  }
  virtual const char* RunYaml() const { return kLogRun; }
  size_t Col(const std::string& name) const { return column_.at(name); }
  Outcome Monitor(const std::string& log, const std::string& config, const std::string& out) const {
    return Roverhm("monitor " + log + " " + config + " --out " + Path(out) + " --force --quiet");
  }
  std::string cfg_;
  std::vector<std::string> lines_;
  std::map<std::string, size_t> column_;
};

TEST_F(UntidyLogCli, LogIntegersAndPathsAreUntrustedInput) {
  // target_index >= 2^31 used to segfault (exit 139, lock left); beyond the mission's one
  // waypoint it used to switch the monitor off with exit 0.
  for (const char* value : {"2147483648", "9"}) {
    const std::string log = Edited(std::string("target_") + value + ".csv", [&](size_t r, auto& f) {
      if (r == 100) f[Col("target_index")] = value;
      return true;
    });
    const Outcome o = Monitor(log, cfg_, "m");
    EXPECT_EQ(o.code, kExitBadInput) << value << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("row 101, column 'target_index'")) << value;
    EXPECT_FALSE(fs::exists(Path("m") + "/" + DirectoryLock::kFileName));
  }
  // /dev/zero as a log used to be read until memory ran out; a FIFO would block.
  const Outcome zero = Monitor("/dev/zero", cfg_, "m");
  EXPECT_EQ(zero.code, kExitBadInput);
  EXPECT_THAT(zero.err, HasSubstr("not a regular file"));
  // A 10^5 s jump cannot become 5 million held samples.
  const std::string jump = Edited("jump.csv", [&](size_t r, auto& f) {
    if (r + 2 == lines_.size()) f[Col("t")] = "100000";
    return true;
  });
  const Outcome j = Monitor(jump, cfg_, "m");
  EXPECT_EQ(j.code, kExitBadInput);
  EXPECT_THAT(j.err, HasSubstr("log.max_gap_s"));
}

TEST_F(UntidyLogCli, JitterDropsGapsAndAnEpochClockAreAccepted) {
  // ±3 ms jitter, 3 % dropped rows, a 0.2 s gap at 1 s and an epoch clock: accepted (it used
  // to be refused with a false "interval ... less than half the period"), the gap listed in
  // summary.json, the fault (onset in the log's clock) detected.
  const double epoch = 1.7e9;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const std::string log = Edited("untidy.csv", [&](size_t r, auto& f) {
    const double t = std::stod(f[Col("t")]);
    if (t > 1.0 && t < 1.2) return false;              // the gap
    if (r > 0 && r + 2 < lines_.size() && u(rng) < 0.03) return false;  // dropped rows
    char b[64];
    std::snprintf(b, sizeof b, "%.6f", epoch + t + (r > 0 ? 0.003 * (2 * u(rng) - 1) : 0.0));
    f[Col("t")] = b;
    return true;
  });
  const std::string at_epoch = Write("epoch.yaml", "mission: {kind: straight, duration_s: 4}\nfaults:\n  - "
                                                   "{type: motor-degradation, wheel: middle-left, magnitude: 0.6, onset_s: 1700000002}\n");
  const Outcome o = Monitor(log, at_epoch, "m");
  ASSERT_EQ(o.code, kExitDone) << o.err;
  const nlohmann::json j = nlohmann::json::parse(ReadText(Path("m") + "/summary.json"));
  EXPECT_DOUBLE_EQ(j["log"]["t0_s"].get<double>(), epoch);
  EXPECT_DOUBLE_EQ(j["log"]["period_s"].get<double>(), 0.02);
  ASSERT_EQ(j["log"]["gaps"].size(), 1u);
  EXPECT_NEAR(j["log"]["gaps"][0]["t_start_s"].get<double>() - epoch, 1.0, 0.03);
  EXPECT_NEAR(j["log"]["gaps"][0]["duration_s"].get<double>(), 0.2, 0.01);  // rows at 1.0 s and 1.2 s, ±3 ms
  EXPECT_GT(j["log"]["dropped_samples"].get<long>(), 0);
  EXPECT_TRUE(j["detection"]["any"]["adaptive"]["detected"].get<bool>());
  // Faults are scored against the span of the data: the run's onset (2 s) is not in the
  // epoch log's clock, an error (it used to give "missed, delay 1000.28 s" with exit 0).
  const Outcome outside = Monitor(log, cfg_, "m2");
  EXPECT_EQ(outside.code, kExitBadInput);
  EXPECT_THAT(outside.err, HasSubstr("faults[0].onset_s = 2 is outside the log's time span"));
}

// A fault-free 40 s serpentine run: its one waypoint switch (target_index 0 → 1) is where a
// gap hurts, the rover turning while the log is silent.
class GapLogCli : public UntidyLogCli {
 protected:
  const char* RunYaml() const override { return "mission: {kind: serpentine, duration_s: 40}\n"; }
  void SetUp() override {
    UntidyLogCli::SetUp();
    for (size_t i = 2; i < lines_.size() && switch_t_ < 0; ++i)
      if (Fields(lines_[i])[Col("target_index")] != Fields(lines_[i - 1])[Col("target_index")])
        switch_t_ = std::stod(Fields(lines_[i])[Col("t")]);
    ASSERT_GT(switch_t_, 5.0) << "no waypoint switch in the run";
  }
  // The run's log without its rows in (from, to).
  std::string WithGap(const std::string& name, double from, double to) const {
    return Edited(name, [&](size_t, auto& f) {
      const double t = std::stod(f[Col("t")]);
      return !(t > from && t < to);
    });
  }
  nlohmann::json MonitorJson(const std::string& log, const std::string& log_keys, const std::string& out) const {
    const std::string cfg = Write(out + ".yaml", "mission: {kind: serpentine}\n" + log_keys);
    const Outcome o = Monitor(log, cfg, out);
    EXPECT_EQ(o.code, kExitDone) << o.err;
    last_out_ = o.out;
    return nlohmann::json::parse(ReadText(Path(out) + "/summary.json"));
  }
  double switch_t_ = -1;
  mutable std::string last_out_;
};

TEST_F(GapLogCli, AShortGapAcrossAWaypointSwitchRaisesNoFalseAlarm) {
  // The rows from 0.08 s before the switch to 0.1 s after it removed: a 0.22 s gap (the rows
  // 0.1 s before and 0.12 s after it remain), 10 missing samples. Bridged by holding the row before it (log.gap_s raised above it, the behaviour before
  // blanking) it raises a false alarm, as issue 23 reported — the check that this log can fail;
  // blanked (the default gap_s 0.1 s) it raises none.
  const std::string log = WithGap("short_gap.csv", switch_t_ - 0.09, switch_t_ + 0.11);
  const nlohmann::json held = MonitorJson(log, "log: {gap_s: 0.5}\n", "held");
  EXPECT_TRUE(held["detection"]["any"]["adaptive"]["false_alarm"].get<bool>());
  EXPECT_TRUE(held["log"]["blanked"].empty());
  const nlohmann::json j = MonitorJson(log, "", "blanked");
  for (const char* kind : {"adaptive", "static"})
    EXPECT_FALSE(j["detection"]["any"][kind]["false_alarm"].get<bool>()) << kind << ": " << last_out_;
  EXPECT_EQ(j["isolation"]["fault"], "none") << j["isolation"];
  ASSERT_EQ(j["log"]["gaps"].size(), 1u);
  ASSERT_EQ(j["log"]["blanked"].size(), 1u);
  // Blanked from the gap's first missing instant to 2 s (log.reconverge_s) after the row after it.
  const nlohmann::json& b = j["log"]["blanked"][0];
  EXPECT_NEAR(b["t_start_s"].get<double>(), j["log"]["gaps"][0]["t_start_s"].get<double>() + 0.02, 1e-9);
  EXPECT_NEAR(b["t_resume_s"].get<double>(), j["log"]["gaps"][0]["t_end_s"].get<double>() + 2.0, 1e-9);
  EXPECT_THAT(last_out_, HasSubstr("monitor blanked: "));
}

TEST_F(GapLogCli, ALongGapBlanksTheMonitorAndItResumesAtTheStatedTime) {
  // A 3 s gap on the straight leg after the switch (rows at 25 s and 28 s); log.reconverge_s
  // 1.5 s. (Across the switch a 3 s gap still false-alarms at the resumption: the closed-loop
  // observer drove on toward the stale waypoint and is not re-synchronised.)
  const double before = 25.0, after = before + 3.0;
  ASSERT_LT(switch_t_, before - 5.0);
  const std::string log = WithGap("long_gap.csv", before + 0.01, after - 0.01);
  const nlohmann::json j = MonitorJson(log, "log: {reconverge_s: 1.5}\n", "long");
  ASSERT_EQ(j["log"]["blanked"].size(), 1u);
  const nlohmann::json& b = j["log"]["blanked"][0];
  EXPECT_NEAR(b["t_start_s"].get<double>(), before + 0.02, 1e-9);
  EXPECT_NEAR(b["t_resume_s"].get<double>(), after + 1.5, 1e-9);  // stated: row after + reconverge_s
  EXPECT_EQ(b["samples"].get<long>(), 149 + 75);                   // 149 missing, 1 + 74 re-converging
  EXPECT_TRUE(b["resumed"].get<bool>());
  EXPECT_DOUBLE_EQ(j["log"]["reconverge_s"].get<double>(), 1.5);
  EXPECT_NEAR(j["log"]["blanked_s"].get<double>(), 224 * 0.02, 1e-9);
  for (const char* kind : {"adaptive", "static"}) {
    EXPECT_FALSE(j["detection"]["any"][kind]["false_alarm"].get<bool>()) << kind << ": " << last_out_;
    // Blanked time is not at risk: the 40 s of the log less the blank.
    EXPECT_NEAR(j["detection"]["any"][kind]["at_risk_s"].get<double>(), 40.0 - 224 * 0.02, 1e-9) << kind;
  }
  char line[128];
  std::snprintf(line, sizeof line, "monitor blanked: %.3f s to %.3f s (224 samples, 1 gap)", before + 0.02, after + 1.5);
  EXPECT_THAT(last_out_, HasSubstr(line));
  // The series: inactive exactly over the blank, no alarm and the health held there.
  const TimeSeries s = TimeSeries::LoadCsv(Path("long") + "/timeseries.csv");
  const auto t = s.Column("t"), active = s.Column("monitor_active"), h = s.Column("H");
  long blanked = 0;
  double h_before = NAN;
  for (size_t k = 0; k < t.size(); ++k) {
    const bool in_blank = t[k] > before + 0.01 && t[k] < after + 1.5 - 0.01;
    EXPECT_EQ(active[k], in_blank ? 0.0 : 1.0) << "t = " << t[k];
    if (!in_blank && t[k] < before + 0.01) h_before = h[k];
    if (in_blank) {
      ++blanked;
      EXPECT_EQ(h[k], h_before) << "t = " << t[k];
      for (const std::string& name : s.names())
        if (name.rfind("alarm_", 0) == 0 || name.rfind("static_alarm_", 0) == 0) {
          EXPECT_EQ(s.At(static_cast<long>(k), s.Find(name)), 0.0) << name;
        }
    }
  }
  EXPECT_EQ(blanked, 224);
}

TEST_F(UntidyLogCli, ForceReplacesOnlyRegularFiles) {
  // --out FILE --force used to replace device nodes and FIFOs (as root, /dev/null).
  const std::string fifo = Path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& target : {std::string("/dev/null"), fifo}) {
    const Outcome o = Roverhm("identify " + Path("run") + "/timeseries.csv --out " + target + " --force --quiet");
    EXPECT_EQ(o.code, kExitRefused) << target << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("not a regular file")) << target;
  }
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null is still the device";
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST_F(UntidyLogCli, IdentifyRefusesAStandstillLog) {
  const std::string still = Edited("still.csv", [&](size_t, auto& f) {
    f[Col("speed_meas")] = "0";
    return true;
  });
  const Outcome o = Roverhm("identify " + still + " --out " + Path("o.yaml") + " --quiet");
  EXPECT_EQ(o.code, kExitWorkFailed) << o.err;
  EXPECT_THAT(o.err, HasSubstr("standstill"));
}

TEST_F(HardeningCli, InputDrivenSizesAreBoundedBeforeAllocation) {
  // A detectability study of a few kB that spans 9·10^6 settings used to end in bad_alloc.
  std::string onsets, rough;
  for (int i = 1; i <= 3000; ++i) onsets += (i > 1 ? ", " : "") + std::to_string(i);
  for (int i = 1; i <= 1500; ++i) rough += (i > 1 ? ", " : "") + std::to_string(0.001 * i);
  const std::string det = Write("det.yaml", "seed: 1\nruns: 1\nwindows_s: [1]\nonsets_s: [" + onsets +
                                                "]\nmissions: [straight, serpentine]\nroughness_m: [" + rough +
                                                "]\nfaults:\n  - {type: gyro-offset, bracket: [0.2, 20]}\n");
  const Outcome d = Roverhm("detectability " + det + " --out " + Path("det") + " --quiet");
  EXPECT_EQ(d.code, kExitBadInput) << d.err;
  EXPECT_THAT(d.err, HasSubstr("9e+06 settings"));
  EXPECT_THAT(d.err, HasSubstr("limit"));
  // Study sizes and ROC grids.
  std::string groups;
  for (int g = 0; g < 11; ++g) groups += "  - {name: g" + std::to_string(g) + ", runs: 1000000}\n";
  const Outcome mc = Roverhm("montecarlo " + Write("big.yaml", "seed: 1\ngroups:\n" + groups) + " --out " + Path("mc") + " --quiet");
  EXPECT_EQ(mc.code, kExitBadInput) << mc.err;
  EXPECT_THAT(mc.err, HasSubstr("limit of 10000000 runs"));
  std::string scales;
  for (int i = 1; i <= 1001; ++i) scales += (i > 1 ? ", " : "") + std::to_string(i);
  const Outcome roc = Roverhm("montecarlo " + Write("roc.yaml", "seed: 1\nroc_scales: [" + scales + "]\ngroups:\n  - {name: a, runs: 1}\n") +
                              " --out " + Path("mc") + " --quiet");
  EXPECT_EQ(roc.code, kExitBadInput) << roc.err;
  EXPECT_THAT(roc.err, HasSubstr("roc_scales"));
  EXPECT_THAT(d.err + mc.err + roc.err, Not(HasSubstr("bad_alloc")));
}

TEST_F(HardeningCli, UnsignedFlagsAreRefusedNotWrapped) {
  const std::string study = Write("s.yaml", "seed: 1\nconfig: {mission: {duration_s: 1}}\ngroups:\n  - {name: a, runs: 1}\n");
  for (const std::string& flag : {std::string("--seed -1"), std::string("--holdout-seed 99999999999999999999"),
                                  std::string("--seed 1e3")}) {
    const Outcome o = Roverhm("tune " + study + " " + flag + " --out " + Path("t.yaml") + " --quiet");
    EXPECT_EQ(o.code, kExitBadInput) << flag << ": " << o.err;
    EXPECT_THAT(o.err, HasSubstr("is not an integer in 0 .. 18446744073709551615")) << flag;
  }
  EXPECT_EQ(Roverhm("montecarlo " + study + " --config-of -1").code, kExitBadInput);
}

TEST_F(HardeningCli, SixtyFourBitSeedsSurviveEveryOutput) {
  // Seeds up to 2^64 − 1 used to become doubles in summary.json and negative in runs.csv.
  const std::string max = "18446744073709551615";
  const std::string cfg = Write("c.yaml", "seed: " + max + "\nmission: {duration_s: 1}\n");
  ASSERT_EQ(Roverhm("run " + cfg + " --out " + Path("r") + " --quiet").code, kExitDone);
  const nlohmann::json j = nlohmann::json::parse(ReadText(Path("r") + "/summary.json"));
  ASSERT_TRUE(j["config"]["seed"].is_number_unsigned()) << j["config"]["seed"];
  EXPECT_EQ(j["config"]["seed"].get<uint64_t>(), 18446744073709551615ull);
  const std::string study = Write("s.yaml", "seed: " + max + "\nconfig: {mission: {duration_s: 1}}\ngroups:\n  - {name: a, runs: 1}\n");
  ASSERT_EQ(Roverhm("montecarlo " + study + " --out " + Path("mc") + " --quiet").code, kExitDone);
  const std::vector<std::string> csv = FileLines(Path("mc") + "/runs.csv");
  ASSERT_GE(csv.size(), 2u);
  EXPECT_THAT(csv[1], HasSubstr("," + max + ","));
  const Outcome replay = Roverhm("montecarlo " + study + " --config-of 0");
  EXPECT_EQ(replay.code, kExitDone) << replay.err;
  EXPECT_THAT(replay.out, HasSubstr("seed: " + max));
}

TEST_F(HardeningCli, YamlContentIsNeverDropped) {
  const Outcome dup = Roverhm("run " + Write("dup.yaml", "mission:\n  duration_s: 1\n  duration_s: 2\n") + " --out " + Path("o"));
  EXPECT_EQ(dup.code, kExitBadInput);
  EXPECT_THAT(dup.err, HasSubstr("dup.yaml:3:3: mission.duration_s: duplicate key (first at line 2)"));
  const Outcome section = Roverhm("run " + Write("sec.yaml", "mission: {duration_s: 1}\nseed: 3\nmission: {duration_s: 2}\n") +
                                  " --out " + Path("o"));
  EXPECT_EQ(section.code, kExitBadInput);
  EXPECT_THAT(section.err, HasSubstr("sec.yaml:3:1: mission: duplicate key (first at line 1)"));
  const Outcome second = Roverhm("run " + Write("docs.yaml", "mission: {duration_s: 1}\n---\nseed: 3\n") + " --out " + Path("o"));
  EXPECT_EQ(second.code, kExitBadInput);
  EXPECT_THAT(second.err, HasSubstr("docs.yaml:2:1: a second YAML document"));
}

TEST_F(HardeningCli, ReportsAreWrittenOrTheCommandFails) {
  // A file that cannot be written fully (here a file-size limit: write(2) fails with EFBIG, as
  // it fails with ENOSPC on a full disk) fails the command with 2.
  const std::string cfg = Write("c.yaml", "mission: {duration_s: 2}\n");
  const int rc = std::system(("trap '' XFSZ; ulimit -f 8; " + kRoverhm + " run " + cfg + " --out " + Path("full") +
                              " --quiet > " + Path("o.txt") + " 2> " + Path("e.txt")).c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), kExitWorkFailed) << ReadText(Path("e.txt"));
  EXPECT_THAT(ReadText(Path("e.txt")), HasSubstr("cannot write"));
  // --report-only on a study with fewer stored runs than it plans says so in the headline.
  const std::string study = Write("s.yaml", "seed: 1\nconfig: {mission: {duration_s: 1}}\ngroups:\n  - {name: a, runs: 2}\n");
  ASSERT_EQ(Roverhm("montecarlo " + study + " --runs 1 --out " + Path("mc") + " --quiet").code, kExitDone);
  const Outcome report = Roverhm("montecarlo " + study + " --report-only --out " + Path("mc") + " --quiet");
  EXPECT_EQ(report.code, kExitDone) << report.err;
  EXPECT_THAT(ReadText(Path("mc") + "/summary.md"), HasSubstr("**Incomplete: 1 of 2 planned runs are stored**"));
  EXPECT_THAT(report.err, HasSubstr("incomplete"));
}

TEST_F(HardeningCli, AParameterThatWouldGiveNanIsRefusedByItsRange) {
  // vitals.sigma_accel at the smallest double would make the accel vital 0/0: its range refuses
  // it (bad input, 1) before any output exists. The output-side guard for a NaN that a range
  // cannot foresee is tests/studies/io/finite_output_test.cc.
  const Outcome o = Roverhm("run " + Write("nan.yaml", "mission: {duration_s: 1}\nmonitor: {vitals: {sigma_accel: 4.9e-324}}\n") +
                            " --out " + Path("nan") + " --quiet");
  EXPECT_EQ(o.code, kExitBadInput) << o.err;
  EXPECT_THAT(o.err, HasSubstr("sigma_accel"));
  EXPECT_FALSE(fs::exists(Path("nan") + "/timeseries.csv"));
}

}  // namespace
}  // namespace roverhm
