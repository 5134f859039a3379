// Every summary.json and report records which roverhm wrote it and from which configuration
// layers (studies/io/provenance.h), for the command families not covered by their own CLI
// tests (detectability_cli_test, calibrate_tune_cli_test and hardening_cli_test check
// detectability, calibrate, tune and identify):
//   run and monitor   summary.json: the preset, the config files, the log, the flags in order
//   montecarlo        summary.json and summary.md: the study's base, the study, the --config
//                     overlay (which the report used to omit) and the flags
//   reproduce         every run's summary.json and summary.md
//   accuracy, bench   accuracy_report.txt and the *_provenance.json beside the CSV files
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/provenance_expect.h"
#include "tests/cli/roverhm_path.h"
#include "tests/scratch_dir.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using cli_test::kRoverhm;

class ProvenanceCli : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::temp_directory_path() / ("roverhm_provenance_cli_" + std::string(info.name()) + "_" +
                                        std::to_string(::getpid()));
  }
  // Runs roverhm; returns the exit status, stdout and stderr in `output`.
  int Roverhm(const std::string& args, std::string& output) const {
    const std::string log = Path("output.txt");
    const int rc = std::system((kRoverhm + " " + args + " > " + log + " 2>&1").c_str());
    output = Read(log);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }
  static nlohmann::json Json(const fs::path& p) { return nlohmann::json::parse(Read(p)); }
};

TEST_F(ProvenanceCli, RunAndMonitorRecordPresetFilesLogAndFlags) {
  const std::string rover = Write("rover.yaml", "preset: paper\nmission: {kind: straight, duration_s: 4}\n");
  const std::string faults = Write("fault.yaml", "faults: [{type: gyro-offset, onset_s: 2, magnitude_deg: 10}]\n");
  std::string out;
  ASSERT_EQ(Roverhm("run " + rover + " " + faults + " --seed 7 --out " + Path("run") + " --quiet", out), 0) << out;
  ExpectProvenance(Json(Path("run") + "/summary.json")["provenance"], "run",
                   {{"preset", "paper"}, {"rover.preset", "default"}, {"file", "rover.yaml"}, {"file", "fault.yaml"},
                    {"flags", "--seed 7 --out " + Path("run") + " --quiet"}},
                   "run summary.json");

  ASSERT_EQ(Roverhm("monitor " + Path("run") + "/timeseries.csv " + rover + " --out " + Path("mon") + " --quiet", out), 0)
      << out;
  ExpectProvenance(Json(Path("mon") + "/summary.json")["provenance"], "monitor",
                   {{"preset", "paper"}, {"log", "run/timeseries.csv"}, {"file", "rover.yaml"},
                    {"flags", "--out " + Path("mon")}},
                   "monitor summary.json");
}

TEST_F(ProvenanceCli, MonteCarloReportRecordsBaseStudyOverlayAndFlags) {
  Write("base.yaml", "mission: {kind: straight, duration_s: 3}\n");
  const std::string study = Write("study.yaml", "seed: 5\nbase: base.yaml\ngroups:\n  - {name: nominal, runs: 1}\n");
  const std::string overlay = Write("overlay.yaml", "preset: paper\n");
  std::string out;
  ASSERT_EQ(Roverhm("montecarlo " + study + " --config " + overlay + " --threads 1 --quiet --out " + Path("mc"), out), 0)
      << out;
  ExpectProvenance(Json(Path("mc") + "/summary.json")["provenance"], "montecarlo",
                   {{"preset", "paper"}, {"base", "base.yaml"}, {"study", "study.yaml"}, {"overlay", "overlay.yaml"},
                    {"flags", "--config " + overlay + " --threads 1 --quiet"}},
                   "montecarlo summary.json");
  const std::string md = Read(Path("mc") + "/summary.md");
  EXPECT_THAT(md, HasSubstr("## Provenance"));
  EXPECT_THAT(md, HasSubstr("overlay: `" + overlay + "`"));
}

TEST_F(ProvenanceCli, ReproduceRecordsTheOracleLayerAndTheConfigInEveryOutput) {
  const std::string config = Write("short.yaml", "scoring: {detection: {window_s: 5}}\n");
  std::string out;
  ASSERT_EQ(Roverhm("reproduce " + config + " --threads 2 --quiet --out " + Path("paper"), out), 0) << out;
  const std::vector<std::pair<std::string, std::string>> layers = {
      {"built-in", "observer.knowledge: oracle"}, {"file", "short.yaml"}, {"flags", "--threads 2 --quiet"}};
  int summaries = 0;
  for (const auto& e : fs::recursive_directory_iterator(Path("paper")))
    if (e.path().filename() == "summary.json") {
      ExpectProvenance(Json(e.path())["provenance"], "reproduce", layers, e.path().string());
      ++summaries;
    }
  EXPECT_EQ(summaries, 6) << "one summary.json per run of the paper's six";
  EXPECT_THAT(Read(Path("paper") + "/summary.md"), HasSubstr("1. built-in: `observer.knowledge: oracle`"));
}

TEST_F(ProvenanceCli, AccuracyAndBenchWriteProvenanceBesideTheirTables) {
  std::string out;
  ASSERT_EQ(Roverhm("accuracy --problem linear-decay --rtol 1e-4 --repeat 1 --no-plot --no-checks --out " +
                        Path("acc"), out), 0) << out;
  ExpectProvenance(Json(Path("acc") + "/accuracy_provenance.json"), "accuracy",
                   {{"flags", "--problem linear-decay --rtol 1e-4"}}, "accuracy_provenance.json");
  EXPECT_THAT(Read(Path("acc") + "/accuracy_report.txt"), HasSubstr("## Provenance"));

  ASSERT_EQ(Roverhm("bench --quick --out " + Path("bench"), out), 0) << out;
  ExpectProvenance(Json(Path("bench") + "/bench_provenance.json"), "bench", {{"flags", "--quick --out"}},
                   "bench_provenance.json");
}

}  // namespace
}  // namespace roverhm
