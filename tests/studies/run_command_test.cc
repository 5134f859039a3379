// The `run` layer: configuration files and flags, output directories, summary.json contents, and
// the printed report (verdict table, run-end vocabulary).
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "mission/run_config.h"
#include "studies/io/yaml_json.h"
#include "studies/run/run_flags.h"
#include "studies/run/run_outputs.h"
#include "studies/run/run_report.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path p = fs::path(ROVERHM_BINARY_DIR) / "studies_test_tmp" / name;
  fs::create_directories(p.parent_path());
  return p.string();
}

std::string WriteRunFile(const std::string& name, const std::string& text) {
  const std::string p = TempPath(name);
  std::ofstream(p) << text;
  return p;
}

std::string ConfigError(const std::string& yaml) {
  const std::string path = WriteRunFile("cfg.yaml", yaml);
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
  EXPECT_NE(e2.find("dense|klu"), std::string::npos) << e2;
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
  const RunConfig back = LoadRunConfig(WriteRunFile("roundtrip.yaml", text));
  EXPECT_EQ(WriteRunConfig(back), text);
  EXPECT_EQ(back.faults.size(), 1u);
  EXPECT_EQ(back.faults[0].wheel, Wheel::kMiddleRight);
  EXPECT_TRUE(back.monitor == c.monitor);
}

TEST(RunFlags, FlagsOverrideTheConfigFile) {
  RunFlags flags;
  flags.config_paths = {WriteRunFile("base.yaml", "seed: 3\nmission: {kind: serpentine}\n")};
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
  const std::string file = WriteRunFile("a_file", "x");
  EXPECT_THROW(PrepareOutputDirectory(file + "/sub", false), std::invalid_argument);  // a bad --out: exit 1
  EXPECT_THROW(PrepareOutputDirectory("/proc/roverhm_cannot_write_here", false), std::invalid_argument);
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
  const nlohmann::json j = SummaryJson(r, c, Provenance{});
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
  // The configuration is written resolved: the default σ_a of the observer-referenced vitals.
  EXPECT_EQ(j["config"]["monitor"]["vitals"]["sigma_accel"], VitalParams{}.sigma_accel);
  EXPECT_EQ(j["config"]["preset"], "default");
  EXPECT_EQ(j["config"]["scoring"]["detection"]["window_s"], DetectionParams{}.window_s);
  // Every channel, every family of several channels and "any"; the isolation object.
  for (int ch = 0; ch < kResidualChannelCount; ++ch)
    for (const char* kind : {"adaptive", "static"})
      EXPECT_TRUE(j["detection"][ChannelName(ch)][kind].contains("first_alarm_s")) << ChannelName(ch) << " " << kind;
  for (const char* family : {"wheel_speed", "motor_current", "effort", "any"})
    EXPECT_TRUE(j["detection"][family]["adaptive"].contains("false_alarm")) << family;
  EXPECT_NEAR(j["detection"]["any"]["adaptive"]["first_alarm_s"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(j["isolation"]["fault"], "gyro-offset");
  EXPECT_TRUE(j["isolation"]["wheel"].is_null());
  EXPECT_TRUE(j["isolation"]["side"].is_null());
  EXPECT_NEAR(j["isolation"]["time_s"].get<double>(), 3.0, 1e-9);
  // The final decision above; the first and every decision beside it, each with its time.
  ASSERT_TRUE(j["isolation"]["decisions"].is_array());
  ASSERT_GE(j["isolation"]["decisions"].size(), 1u);
  EXPECT_EQ(j["isolation"]["revisions"].get<int>() + 1, static_cast<int>(j["isolation"]["decisions"].size()));
  EXPECT_EQ(j["isolation"]["first"], j["isolation"]["decisions"][0]);
  EXPECT_EQ(j["isolation"]["first"]["fault"], "gyro-offset");
  EXPECT_NEAR(j["isolation"]["first"]["decided_s"].get<double>(),
              3.0 + IsolationParams{}.window_s, 1e-9);  // t_a + window_s
  EXPECT_EQ(j["isolation"]["first"]["row"], 4);
  EXPECT_THAT(j["isolation"]["first"]["evidence"].get<std::string>(), ::testing::HasSubstr("heading z = "));
}

using ::testing::HasSubstr;
using ::testing::Not;

// The table row of `residual` / `kind` ("heading", "adaptive"), or "" if absent.
std::string Row(const std::string& table, const std::string& residual, const std::string& kind) {
  size_t at = 0;
  while ((at = table.find("\n  " + residual, at)) != std::string::npos) {
    const size_t end = table.find('\n', at + 1);
    const std::string line = table.substr(at + 1, end - at - 1);
    if (line.find(" " + kind + " ") != std::string::npos) return line;
    at = end;
  }
  return "";
}

// A detection scored by EvaluateDetection from a 0.1 s alarm series with alarms at `alarm_s`.
DetectionResult Scored(std::optional<double> onset_s, const std::vector<double>& alarm_s, double window_s) {
  std::vector<double> t;
  std::vector<bool> a;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.1 * i);
    bool on = false;
    for (double s : alarm_s) on = on || std::abs(t.back() - s) < 1e-9;
    a.push_back(on);
  }
  DetectionParams p;
  p.window_s = window_s;
  return EvaluateDetection(t, a, std::vector<bool>(t.size(), true), onset_s, p);
}

