// How configurations layer for `run`/`simulate` (files in order, then flags) and for studies
// (base, top-level config, group config, --config overlay, sampled values), and the inputs the
// layers refuse: contradictory flags, seeds outside 0 .. 2^64-1, empty values, onsets after
// the end of the mission, study bases that are not regular files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "studies/montecarlo/run_record.h"
#include "studies/montecarlo/study_options.h"
#include "studies/montecarlo/study_spec.h"
#include "studies/run/run_flags.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path Dir() {
  const fs::path d = fs::temp_directory_path() / ("roverhm_layers_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string WriteLayerFile(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A rover file with a waypoint mission and a fault (the README's example).
const char* kRoverFile =
    "mission: {kind: waypoints, waypoints: [[5, 0], [5, 5]], duration_s: 90}\n"
    "faults:\n  - {type: motor-degradation, onset_s: 15, magnitude: 0.4, wheel: middle-right}\n";

// --- run / simulate -----------------------------------------------------------------------------

TEST(RunFlagsLayers, AFlagChangesOnlyTheFieldItNames) {
  RunFlags flags;
  flags.config_paths = {WriteLayerFile("rover.yaml", kRoverFile)};
  flags.fault = "motor-degradation";
  flags.fault_magnitude = 0.7;
  RunConfig c = flags.Resolve();
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].magnitude, 0.7);
  EXPECT_EQ(c.faults[0].onset_s, 15);                  // the file's, not the flag default 5
  EXPECT_EQ(c.faults[0].wheel, Wheel::kMiddleRight);   // the file's, not front-left
  EXPECT_EQ(c.mission.waypoints.size(), 2u);
  // Another type keeps onset and wheel, and takes that type's default magnitude.
  flags.fault = "friction";
  flags.fault_magnitude.reset();
  c = flags.Resolve();
  EXPECT_EQ(c.faults[0].type, FaultType::kFriction);
  EXPECT_EQ(c.faults[0].magnitude, 1.0);
  EXPECT_EQ(c.faults[0].onset_s, 15);
  EXPECT_EQ(c.faults[0].wheel, Wheel::kMiddleRight);
  // Only the onset.
  RunFlags onset;
  onset.config_paths = flags.config_paths;
  onset.fault_onset_s = 20;
  c = onset.Resolve();
  EXPECT_EQ(c.faults[0].type, FaultType::kMotorDegradation);
  EXPECT_EQ(c.faults[0].magnitude, 0.4);
  EXPECT_EQ(c.faults[0].onset_s, 20);
  // Without any config, --fault creates the fault with the documented defaults.
  RunFlags fresh;
  fresh.fault = "gyro-offset";
  c = fresh.Resolve();
  EXPECT_EQ(c.faults[0].onset_s, 5);
  EXPECT_NEAR(c.faults[0].magnitude, DegToRad(10.0), 1e-15);
  RunFlags none;
  none.config_paths = flags.config_paths;
  none.fault = "none";
  EXPECT_TRUE(none.Resolve().faults.empty());
}

TEST(RunFlagsLayers, SeveralConfigFilesApplyInOrder) {
  RunFlags flags;
  flags.config_paths = {WriteLayerFile("a.yaml", "seed: 3\n" + std::string(kRoverFile)),
                        WriteLayerFile("b.yaml", "seed: 4\nmonitor: {velocity_threshold: {c: 0.015}}\n"
                                            "faults: [{type: gyro-drift, onset_s: 30}]\n")};
  flags.duration_s = 40;
  RunConfig c = flags.Resolve();
  EXPECT_EQ(c.seed, 4u);                              // b over a
  EXPECT_EQ(c.mission.kind, MissionKind::kWaypoints);  // a's, b does not name it
  EXPECT_EQ(c.mission.waypoints.size(), 2u);
  EXPECT_EQ(c.mission.duration_s, 40);                // the flag over both
  EXPECT_EQ(c.monitor.velocity_threshold.c, 0.015);
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].type, FaultType::kGyroDrift);
  std::swap(flags.config_paths[0], flags.config_paths[1]);
  c = flags.Resolve();
  EXPECT_EQ(c.seed, 3u);
  EXPECT_EQ(c.faults[0].type, FaultType::kMotorDegradation);
  // An intermediate file may leave the configuration incomplete; the result is checked.
  flags.config_paths = {WriteLayerFile("short.yaml", "mission: {duration_s: 10}\nfaults: [{type: gyro-offset, onset_s: 20}]\n")};
  flags.duration_s.reset();
  EXPECT_THAT(ErrorOf([&] { flags.Resolve(); }), HasSubstr("faults[0].onset_s = 20 is at or after the end"));
  flags.duration_s = 30;
  EXPECT_NO_THROW(flags.Resolve());
}

