// `roverhm detectability` as a process on a tiny study with --quick: it writes the map, refuses
// to overwrite it without --force (exit 3), resumes without re-running anything, and refuses
// a bad study file (exit 1) naming the file and key.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "studies/io/exit_codes.h"
#include "tests/cli/provenance_expect.h"
#include "tests/cli/roverhm_path.h"
#include "tests/scratch_dir.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

using cli_test::kRoverhm;

// One setting, one fault with a magnitude and motor failure; --quick: 1 run per evaluation
// and 1 bisection step, so a handful of 4.2 s missions.
const char* kDetectabilityStudy = R"(seed: 11
runs: 3
quick_runs: 1
quick_bisection_steps: 1
windows_s: [0.5, 1]
onsets_s: [3]
missions: [straight]
roughness_m: [0.2]
faults:
  - {type: gyro-offset, bracket: [0.5, 30]}
  - {type: motor-failure, wheel: rear-right}
)";

struct DetectabilityOutcome {
  int code = -1;
  std::string out;  // stdout and stderr
};

DetectabilityOutcome Roverhm(const std::string& args) {
  DetectabilityOutcome o;
  FILE* pipe = ::popen((kRoverhm + " " + args + " 2>&1").c_str(), "r");
  if (!pipe) return o;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) o.out.append(buffer, n);
  const int status = ::pclose(pipe);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class DetectabilityCli : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::temp_directory_path() / ("roverhm_detectability_cli_" + std::string(info.name()) + "_" +
                                        std::to_string(::getpid()));
  }
};

TEST_F(DetectabilityCli, QuickRunWritesTheMapRefusesOverwriteAndResumes) {
  const std::string study = Path("tiny.yaml");
  std::ofstream(study) << kDetectabilityStudy;
  const std::string out = Path("map");
  const std::string args = "detectability " + study + " --quick --threads 2 --out " + out;
  const DetectabilityOutcome first = Roverhm(args);
  ASSERT_EQ(first.code, kExitDone) << first.out;
  for (const char* f : {"study.sqlite", "summary.md", "summary.csv", "summary.json", "map_gyro-offset.gp",
                        "map_gyro-offset.dat", "map_motor-failure.gp"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const std::string md = Read(fs::path(out) / "summary.md");
  EXPECT_NE(md.find("* gyro-offset (adaptive alarms"), std::string::npos) << md;
  EXPECT_NE(md.find("## Provenance"), std::string::npos) << md;
  ExpectProvenance(nlohmann::json::parse(Read(fs::path(out) / "summary.json"))["provenance"], "detectability",
                   {{"study", "tiny.yaml"}, {"flags", "--quick --threads 2 --out " + out}}, "detectability");
  EXPECT_NE(md.find("* motor-failure (static alarms, rear-right wheel"), std::string::npos) << md;
  EXPECT_NE(md.find("within 0.5 s:"), std::string::npos);
  EXPECT_NE(first.out.find("gyro-offset (adaptive alarms"), std::string::npos) << first.out;
  const std::string csv = Read(fs::path(out) / "summary.csv");
  EXPECT_EQ(csv.rfind("fault,unit,wheel,mission,onset_s", 0), 0u);
  // 2 faults x 1 setting x 2 families x 2 windows rows + the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);

  const DetectabilityOutcome refused = Roverhm(args);
  EXPECT_EQ(refused.code, kExitRefused) << refused.out;
  EXPECT_NE(refused.out.find("already holds a study"), std::string::npos) << refused.out;

  const DetectabilityOutcome resumed = Roverhm(args + " --resume --quiet");
  ASSERT_EQ(resumed.code, kExitDone) << resumed.out;
  EXPECT_EQ(resumed.out.find("runs in "), std::string::npos) << "a complete store re-ran runs:\n" << resumed.out;
  EXPECT_EQ(Read(fs::path(out) / "summary.csv"), csv);

  const DetectabilityOutcome both = Roverhm(args + " --resume --force");
  EXPECT_EQ(both.code, kExitBadInput) << both.out;
  const DetectabilityOutcome report = Roverhm(args + " --report-only --quiet");
  EXPECT_EQ(report.code, kExitDone) << report.out;
  EXPECT_EQ(Read(fs::path(out) / "summary.csv"), csv);
}

TEST_F(DetectabilityCli, BadStudyIsBadInputNamingFileAndKey) {
  const std::string study = Path("bad.yaml");
  std::string text = kDetectabilityStudy;
  text.replace(text.find("[0.5, 30]"), 9, "[30, 0.5]");
  std::ofstream(study) << text;
  const DetectabilityOutcome o = Roverhm("detectability " + study + " --quick --out " + Path("never"));
  EXPECT_EQ(o.code, kExitBadInput) << o.out;
  EXPECT_NE(o.out.find("bad.yaml:"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("faults[0].bracket"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(Path("never") + "/study.sqlite"));
}

}  // namespace
}  // namespace roverhm