TEST(RunReport, VerdictTableSaysMissedDetectedAndFalseAlarm) {
  // The fault at 15 s, the first alarm at 71.8 s: 56.8 s after the onset, beyond the 10 s window.
  ResidualDetection heading{Scored(15.0, {71.8}, 10.0), Scored(15.0, {15.4}, 10.0)};
  ResidualDetection velocity{Scored(15.0, {3.0, 16.0}, 10.0), Scored(15.0, {}, 10.0)};
  FaultSpec f;
  f.type = FaultType::kMotorFailure;
  f.onset_s = 15.0;
  const std::string table = FormatDetectionTable({f}, 15.0, 10.0, {{"heading", heading}, {"velocity", velocity}});
  EXPECT_THAT(table, HasSubstr("fault: motor-failure, front-left wheel, onset 15.00 s")) << table;
  EXPECT_THAT(table, HasSubstr("[15.00 s, 25.00 s]")) << table;
  EXPECT_THAT(Row(table, "heading", "adaptive"), HasSubstr("missed")) << table;
  EXPECT_THAT(Row(table, "heading", "adaptive"), HasSubstr("71.80 s")) << table;
  EXPECT_THAT(Row(table, "heading", "adaptive"), HasSubstr("56.80 s (after the window)")) << table;
  EXPECT_THAT(Row(table, "heading", "static"), HasSubstr("detected")) << table;
  EXPECT_THAT(Row(table, "heading", "static"), HasSubstr("0.40 s")) << table;
  // An alarm at 3 s, before the 15 s onset, then one at 16 s: a false alarm, not a detection.
  EXPECT_THAT(Row(table, "velocity", "adaptive"), HasSubstr("false alarm")) << table;
  EXPECT_THAT(Row(table, "velocity", "adaptive"), Not(HasSubstr("detected"))) << table;
  EXPECT_THAT(Row(table, "velocity", "adaptive"), HasSubstr("not scored")) << table;
  EXPECT_EQ(BriefVerdict(velocity.adaptive), "false alarm at 3.00 s (before the onset)");
  EXPECT_EQ(BriefVerdict(heading.fixed), "detected, delay 0.40 s");
  EXPECT_THAT(Row(table, "velocity", "static"), HasSubstr("missed")) << table;
  EXPECT_EQ(BriefVerdict(heading.adaptive), "missed, first alarm 56.80 s after the onset");
  EXPECT_EQ(BriefVerdict(velocity.fixed), "missed");

  // Fault-free: an alarm is a false alarm, none is "no alarm".
  ResidualDetection quiet{Scored(std::nullopt, {}, 10.0), Scored(std::nullopt, {42.0}, 10.0)};
  const std::string free_table = FormatDetectionTable({}, std::nullopt, 10.0, {{"heading", quiet}});
  EXPECT_THAT(free_table, HasSubstr("fault: none (fault-free run)")) << free_table;
  EXPECT_THAT(Row(free_table, "heading", "adaptive"), HasSubstr("no alarm")) << free_table;
  EXPECT_THAT(Row(free_table, "heading", "static"), HasSubstr("false alarm")) << free_table;
  EXPECT_EQ(BriefVerdict(quiet.fixed), "false alarm at 42.00 s");
  // Further residuals are further rows.
  const std::string more = FormatDetectionTable({}, std::nullopt, 10.0,
                                                {{"heading", quiet}, {"velocity", quiet}, {"wheel_fl", quiet}});
  EXPECT_THAT(Row(more, "wheel_fl", "static"), HasSubstr("false alarm")) << more;
}