TEST(RunFlagsLayers, ContradictoryFlagsAreRefused) {
  auto error = [](RunFlags f) { return ErrorOf([&] { f.Resolve(); }); };
  RunFlags f;
  f.fault = "gyro-offset";
  f.fault_wheel = "rear-left";
  EXPECT_THAT(error(f), HasSubstr("--fault-wheel rear-left: gyro-offset is a sensor fault and has no wheel"));
  f = RunFlags{};
  f.fault = "none";
  f.fault_magnitude = 0.5;
  EXPECT_THAT(error(f), HasSubstr("--fault-magnitude 0.5: with --fault none"));
  f = RunFlags{};
  f.fault = "motor-failure";
  f.fault_magnitude = 0.5;
  EXPECT_THAT(error(f), HasSubstr("--fault-magnitude 0.5: motor-failure has no magnitude"));
  f = RunFlags{};
  f.fault_onset_s = 3;
  EXPECT_THAT(error(f), HasSubstr("--fault-onset 3: without a fault"));
  f = RunFlags{};
  f.fault = "motor-degradation";
  f.fault_magnitude = 1.5;
  EXPECT_THAT(error(f), HasSubstr("--fault-magnitude 1.5: faults[0].magnitude = 1.5 is invalid"));
  // The file's gyro fault counts too.
  f = RunFlags{};
  f.config_paths = {WriteLayerFile("gyro.yaml", "faults: [{type: gyro-offset, magnitude_deg: 5}]\n")};
  f.fault_wheel = "rear-left";
  EXPECT_THAT(error(f), HasSubstr("gyro-offset is a sensor fault"));
  f = RunFlags{};
  f.fault = "gyro-drift";
  f.fault_onset_s = 70;  // the straight mission lasts 60 s
  EXPECT_THAT(error(f), HasSubstr("faults[0].onset_s = 70 is at or after the end of the mission"));
}

