// The provenance every output carries (studies/io/provenance.h): the version is the CMake
// project's, the commit is a commit of this repository (or "unknown" outside a checkout), the
// layers keep the order they were added in, the flags layer lists the options as given on the
// command line and in that order, and the JSON and markdown forms hold every field.
#include "studies/io/provenance.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mission/run_config.h"
#include "tests/read_text.h"

namespace roverhm {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(Provenance, VersionIsTheCMakeProjectVersion) {
  const std::string cmake = ReadText(fs::path(ROVERHM_SOURCE_DIR) / "CMakeLists.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(roverhm VERSION ([0-9.]+))")));
  EXPECT_EQ(RoverhmVersion(), m[1].str());
}

TEST(Provenance, CommitIsACommitOfThisRepositoryOrUnknown) {
  const std::string commit = RoverhmGitCommit();
  ASSERT_FALSE(commit.empty());
  if (!fs::exists(fs::path(ROVERHM_SOURCE_DIR) / ".git")) {
    EXPECT_EQ(commit, "unknown") << "a source tree outside git";
    return;
  }
  // `git describe --always --dirty`: HASH, TAG-N-gHASH, either with "-dirty".
  std::smatch m;
  ASSERT_TRUE(std::regex_match(commit, m, std::regex(R"((?:.*-g)?([0-9a-f]{4,40})(-dirty)?)"))) << commit;
  const std::string check = "git -C '" + std::string(ROVERHM_SOURCE_DIR) + "' cat-file -e " + m[1].str() +
                            "^{commit} 2>/dev/null";
  EXPECT_EQ(std::system(check.c_str()), 0) << commit << " is not a commit of " << ROVERHM_SOURCE_DIR;
}

TEST(Provenance, JsonAndMarkdownHoldEveryFieldAndTheLayersInOrder) {
  Provenance p;
  p.command = "montecarlo";
  p.Add("base", "base.yaml");
  p.Add("study", "study.yaml");
  p.Add("overlay", "");  // no --config given: no layer
  p.Add("overlay", "tuned.yaml");
  const nlohmann::json j = p.ToJson();
  EXPECT_EQ(j["roverhm_version"], RoverhmVersion());
  EXPECT_EQ(j["git_commit"], RoverhmGitCommit());
  EXPECT_EQ(j["command"], "montecarlo");
  ASSERT_EQ(j["config_layers"].size(), 3u);
  EXPECT_EQ(j["config_layers"][0], (nlohmann::json{{"kind", "base"}, {"source", "base.yaml"}}));
  EXPECT_EQ(j["config_layers"][2], (nlohmann::json{{"kind", "overlay"}, {"source", "tuned.yaml"}}));
  const std::string md = p.ToMarkdown();
  EXPECT_THAT(md, HasSubstr("## Provenance"));
  EXPECT_THAT(md, HasSubstr(std::string("roverhm ") + RoverhmVersion() + ", commit " + RoverhmGitCommit()));
  EXPECT_THAT(md, HasSubstr("1. base: `base.yaml`\n2. study: `study.yaml`\n3. overlay: `tuned.yaml`\n"));
  EXPECT_THAT(p.ToLine(), HasSubstr("layers: base base.yaml; study study.yaml; overlay tuned.yaml"));
  const Provenance bare{"bench", {}};
  EXPECT_THAT(bare.ToMarkdown(), HasSubstr("(none: the built-in defaults)"));
}

TEST(Provenance, PresetsOfAResolvedConfigAreListedOncePerName) {
  RunConfig a, b;
  ApplyRunConfigPreset("paper", a);
  Provenance p;
  p.AddPresets(a);
  p.AddPresets(a);  // a second group with the same presets adds nothing
  p.AddPresets(b);
  ASSERT_EQ(p.config_layers.size(), 3u);
  EXPECT_EQ(p.config_layers[0], (ConfigLayer{"preset", "paper"}));
  EXPECT_EQ(p.config_layers[1], (ConfigLayer{"rover.preset", "default"}));
  EXPECT_EQ(p.config_layers[2], (ConfigLayer{"preset", "default"}));
}

TEST(Provenance, FlagsAreTheOptionsGivenInTheOrderGivenWithoutPositionals) {
  CLI::App app;
  CLI::App* cmd = app.add_subcommand("run");
  std::vector<std::string> files;
  double onset = 0;
  std::string fault, out;
  std::vector<double> rtols;
  bool force = false;
  cmd->add_option("config", files);
  cmd->add_option("--fault", fault);
  cmd->add_option("--fault-onset", onset);
  cmd->add_option("--out", out);
  cmd->add_option("--rtols", rtols)->delimiter(',');
  cmd->add_flag("--force", force);
  const char* argv[] = {"roverhm", "run", "a.yaml", "--out", "o", "--force", "--fault", "gyro-offset",
                        "b.yaml", "--fault-onset", "5", "--rtols", "1e-3,1e-4"};
  app.parse(static_cast<int>(std::size(argv)), const_cast<char**>(argv));
  Provenance p;
  p.AddFlags(*cmd);
  ASSERT_EQ(p.config_layers.size(), 1u);
  EXPECT_EQ(p.config_layers[0],
            (ConfigLayer{"flags", "--out o --force --fault gyro-offset --fault-onset 5 --rtols 1e-3,1e-4"}));
  Provenance none;
  CLI::App bare;
  CLI::App* sub = bare.add_subcommand("bench");
  const char* argv2[] = {"roverhm", "bench"};
  bare.parse(2, const_cast<char**>(argv2));
  none.AddFlags(*sub);
  EXPECT_TRUE(none.config_layers.empty()) << "no flags given: no layer";
}

}  // namespace
}  // namespace roverhm
