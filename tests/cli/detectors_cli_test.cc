// `roverhm detectors` end to end on a small study: the report compares the three detectors at
// the levels in force and at every equal-rate point, per group, in Markdown and CSV, with its
// provenance; bad input is refused before anything is written, and an existing report is kept
// without --force.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "studies/io/exit_codes.h"
#include "studies/io/provenance.h"
#include "tests/cli/roverhm_path.h"
#include "tests/scratch_dir.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// 6 s missions: 2 fault-free runs and 2 gyro offsets of 8° (detected at once by every detector).
const char* kDetectorsStudy = R"(seed: 5
config:
  mission: {duration_s: 6}
groups:
  - {name: nominal, runs: 2}
  - name: gyro
    runs: 2
    config: {faults: [{type: gyro-offset, magnitude_deg: 8, onset_s: 3}]}
)";

int RunDetectors(const std::string& args) { return cli_test::RunRoverhmQuietly("detectors " + args); }

std::string DetectorsFile(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class DetectorsCli : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::temp_directory_path() /
           ("roverhm_cli_detectors_" + std::string(info.name()) + "_" + std::to_string(::getpid()));
  }
};

TEST_F(DetectorsCli, ComparesTheThreeDetectorsPerGroupAtEveryOperatingPoint) {
  const std::string study = Path("study.yaml");
  std::ofstream(study) << kDetectorsStudy;
  const std::string out = Path("report");
  ASSERT_EQ(RunDetectors(study + " --rates 0.5,2 --threads 2 --quiet --out " + out), kExitDone);

  const std::string md = DetectorsFile(fs::path(out) / "summary.md");
  for (const char* section : {"## adaptive", "## static", "## cusum", "## Provenance"})
    EXPECT_THAT(md, HasSubstr(section));
  EXPECT_THAT(md, HasSubstr("4 usable runs"));
  EXPECT_THAT(md, HasSubstr(RoverhmGitCommit()));
  EXPECT_THAT(md, HasSubstr("`roverhm detectors`"));
  EXPECT_THAT(md, HasSubstr("--rates 0.5,2"));  // the flags as given: the line reruns the command

  // CSV: one row per detector x operating point (the levels in force and each rate) x faulty
  // group. At the levels in force the adaptive threshold and the CUSUM detect the 8° offset in
  // both runs; the static level (15.5°, calibrated) in neither.
  std::istringstream csv(DetectorsFile(fs::path(out) / "summary.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_THAT(line, HasSubstr("detector,point,scale,false_alarms"));
  int rows = 0;
  std::set<std::string> detectors;
  while (std::getline(csv, line)) {
    ++rows;
    detectors.insert(line.substr(0, line.find(',')));
    EXPECT_THAT(line, HasSubstr(",gyro,2,")) << line;
    if (line.find(",calibrated,") != std::string::npos) {
      EXPECT_THAT(line, HasSubstr(line.rfind("static", 0) == 0 ? ",gyro,2,0,0," : ",gyro,2,2,1,")) << line;
    }
  }
  EXPECT_EQ(rows, 3 * 3);
  EXPECT_EQ(detectors, (std::set<std::string>{"adaptive", "static", "cusum"}));

  // An existing report is kept without --force; a bad rate is refused before anything is written.
  EXPECT_EQ(RunDetectors(study + " --quiet --out " + out), kExitRefused);
  const std::string bad_out = Path("bad");
  EXPECT_EQ(RunDetectors(study + " --rates 0 --quiet --out " + bad_out), kExitBadInput);
  EXPECT_FALSE(fs::exists(bad_out));
}

}  // namespace
}  // namespace roverhm