// Parses `args` (after the subcommand) like the roverhm executable; returns CLI11's message.
std::string ParseError(const std::vector<std::string>& args, RunFlags& flags) {
  CLI::App app;
  flags.Register(&app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(RunFlagsLayers, CommandLineValuesAreChecked) {
  RunFlags f;
  EXPECT_THAT(ParseError({"--duration", ""}, f), HasSubstr("empty value"));
  EXPECT_THAT(ParseError({"--rtol", ""}, f), HasSubstr("empty value"));
  EXPECT_THAT(ParseError({"--seed", "-1"}, f), HasSubstr("'-1' is not an integer in 0 .. 18446744073709551615"));
  EXPECT_THAT(ParseError({"--seed", "18446744073709551616"}, f), HasSubstr("is not an integer"));
  EXPECT_THAT(ParseError({"--seed", "2.5"}, f), HasSubstr("is not an integer"));
  EXPECT_THAT(ParseError({"--seed", ""}, f), HasSubstr("empty value"));
  RunFlags ok;
  EXPECT_EQ(ParseError({"--seed", "18446744073709551615"}, ok), "");
  EXPECT_EQ(ok.Resolve().seed, std::numeric_limits<uint64_t>::max());
  RunFlags files;
  const std::string a = WriteLayerFile("pa.yaml", "seed: 5\n"), b = WriteLayerFile("pb.yaml", "seed: 6\n");
  EXPECT_EQ(ParseError({a, b}, files), "");
  EXPECT_EQ(files.config_paths, (std::vector<std::string>{a, b}));
  EXPECT_EQ(files.Resolve().seed, 6u);
  RunFlags dev;
  EXPECT_EQ(ParseError({"/dev/zero"}, dev), "");  // CLI11 lets a device through ...
  EXPECT_THAT(ErrorOf([&] { dev.Resolve(); }), HasSubstr("/dev/zero: is not a regular file"));  // ... we do not
}

// --- studies -----------------------------------------------------------------------------------

StudySpec Study(const std::string& name, const std::string& text) {
  const std::string path = WriteLayerFile(name, text);
  return LoadStudySpec(path);
}

TEST(StudyLayers, OverlaysOverAWaypointBaseKeepItsMission) {
  WriteLayerFile("my_rover.yaml", kRoverFile);
  const StudySpec s = Study("wp_study.yaml",
                            "base: my_rover.yaml\ngroups:\n  - {name: nominal, runs: 1, config: {}}\n"
                            "  - {name: faulty, runs: 1, config: {faults: [{type: gyro-offset}]}}\n");
  ASSERT_EQ(s.groups[0].config.mission.waypoints.size(), 2u);
  EXPECT_EQ(s.groups[0].config.mission.kind, MissionKind::kWaypoints);
  StudySpec t = s;
  ApplyConfigFile(t, WriteLayerFile("calibration.yaml", "monitor: {velocity_threshold: {c: 0.015}}\n"));
  for (const StudyGroup& g : t.groups) {
    EXPECT_EQ(g.config.mission.kind, MissionKind::kWaypoints) << g.name;
    EXPECT_EQ(g.config.mission.waypoints.size(), 2u) << g.name;
    EXPECT_EQ(g.config.monitor.velocity_threshold.c, 0.015) << g.name;
  }
  EXPECT_EQ(t.groups[1].config.faults[0].type, FaultType::kGyroOffset);  // overlay names no faults
}

// Precedence: base < top-level config < group config < --config overlay < vary.
TEST(StudyLayers, PrecedenceOfBaseTopGroupOverlayAndVary) {
  WriteLayerFile("prec_base.yaml", "seed: 1\nmission: {kind: waypoints, waypoints: [[4, 0]], duration_s: 50}\n"
                              "guidance: {cruise_speed_m_s: 0.2}\nrover: {mass_kg: 10}\n");
  StudySpec s = Study("prec.yaml",
                      "seed: 9\nbase: prec_base.yaml\n"
                      "config: {guidance: {cruise_speed_m_s: 0.21, lookahead_m: 2}, rover: {mass_kg: 11}}\n"
                      "groups:\n  - name: g\n    runs: 2\n"
                      "    config: {guidance: {cruise_speed_m_s: 0.22}, rover: {mass_kg: 12}}\n"
                      "    vary: {rover.peak_friction_coefficient: 0.55}\n");
  ApplyConfigFile(s, WriteLayerFile("prec_overlay.yaml", "rover: {mass_kg: 13, peak_friction_coefficient: 0.4}\n"));
  const StudyRun r = MakeStudyRun(s, 1);
  EXPECT_EQ(r.config.mission.waypoints.size(), 1u);                // base
  EXPECT_EQ(r.config.guidance.lookahead_m, 2);                     // top-level config over base
  EXPECT_EQ(r.config.guidance.cruise_speed_m_s, 0.22);             // group over top-level
  EXPECT_EQ(r.config.rover.body.mass_kg, 13);                      // overlay over group
  EXPECT_EQ(r.config.rover.traction.peak_friction_coefficient, 0.55);  // vary over overlay
  EXPECT_EQ(r.config.seed, 9u);                                    // the study seed
}

TEST(StudyLayers, FaultFreeGroupsStayFaultFreeUnderAFaultyOverlay) {
  StudySpec s = Study("ff.yaml",
                      "seed: 3\ngroups:\n  - {name: none, runs: 1}\n"
                      "  - {name: explicit-none, runs: 1, config: {faults: []}}\n"
                      "  - name: gyro\n    runs: 1\n    config: {faults: [{type: gyro-offset}]}\n"
                      "    vary: {'faults[0].onset_s': {uniform: [5, 10]}}\n"
                      "  - name: sampled-type\n    runs: 1\n    vary: {'faults[0].type': {choice: [none, motor-failure]}}\n");
  EXPECT_TRUE(s.groups[0].FaultFree());
  EXPECT_TRUE(s.groups[1].FaultFree());
  EXPECT_FALSE(s.groups[2].FaultFree());
  EXPECT_FALSE(s.groups[3].FaultFree());
  ApplyConfigFile(s, WriteLayerFile("faulty_rover.yaml", kRoverFile));
  for (uint64_t g : {0, 1}) {
    const StudyRun r = MakeStudyRun(s, g * kRunsPerGroupStride);
    EXPECT_EQ(r.config.FirstFault(), nullptr) << r.group;
    EXPECT_EQ(r.config.mission.kind, MissionKind::kWaypoints) << r.group;  // the rest of the overlay applies
  }
  // The faulty group takes the overlay's fault, with its sampled onset on top.
  const StudyRun gyro = MakeStudyRun(s, 2 * kRunsPerGroupStride);
  ASSERT_NE(gyro.config.FirstFault(), nullptr);
  EXPECT_EQ(gyro.config.faults[0].type, FaultType::kMotorDegradation);
  EXPECT_EQ(gyro.config.faults[0].wheel, Wheel::kMiddleRight);
  EXPECT_GE(gyro.config.faults[0].onset_s, 5);
  EXPECT_LE(gyro.config.faults[0].onset_s, 10);
}

TEST(StudyLayers, AnOverlayThatMakesAGroupInvalidNamesItsKeyAndTheGroup) {
  StudySpec s = Study("ov.yaml", "seed: 3\ngroups:\n  - {name: g, runs: 1, config: {faults: [{type: gyro-offset}]}}\n");
  const std::string overlay = WriteLayerFile("short_overlay.yaml", "seed: 1\nmission:\n  duration_s: 4\n");
  EXPECT_THAT(ErrorOf([&] { ApplyConfigFile(s, overlay); }),
              HasSubstr("short_overlay.yaml:1:1: faults[0].onset_s = 5 is at or after the end of the mission"));
  EXPECT_THAT(ErrorOf([&] { ApplyConfigFile(s, overlay); }), HasSubstr("group 'g'"));
}

TEST(StudyLayers, StudySelectionAppliesTheOverlay) {
  StudySelection sel;
  sel.study_path = WriteLayerFile("sel.yaml", "seed: 3\ngroups:\n  - {name: none, runs: 4}\n");
  sel.config_path = WriteLayerFile("sel_rover.yaml", kRoverFile);
  sel.quick = true;
  const StudySpec s = sel.Load();
  EXPECT_EQ(s.groups[0].runs, 3);
  EXPECT_TRUE(s.groups[0].config.faults.empty());
  EXPECT_EQ(s.groups[0].config.mission.waypoints.size(), 2u);
}

TEST(StudyLayers, SampledOnsetAfterTheMissionIsAnInvalidRunNotAFailedStudy) {
  const StudySpec s = Study("late.yaml",
                            "seed: 1\nconfig: {mission: {duration_s: 10}}\ngroups:\n"
                            "  - name: late\n    runs: 1\n    config: {faults: [{type: gyro-offset}]}\n"
                            "    vary: {'faults[0].onset_s': 12}\n");
  EXPECT_THAT(ErrorOf([&] { MakeStudyRun(s, 0); }),
              HasSubstr("sampled configuration is invalid: faults[0].onset_s = 12 is at or after the end"));
  const RunRecord rec = ExecuteStudyRun(s, 0, nullptr);
  EXPECT_EQ(rec.status, RunStatus::kInvalidConfiguration);
  EXPECT_THAT(rec.reason, HasSubstr("faults[0].onset_s = 12"));
  // Without a varied onset the group's own configuration is checked when the study is read.
  EXPECT_THAT(ErrorOf([] {
                Study("late_fixed.yaml", "seed: 1\nconfig: {mission: {duration_s: 4}}\ngroups:\n"
                                         "  - {name: g, runs: 1, config: {faults: [{type: gyro-offset}]}}\n");
              }),
              HasSubstr("group 'g': faults[0].onset_s = 5 is at or after the end of the mission"));
}

TEST(StudyFileErrors, NameFileLineColumnAndTheRightKey) {
  const std::string e = ErrorOf([] {
    Study("mag.yaml", "seed: 1\ngroups:\n  - name: g\n    runs: 1\n"
                      "    config: {faults: [{type: motor-degradation, magnitude: 1.5, wheel: rear-left}]}\n");
  });
  EXPECT_THAT(e, HasSubstr("mag.yaml:5:60: groups[0].config.faults[0].magnitude = 1.5 is invalid"));
  EXPECT_THAT(ErrorOf([] { Study("seed.yaml", "seed: -2\ngroups:\n  - {name: g, runs: 1}\n"); }),
              HasSubstr("seed.yaml:1:7: seed: expected an integer in 0 .. 18446744073709551615"));
  EXPECT_THAT(ErrorOf([] {
                Study("dur.yaml", "seed: 1\ngroups:\n  - name: g\n    runs: 1\n    config: {mission: {duration_s: -3}}\n");
              }),
              HasSubstr("dur.yaml:5:36: groups[0].config.mission.duration_s"));
  // base: must be a regular readable file; the error points at the key.
  fs::create_directories(Dir() / "a_dir.yaml");
  EXPECT_THAT(ErrorOf([] { Study("base_dir.yaml", "base: a_dir.yaml\ngroups:\n  - {name: g, runs: 1}\n"); }),
              HasSubstr("base_dir.yaml:1:7: base: "));
  EXPECT_THAT(ErrorOf([] { Study("base_dir.yaml", "base: a_dir.yaml\ngroups:\n  - {name: g, runs: 1}\n"); }),
              HasSubstr("is a directory"));
  EXPECT_THAT(ErrorOf([] { Study("base_dev.yaml", "base: /dev/zero\ngroups:\n  - {name: g, runs: 1}\n"); }),
              HasSubstr("/dev/zero: is not a regular file"));
  EXPECT_THAT(ErrorOf([] { Study("base_missing.yaml", "base: nowhere.yaml\ngroups:\n  - {name: g, runs: 1}\n"); }),
              HasSubstr("no such file"));
  EXPECT_THAT(ErrorOf([] { LoadStudySpec("/dev/zero"); }), HasSubstr("is not a regular file"));
}

}  // namespace
}  // namespace roverhm