TEST(RunReport, PrintedVerdictOfRealRuns) {
  // A 0.01° gyro offset at 2 s is far below every threshold: missed.
  RunConfig c;
  c.mission.duration_s = 5.0;
  FaultSpec f;
  f.type = FaultType::kGyroOffset;
  f.onset_s = 2.0;
  f.magnitude = DegToRad(0.01);
  c.faults = {f};
  c.scoring.detection.window_s = 2.0;
  const RunResult missed = RunMission(c);
  ASSERT_TRUE(missed.monitored);
  const std::string t1 = FormatDetectionTable(c.faults, missed.fault_onset_s, 2.0, {{"heading", missed.heading()}});
  EXPECT_THAT(Row(t1, "heading", "adaptive"), HasSubstr("missed")) << t1;
  EXPECT_THAT(t1, HasSubstr("gyro-offset 0.01 deg, onset 2.00 s")) << t1;
  // Fault-free with a static level of 1e-9 m/s: the velocity residual's noise crosses it.
  RunConfig ff;
  ff.mission.duration_s = 3.0;
  ff.monitor.velocity_static.level = 1e-9;
  const RunResult alarmed = RunMission(ff);
  const std::string t2 = FormatDetectionTable(ff.faults, alarmed.fault_onset_s, 10.0, {{"velocity", alarmed.velocity()}});
  EXPECT_THAT(Row(t2, "velocity", "static"), HasSubstr("false alarm")) << t2;
  // The mission ran out of time: "time limit", not "completed".
  const RunEnd end = DescribeRunEnd(alarmed);
  EXPECT_EQ(end.word, "time limit") << end.Text();
  EXPECT_THAT(end.detail, HasSubstr("3.00 s"));
}

TEST(RunReport, RunEndVocabulary) {
  RunResult r;
  r.outcome.completed = true;
  r.outcome.completion_time_s = 71.84;
  r.report.status = HybridStatus::kStoppedBySystem;
  r.report.message = "mission complete";
  EXPECT_EQ(DescribeRunEnd(r).Text(), "completed (every waypoint reached at 71.84 s)");
  r = RunResult{};
  r.report.status = HybridStatus::kStoppedByRoot;
  r.report.t_end_s = 12.5;
  r.outcome.stop_reason = "tip-over (roll)";
  EXPECT_EQ(DescribeRunEnd(r).Text(), "stopped (tip-over (roll) at t = 12.50 s)");
  r = RunResult{};
  r.report.status = HybridStatus::kSolverFailure;
  r.report.message = "CV_CONV_FAILURE at t = 3.2 s";
  EXPECT_EQ(DescribeRunEnd(r).Text(), "solver failure (CV_CONV_FAILURE at t = 3.2 s)");
  r = RunResult{};
  r.report.status = HybridStatus::kCompleted;  // the integrator reached t_final ...
  r.report.t_end_s = 120.0;
  r.report.message = "reached t_final";
  EXPECT_EQ(DescribeRunEnd(r).word, "time limit");  // ... which is not a completed mission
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
