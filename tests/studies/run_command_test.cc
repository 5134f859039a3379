// The `run` layer: configuration files and flags, output directories, summary.json contents.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "mission/run_config.h"
#include "studies/io/yaml_json.h"
#include "studies/run/run_flags.h"
#include "studies/run/run_outputs.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path p = fs::path(ROVERHM_BINARY_DIR) / "studies_test_tmp" / name;
  fs::create_directories(p.parent_path());
  return p.string();
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string p = TempPath(name);
  std::ofstream(p) << text;
  return p;
}

std::string ConfigError(const std::string& yaml) {
  const std::string path = WriteFile("cfg.yaml", yaml);
  try {
    LoadRunConfig(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfigFile, UnknownKeyNamesFileLineAndValidKeys) {
  const std::string e = ConfigError("mission:\n  kind: straight\n  durration_s: 30\n");
  EXPECT_NE(e.find("cfg.yaml:3:3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'durration_s' in mission"), std::string::npos) << e;
  EXPECT_NE(e.find("duration_s"), std::string::npos) << e;  // listed as valid
}

TEST(RunConfigFile, OutOfRangeValueNamesTheFieldAndRange) {
  const std::string e = ConfigError("monitor:\n  vitals:\n    sigma_accel: -1\n");
  EXPECT_NE(e.find("cfg.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("sigma_accel"), std::string::npos) << e;
  const std::string e2 = ConfigError("integrator:\n  linear_solver: lapack\n");
  EXPECT_NE(e2.find("dense|band|klu"), std::string::npos) << e2;
  const std::string e3 = ConfigError("faults:\n  - {type: gyro-ofset, onset_s: 5}\n");
  EXPECT_NE(e3.find("faults[0]"), std::string::npos) << e3;
  EXPECT_NE(e3.find("gyro-offset"), std::string::npos) << e3;
  const std::string e4 = ConfigError("mission: [1, 2\n");
  EXPECT_NE(e4.find("syntax"), std::string::npos) << e4;
}

TEST(RunConfigFile, ResolvedConfigurationRoundTrips) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kSerpentine);
  c.seed = 42;
  FaultSpec f;
  f.type = FaultType::kMotorDegradation;
  f.magnitude = 0.3;
  f.wheel = Wheel::kMiddleRight;
  c.faults = {f};
  c.monitor.heading_threshold.c = 0.05;
  c.integrator.rtol = 3e-5;
  const std::string text = WriteRunConfig(c);
  const RunConfig back = LoadRunConfig(WriteFile("roundtrip.yaml", text));
  EXPECT_EQ(WriteRunConfig(back), text);
  EXPECT_EQ(back.faults.size(), 1u);
  EXPECT_EQ(back.faults[0].wheel, Wheel::kMiddleRight);
  EXPECT_TRUE(back.monitor == c.monitor);
}

TEST(RunFlags, FlagsOverrideTheConfigFile) {
  RunFlags flags;
  flags.config_paths = {WriteFile("base.yaml", "seed: 3\nmission: {kind: serpentine}\n")};
  flags.fault = "gyro-offset";
  flags.fault_magnitude = 12.0;  // degrees on the command line
  flags.fault_onset_s = 7.0;
  flags.duration_s = 20.0;
  const RunConfig c = flags.Resolve();
  EXPECT_EQ(c.seed, 3u);
  EXPECT_EQ(c.mission.kind, MissionKind::kSerpentine);
  EXPECT_EQ(c.mission.duration_s, 20.0);
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_NEAR(c.faults[0].magnitude, DegToRad(12.0), 1e-15);
  EXPECT_EQ(c.faults[0].onset_s, 7.0);
  RunFlags bad;
  bad.fault = "motor-failure";
  bad.fault_wheel = "front-middle";
  EXPECT_THROW(bad.Resolve(), std::invalid_argument);
  RunFlags orphan;
  orphan.fault_onset_s = 3.0;  // no fault to apply it to
  EXPECT_THROW(orphan.Resolve(), std::invalid_argument);
}

TEST(OutputDirectory, RefusesNonEmptyWithoutForceAndUnwritablePaths) {
  const std::string dir = TempPath("out_existing");
  fs::create_directories(dir);
  std::ofstream(dir + "/old.txt") << "x";
  try {
    PrepareOutputDirectory(dir, false);
    FAIL() << "accepted a non-empty directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(PrepareOutputDirectory(dir, true));
  const std::string file = WriteFile("a_file", "x");
  EXPECT_THROW(PrepareOutputDirectory(file + "/sub", false), std::runtime_error);
  EXPECT_THROW(PrepareOutputDirectory("/proc/roverhm_cannot_write_here", false), std::runtime_error);
}

TEST(Summary, CarriesTheRequiredFields) {
  RunConfig c;
  c.mission.duration_s = 6.0;
  FaultSpec f;
  f.type = FaultType::kGyroOffset;
  f.onset_s = 3.0;
  f.magnitude = DegToRad(10.0);
  c.faults = {f};
  const RunResult r = RunMission(c);
  const nlohmann::json j = SummaryJson(r, c);
  EXPECT_FALSE(j["mission"]["completed"].get<bool>());
  EXPECT_NEAR(j["mission"]["time_s"].get<double>(), 6.0, 1e-9);
  const auto& h = j["detection"]["heading"]["adaptive"];
  EXPECT_NEAR(h["first_alarm_s"].get<double>(), 3.0, 1e-9);
  EXPECT_NEAR(h["delay_s"].get<double>(), 0.0, 1e-9);
  EXPECT_FALSE(h["false_alarm"].get<bool>());
  EXPECT_TRUE(j["detection"]["velocity"]["static"]["first_alarm_s"].is_null());
  EXPECT_TRUE(j["detection"]["velocity"]["static"]["delay_s"].is_null());
  for (const char* k : {"steps", "rhs_evals", "jac_evals", "wall_s"}) EXPECT_TRUE(j["solver"].contains(k)) << k;
  EXPECT_TRUE(j["health"].contains("min"));
  EXPECT_TRUE(j["health"].contains("min_time_s"));
  EXPECT_EQ(j["config"]["faults"][0]["type"], "gyro-offset");
  EXPECT_EQ(j["config"]["monitor"]["vitals"]["sigma_accel"], 0.4);
}

TEST(YamlToJson, ConvertsScalarsByType) {
  const nlohmann::json j = YamlToJson("a: 1\nb: 2.5\nc: true\nd: text\ne: [1, x]\nf: \"3\"\n");
  EXPECT_EQ(j["a"], 1);
  EXPECT_EQ(j["b"], 2.5);
  EXPECT_EQ(j["c"], true);
  EXPECT_EQ(j["d"], "text");
  EXPECT_EQ(j["e"][1], "x");
  EXPECT_EQ(j["f"], "3");
}

}  // namespace
}  // namespace roverhm
