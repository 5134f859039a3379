// The run configuration: one field table behind the reader, the writer and the key list (every
// key with a unit or "1", a range and a meaning); layering of files; the top-level preset; the
// scoring section; old spellings read as the new key with a warning; inputs that would make a
// run meaningless are refused with the key.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <iterator>
#include <limits>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/guidance/angles.h"
#include "mission/run_config.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("roverhm_run_config_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const fs::path p = TempDir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// Reads `text` as one layer over `c` (a file named cfg.yaml).
void ReadLayer(const std::string& text, RunConfig& c, bool complete = true) {
  YamlMap m = YamlMap::LoadString(text, "cfg.yaml");
  ReadRunConfig(m, c, complete);
}

std::string ErrorOf(const std::string& text) {
  try {
    RunConfig c;
    ReadLayer(text, c);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string LoadError(const std::string& path) {
  try {
    LoadRunConfig(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// Dotted paths of every scalar/list leaf of a YAML mapping ("mission.start.x_m"); the items
// of `faults` as "faults[].type".
void Leaves(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string path = (prefix.empty() ? "" : prefix + ".") + kv.first.Scalar();
    if (kv.second.IsMap()) {
      Leaves(kv.second, path, out);
    } else if (path == "faults" && kv.second.IsSequence() && kv.second.size() > 0) {
      Leaves(kv.second[0], "faults[]", out);
    } else {
      out.insert(path);
    }
  }
}

TEST(RunConfigKeys, CommittedKeyListIsTheTable) {
  std::ifstream in(fs::path(ROVERHM_SOURCE_DIR) / "docs" / "config_keys.md");
  ASSERT_TRUE(in) << "docs/config_keys.md missing";
  const std::string committed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(committed, RunConfigKeysMarkdown())
      << "docs/config_keys.md is stale: regenerate with `roverhm run --list-keys > docs/config_keys.md`";
}

// Every key the writer writes is documented and every documented key is written (magnitude_deg,
// an input alias, and keys of absent optionals excepted), so reader, writer and list agree.
TEST(RunConfigKeys, WriterAndKeyListNameTheSameKeys) {
  RunConfig c;
  c.faults.push_back(FaultSpec{});
  c.terrain.dtm.crop_m = TerrainBounds{};
  std::set<std::string> written;
  Leaves(YAML::Load(WriteRunConfig(c)), "", written);
  std::set<std::string> documented;
  for (const ConfigKey& k : RunConfigKeys()) documented.insert(k.path);
  // An input alias, the list rows (written as their items) and the waypoint item keys (written
  // as [x_m, y_m] pairs).
  for (const char* k : {"faults[].magnitude_deg", "faults", "mission.waypoints[].x_m", "mission.waypoints[].y_m"})
    EXPECT_EQ(documented.erase(k), 1u) << k;
  EXPECT_EQ(written, documented);
  for (const char* k : {"integrator.fixed_step_s", "monitor.vitals.sigma_accel", "scoring.detection.window_s",
                        "scoring.isolation.window_s", "faults[].wheel", "seed", "preset"})
    EXPECT_EQ(documented.count(k), 1u) << k;
  for (const char* k : {"monitor.detection.window_s", "monitor.preset"}) EXPECT_EQ(documented.count(k), 0u) << k;
}

// Every key has a meaning; every number a unit ("1" when dimensionless: the table says so
// rather than leaving it blank) and a range; a key whose name ends in a unit has that unit;
// choices list their values. The monitor's keys too (no "see <header>" rows).
TEST(RunConfigKeys, EveryKeyHasAUnitARangeAndAMeaning) {
  const std::vector<ConfigKey> keys = RunConfigKeys();
  const std::pair<const char*, const char*> suffixes[] = {
      {"_s", "s"}, {"_m", "m"}, {"_kg", "kg"}, {"_m_s", "m/s"}, {"_m_s2", "m/s^2"}, {"_rad", "rad"},
      {"_rad_s", "rad/s"}, {"_hz", "Hz"}, {"_A", "A"}, {"_V", "V"}, {"_deg", "deg"}, {"_ohm", "ohm"}, {"_H", "H"}};
  int numbers = 0;
  for (const ConfigKey& k : keys) {
    SCOPED_TRACE(k.path);
    EXPECT_FALSE(k.doc.empty());
    EXPECT_EQ(k.doc.find("see core/"), std::string::npos) << k.doc;
    if (k.type == "number") {
      ++numbers;
      EXPECT_FALSE(k.unit.empty());
      EXPECT_FALSE(k.range.empty());
      // The longest unit suffix of the key's name decides (_m_s before _s); compound units
      // spelled with _per_ (torque_constant_Nm_per_A) are written out in the unit column.
      std::string expected;
      size_t longest = 0;
      for (const auto& [suffix, unit] : suffixes) {
        const std::string sfx = suffix;
        if (k.path.size() > sfx.size() && k.path.compare(k.path.size() - sfx.size(), sfx.size(), sfx) == 0 &&
            sfx.size() > longest) {
          longest = sfx.size();
          expected = unit;
        }
      }
      if (!expected.empty() && k.path.find("_per_") == std::string::npos) {
        EXPECT_EQ(k.unit, expected);
      }
    } else if (k.type == "integer") {
      EXPECT_FALSE(k.range.empty());  // a count or an identifier: dimensionless
    } else if (k.type.find('|') != std::string::npos) {
      EXPECT_EQ(k.unit, "");  // a choice is not a quantity; its type lists the values
    }
  }
  EXPECT_GT(numbers, 100);  // the monitor's numbers are among them
}

TEST(RunConfigKeys, RangesInTheListAreTheRangesTheReaderChecks) {
  int found = 0;
  for (const ConfigKey& k : RunConfigKeys()) {
    if (k.path != "mission.duration_s") continue;
    EXPECT_EQ(k.range, "> 0, <= 1e+07");
    ++found;
  }
  EXPECT_EQ(found, 1);
  EXPECT_THAT(ErrorOf("mission: {duration_s: 2e7}\n"), HasSubstr("cfg.yaml:1:23: mission.duration_s"));
  EXPECT_THAT(ErrorOf("integrator: {fixed_step_s: 0}\n"), HasSubstr("integrator.fixed_step_s"));
}

TEST(RunConfigFile, ResolvedConfigurationRoundTripsWithEveryKey) {
  RunConfig c;
  c.mission = MakeMission(MissionKind::kSerpentine);
  c.seed = std::numeric_limits<uint64_t>::max();
  c.terrain.synthetic.seed = std::numeric_limits<uint64_t>::max() - 1;
  FaultSpec f;
  f.type = FaultType::kMotorDegradation;
  f.magnitude = 0.3;
  f.onset_s = 12.5;
  f.wheel = Wheel::kMiddleRight;
  c.faults = {f};
  c.terrain.dtm.crop_m = TerrainBounds{-1, 2, -3, 4};
  c.monitor.heading_threshold.c = 0.05;
  c.scoring.detection.window_s = 1.5;
  c.scoring.isolation.step_fraction = 1.0 / 3.0;
  c.preset = "paper";  // read first, then every key below it as written
  c.integrator.rtol = 3e-5;
  c.integrator.fixed_step_s = 2e-3;
  const std::string text = WriteRunConfig(c);
  RunConfig back;
  ReadLayer(text, back);
  EXPECT_EQ(WriteRunConfig(back), text);
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.terrain.synthetic.seed, c.terrain.synthetic.seed);
  ASSERT_EQ(back.faults.size(), 1u);
  EXPECT_EQ(back.faults[0].wheel, Wheel::kMiddleRight);
  EXPECT_EQ(back.integrator.fixed_step_s, 2e-3);
  ASSERT_TRUE(back.terrain.dtm.crop_m);
  EXPECT_EQ(back.terrain.dtm.crop_m->y_max_m, 4);
  EXPECT_TRUE(back.monitor == c.monitor);
  EXPECT_TRUE(back.scoring == c.scoring);
  EXPECT_EQ(back.preset, "paper");
  EXPECT_TRUE(back.monitor.actuator_residuals);  // the written key below the preset wins
}

// `preset: paper` is the paper's wiring: the same configuration as the keys in three sections
// it replaces (studies/montecarlo/paper_preset.yaml before: monitor.preset paper,
// navigation.mode raw, observer.follow_waypoints false, observer.knowledge oracle); the keys of its file apply after it
// whatever their place; it leaves scoring and the rest alone; `default` undoes it.
TEST(RunConfigPreset, PaperEqualsTheKeysItReplaces) {
  RunConfig preset, keys;
  ReadLayer("preset: paper\n", preset);
  ReadLayer("monitor: {preset: paper}\nnavigation: {mode: raw}\nobserver: {follow_waypoints: false, knowledge: oracle}\n",
            keys);
  keys.preset = "paper";  // the only difference: which spelling recorded it
  EXPECT_EQ(WriteRunConfig(preset), WriteRunConfig(keys));
  EXPECT_TRUE(preset.monitor == MonitorPreset("paper"));
  EXPECT_EQ(preset.navigation.mode, NavigationMode::kRaw);
  EXPECT_FALSE(preset.observer_follows_waypoints);
  EXPECT_TRUE(preset.observer_knowledge.IsOracle());
  const RunConfig defaults;
  EXPECT_NE(WriteRunConfig(preset), WriteRunConfig(defaults));  // so the equality above can fail
  // A key written before the preset still applies after it; sections it does not own stay.
  RunConfig c;
  ReadLayer("scoring: {detection: {window_s: 1}}\nobserver: {mismatch: {mass_scale: 1.05}}\n", c);
  ReadLayer("monitor: {vitals: {sigma_accel: 0.3}}\npreset: paper\nnavigation: {mode: filtered}\n", c);
  EXPECT_EQ(c.monitor.vitals.sigma_accel, 0.3);
  EXPECT_EQ(c.monitor.vitals.sigma_heading_rate, VitalParams::Paper().sigma_heading_rate);
  EXPECT_EQ(c.navigation.mode, NavigationMode::kFiltered);
  EXPECT_EQ(c.scoring.detection.window_s, 1.0);  // scoring is not the monitor's
  EXPECT_EQ(c.mismatch.mass_scale, 1.05);
  ReadLayer("preset: default\n", c);
  EXPECT_TRUE(c.monitor == HealthMonitorParams{});
  EXPECT_TRUE(c.observer_follows_waypoints);
  EXPECT_FALSE(c.observer_knowledge.IsOracle());
  EXPECT_EQ(c.navigation.mode, NavigationParams{}.mode);
  EXPECT_THAT(ErrorOf("preset: figure\n"), HasSubstr("cfg.yaml:1:9: preset: unknown value 'figure' (allowed: default|paper)"));
}

// Scoring leaves the monitor: scoring.detection.* and scoring.isolation.* are their own section
// with ranges, and a file that gives both spellings of a key gets the new one.
TEST(RunConfigScoring, ScoringIsItsOwnSection) {
  RunConfig c;
  ReadLayer("scoring:\n  detection: {window_s: 2.5, recovery_hold_s: 0}\n  isolation: {locked_fraction: 1}\n", c);
  EXPECT_EQ(c.scoring.detection.window_s, 2.5);
  EXPECT_EQ(c.scoring.detection.recovery_hold_s, 0.0);
  EXPECT_EQ(c.scoring.isolation.locked_fraction, 1.0);
  EXPECT_TRUE(c.monitor == HealthMonitorParams{});  // the monitor is untouched
  EXPECT_THAT(ErrorOf("scoring: {detection: {window_s: 0}}\n"), HasSubstr("cfg.yaml:1:33: scoring.detection.window_s"));
  EXPECT_THAT(ErrorOf("scoring: {isolation: {step_fraction: 1.5}}\n"), HasSubstr("scoring.isolation.step_fraction"));
  EXPECT_THAT(ErrorOf("scoring: {detektion: {}}\n"), HasSubstr("unknown key 'detektion' in scoring"));
  RunConfig both;
  ReadLayer("monitor: {detection: {window_s: 3}}\nscoring: {detection: {window_s: 4}}\n", both);
  EXPECT_EQ(both.scoring.detection.window_s, 4.0);
  // Validate in code names the key as a file would.
  RunConfig bad;
  bad.scoring.isolation.window_s = -1;
  EXPECT_THAT([&] {
    try {
      bad.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), HasSubstr("scoring.isolation.window_s = -1"));
}

// Every old spelling is read as its new key, with one warning on stderr that names the new key
// (the old files in results/ keep working).
TEST(RunConfigRenamedKeys, OldSpellingsReadAsTheNewKeyWithAWarning) {
  const std::vector<RenamedKey> renamed = RunConfigRenamedKeys();
  EXPECT_EQ(renamed.size(), 1u + 4u + 4u);  // monitor.preset, detection, isolation
  for (const RenamedKey& r : renamed) {
    if (r.old_key == "monitor.preset") continue;  // below: it is not a plain rename
    SCOPED_TRACE(r.old_key);
    const std::string leaf = r.old_key.substr(r.old_key.rfind('.') + 1);
    const std::string section = r.old_key.substr(r.old_key.find('.') + 1, r.old_key.rfind('.') - r.old_key.find('.') - 1);
    const std::string value = leaf == "window_s" ? "3.25" : leaf == "revision_ratio" ? "2.5" : "0.75";  // in range
    RunConfig old_c, new_c;
    testing::internal::CaptureStderr();
    ReadLayer("monitor:\n  " + section + ":\n    " + leaf + ": " + value + "\n", old_c);
    const std::string err = testing::internal::GetCapturedStderr();
    ReadLayer("scoring:\n  " + section + ":\n    " + leaf + ": " + value + "\n", new_c);
    EXPECT_TRUE(old_c.scoring == new_c.scoring);
    EXPECT_FALSE(new_c.scoring == ScoringParams{});  // the value arrived
    const std::vector<std::string> warned = RenamedKeysWarned();
    EXPECT_NE(std::find(warned.begin(), warned.end(), r.old_key), warned.end());
    // The first reading in this process printed the warning at the value's position.
    if (!err.empty()) {
      EXPECT_THAT(err, HasSubstr("cfg.yaml:3:" + std::to_string(7 + leaf.size()) + ": warning: " + r.old_key +
                                 " is an old spelling; use " + r.new_key));
    }
  }
  // monitor.preset: its old effect (the monitor section only), and the warning says so.
  RunConfig c;
  ReadLayer("monitor: {preset: paper}\n", c);
  EXPECT_TRUE(c.monitor == MonitorPreset("paper"));
  EXPECT_EQ(c.navigation.mode, NavigationParams{}.mode);
  EXPECT_EQ(c.preset, "default");
  // The committed calibration and tuning files use the old layout and still read.
  for (const char* file : {"results/calibration/calibration.yaml", "results/tuning/tuned.yaml"})
    EXPECT_NO_THROW(LoadRunConfig((fs::path(ROVERHM_SOURCE_DIR) / file).string())) << file;
  // The key list documents them.
  EXPECT_THAT(RunConfigKeysMarkdown(), HasSubstr("| `monitor.detection.window_s` | `scoring.detection.window_s` |"));
}

// The warning is printed once per key and process, with the file position of the first reading.
// (ctest runs each test in its own process; run together, an earlier test may have warned.)
TEST(RunConfigRenamedKeys, WarningIsPrintedOncePerKey) {
  const std::vector<std::string> before = RenamedKeysWarned();
  const bool warned = std::find(before.begin(), before.end(), "monitor.isolation.step_fraction") != before.end();
  testing::internal::CaptureStderr();
  RunConfig c;
  ReadLayer("monitor:\n  isolation:\n    step_fraction: 0.25\n", c);
  ReadLayer("monitor:\n  isolation:\n    step_fraction: 0.5\n", c);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, warned ? std::string()
                        : std::string("cfg.yaml:3:20: warning: monitor.isolation.step_fraction is an old spelling; use "
                                      "scoring.isolation.step_fraction (read as that key)\n"));
  EXPECT_EQ(c.scoring.isolation.step_fraction, 0.5);
}

const char* kWaypointBase =
    "mission: {kind: waypoints, waypoints: [[5, 0], [5, 5]], duration_s: 90}\n"
    "faults:\n  - {type: motor-degradation, onset_s: 15, magnitude: 0.4, wheel: middle-right}\n";

TEST(RunConfigLayers, AnOverlayChangesOnlyTheKeysItNames) {
  RunConfig c;
  ReadLayer(kWaypointBase, c);
  ReadLayer("monitor: {velocity_threshold: {c: 0.015}}\n", c);  // e.g. a calibration.yaml
  ReadLayer("mission: {}\n", c);
  ReadLayer("mission: {kind: waypoints}\n", c);  // the kind it already has
  EXPECT_EQ(c.mission.kind, MissionKind::kWaypoints);
  ASSERT_EQ(c.mission.waypoints.size(), 2u);
  EXPECT_EQ(c.mission.waypoints[1].y_m, 5);
  EXPECT_EQ(c.mission.duration_s, 90);
  EXPECT_EQ(c.monitor.velocity_threshold.c, 0.015);
  ASSERT_EQ(c.faults.size(), 1u);
  EXPECT_EQ(c.faults[0].onset_s, 15);
  ReadLayer("mission: {duration_s: 40}\n", c);
  EXPECT_EQ(c.mission.waypoints.size(), 2u);
  EXPECT_EQ(c.mission.duration_s, 40);
  // A change of kind brings the new kind's mission; to waypoints it needs the list.
  ReadLayer("mission: {kind: straight}\n", c);
  EXPECT_EQ(c.mission.kind, MissionKind::kStraight);
  EXPECT_EQ(c.mission.duration_s, MakeMission(MissionKind::kStraight).duration_s);
  EXPECT_THAT(ErrorOf("mission: {kind: waypoints}\n"),
              HasSubstr("cfg.yaml:1:17: mission.kind: mission kind 'waypoints' needs a waypoints list"));
}

TEST(RunConfigLayers, ALaterFileWinsForTheKeysItNames) {
  RunConfig c;
  ReadLayer(kWaypointBase, c, false);
  ReadLayer("seed: 7\nfaults: []\nmission: {duration_s: 30}\n", c, false);
  c.Validate();
  EXPECT_EQ(c.seed, 7u);
  EXPECT_TRUE(c.faults.empty());
  EXPECT_EQ(c.mission.duration_s, 30);
  EXPECT_EQ(c.mission.waypoints.size(), 2u);
}

// observer.knowledge is a preset of the three sources, which a later key (or layer) changes
// one by one; the written form reads back to the same knowledge, mixed or not.
TEST(RunConfigLayers, ObserverKnowledgeSetsTheSourcesAndItemsOverrideIt) {
  RunConfig c;
  EXPECT_TRUE(c.observer_knowledge.onboard_map && c.observer_knowledge.nominal_soil &&
              c.observer_knowledge.start_from_navigation);  // realistic by default
  ReadLayer("observer: {knowledge: oracle}\n", c);
  EXPECT_TRUE(c.observer_knowledge.IsOracle());
  ReadLayer("observer: {map: {source: onboard, spacing_m: 2}}\n", c);
  EXPECT_TRUE(c.observer_knowledge.onboard_map);
  EXPECT_FALSE(c.observer_knowledge.nominal_soil);
  EXPECT_EQ(c.observer_knowledge.map_spacing_m, 2);
  RunConfig back;
  ReadLayer(WriteRunConfig(c), back);
  EXPECT_EQ(WriteRunConfig(back), WriteRunConfig(c));
  EXPECT_TRUE(back.observer_knowledge.onboard_map);
  EXPECT_FALSE(back.observer_knowledge.nominal_soil || back.observer_knowledge.start_from_navigation);
  ReadLayer("observer: {knowledge: realistic}\n", c);
  EXPECT_TRUE(c.observer_knowledge.onboard_map && c.observer_knowledge.nominal_soil &&
              c.observer_knowledge.start_from_navigation);
  EXPECT_EQ(c.observer_knowledge.map_spacing_m, 2);  // a value, not a source: kept
  EXPECT_THAT(ErrorOf("observer: {map: {spacing_m: 0}}\n"), HasSubstr("observer.map.spacing_m"));
  EXPECT_THAT(ErrorOf("observer: {soil: {source: measured}}\n"), HasSubstr("nominal"));
  EXPECT_THAT(ErrorOf("observer: {knowledge: partial}\n"), HasSubstr("oracle"));
}

// The nominal soil defaults to the rover preset's friction, and a preset resets it.
TEST(RunConfigLayers, RoverPresetResetsTheNominalSoil) {
  RunConfig c;
  EXPECT_EQ(c.observer_knowledge.soil_peak_friction_coefficient, c.rover.traction.peak_friction_coefficient);
  ReadLayer("observer: {soil: {peak_friction_coefficient: 0.45}}\n", c);
  EXPECT_EQ(c.observer_knowledge.soil_peak_friction_coefficient, 0.45);
  ReadLayer("rover: {preset: glasgow-motor}\n", c);
  EXPECT_EQ(c.observer_knowledge.soil_peak_friction_coefficient,
            RoverPreset("glasgow-motor").traction.peak_friction_coefficient);
  // In one file the preset comes first, so a soil key beside it wins.
  ReadLayer("rover: {preset: default}\nobserver: {soil: {peak_friction_coefficient: 0.5}}\n", c);
  EXPECT_EQ(c.observer_knowledge.soil_peak_friction_coefficient, 0.5);
}

// --- the parametric rover: derived quantities follow the physical keys, an explicit key wins.

// The default configuration's derived values are the constants the toolkit had before they
// were derived, bit for bit (the default rover's runs and Monte Carlo results are unchanged).
TEST(RunConfigDerived, DefaultsAreThePreviousConstantsExactly) {
  RunConfig c;
  ReadLayer("seed: 1\n", c);  // a read derives
  EXPECT_EQ(c.rover.body.inertia_xx_kgm2, 0.31);
  EXPECT_EQ(c.rover.body.inertia_zz_kgm2, 0.60);
  EXPECT_EQ(c.rover.motor.torque_constant_Nm_per_A, 0.55);
  EXPECT_EQ(c.rover.motor.wheel_inertia_kgm2, 3.0e-3);
  EXPECT_EQ(c.control.speed_feedforward_V_per_m_s, 0.55 / 0.065);
  EXPECT_EQ(c.control.speed.kp, 8.0);
  EXPECT_EQ(c.control.heading.kd, 0.8);
  EXPECT_EQ(c.control.supply_voltage_V, 12.0);
  EXPECT_EQ(c.guidance.acceptance_radius_m, 0.315);
  EXPECT_EQ(WriteRunConfig(c), WriteRunConfig(RunConfig{}));
  // The glasgow-motor preset keeps its controller: the gains tuned at its own rover.
  RunConfig g;
  ReadLayer("rover: {preset: glasgow-motor}\n", g);
  EXPECT_EQ(g.control.speed.kp, 8.0);
  EXPECT_EQ(g.control.heading.kp, 6.0);
  EXPECT_EQ(g.control.speed_feedforward_V_per_m_s, 0.35 / 0.065);
}

// The issue this answers: the motor constant and the wheel radius used to leave the
// feed-forward (and the mass the inertia) at the default rover's values.
TEST(RunConfigDerived, PhysicalKeysMoveTheDerivedQuantities) {
  {
    // ke 0.012 V s/rad at N = 50: Ke = 0.6; r = 0.08 m: V_ff = 0.6 / 0.08 = 7.5 V/(m/s).
    RunConfig c;
    ReadLayer("rover: {wheel_radius_m: 0.08, motor: {shaft_back_emf_constant_Vs_per_rad: 0.012}}\n", c);
    EXPECT_NEAR(c.rover.motor.back_emf_constant_Vs_per_rad, 0.6, 1e-15);
    EXPECT_NEAR(c.control.speed_feedforward_V_per_m_s, 7.5, 1e-14);
  }
  {
    // The wheel-referred Ke set directly (the key older files use): V_ff = 0.7 / 0.065 = 10.769...
    RunConfig c;
    ReadLayer("rover: {motor: {back_emf_constant_Vs_per_rad: 0.7}}\n", c);
    EXPECT_EQ(c.rover.motor.back_emf_constant_Vs_per_rad, 0.7);
    EXPECT_EQ(c.control.speed_feedforward_V_per_m_s, 0.7 / 0.065);
  }
  {
    // Mass 23 kg: I = 23 x (0.31, 0.47, 0.60) / 11.5 = 0.62, 0.94, 1.2 kg m^2, and the speed
    // gains grow with the effective mass (the hand values of that scale are in
    // tests/core/sim/rover_agent_test.cc).
    RunConfig c;
    ReadLayer("rover: {mass_kg: 23}\n", c);
    EXPECT_NEAR(c.rover.body.inertia_xx_kgm2, 0.62, 1e-15);
    EXPECT_NEAR(c.rover.body.inertia_zz_kgm2, 1.2, 1e-15);
    EXPECT_GT(c.control.speed.kp, 8.0);
  }
  {
    // R = 4.4 ohm: b_v and b_psi halve, every gain doubles (speed kp 16, heading ki 1.2).
    RunConfig c;
    ReadLayer("rover: {motor: {resistance_ohm: 4.4}}\n", c);
    EXPECT_NEAR(c.control.speed.kp, 16.0, 1e-12);
    EXPECT_NEAR(c.control.heading.ki, 1.2, 1e-12);
  }
  {
    // Gear ratio 100: Kt = Ke = 1.1, J = 0.0105; V_ff = 1.1 / 0.065 = 16.923...
    // Supply 24 V: the voltage limit follows. Length 0.8 m: acceptance radius 0.4 m.
    RunConfig c;
    ReadLayer("rover:\n  motor: {gear_ratio: 100, supply_voltage_V: 24}\n  geometry: {length_m: 0.8}\n", c);
    EXPECT_NEAR(c.rover.motor.torque_constant_Nm_per_A, 1.1, 1e-14);
    EXPECT_NEAR(c.rover.motor.wheel_inertia_kgm2, 0.0105, 1e-16);
    EXPECT_NEAR(c.control.speed_feedforward_V_per_m_s, 1.1 / 0.065, 1e-13);
    EXPECT_EQ(c.control.supply_voltage_V, 24.0);
    EXPECT_EQ(c.control.speed.output_max, 24.0);
    EXPECT_EQ(c.control.heading.output_min, -24.0);
    EXPECT_EQ(c.guidance.acceptance_radius_m, 0.4);
  }
  {
    // Geometry: W = 0.6 (B = 0.25, R_l = 0.375 still valid: 0.35 < 0.375 < 0.6): front 0.3,
    // rear -0.3, middle -0.05, bogie pivot -0.075, rocker pivot 0.05.
    RunConfig c;
    ReadLayer("rover: {geometry: {wheelbase_m: 0.6}}\n", c);
    EXPECT_NEAR(c.rover.geometry.wheel_x_m[0], 0.3, 1e-15);
    EXPECT_NEAR(c.rover.geometry.wheel_x_m[1], -0.05, 1e-15);
    EXPECT_NEAR(c.rover.geometry.wheel_x_m[5], -0.3, 1e-15);
    EXPECT_NEAR(c.rover.geometry.bogie_pivot_x_m[1], -0.075, 1e-15);
    EXPECT_NEAR(c.rover.geometry.rocker_pivot_x_m[0], 0.05, 1e-15);
  }
}

TEST(RunConfigDerived, AnExplicitKeyWinsOverTheDerivationInLaterLayersToo) {
  RunConfig c;
  ReadLayer("control: {speed_feedforward_V_per_m_s: 9, speed: {kp: 5}}\nrover: {body: {inertia_zz_kgm2: 0.7}}\n",
            c);
  ReadLayer("rover: {wheel_radius_m: 0.08, mass_kg: 23, motor: {resistance_ohm: 4.4}}\n", c);
  EXPECT_EQ(c.control.speed_feedforward_V_per_m_s, 9.0);
  EXPECT_EQ(c.control.speed.kp, 5.0);
  EXPECT_EQ(c.rover.body.inertia_zz_kgm2, 0.7);
  EXPECT_NEAR(c.rover.body.inertia_xx_kgm2, 0.62, 1e-15);  // not overridden: derived from 23 kg
  EXPECT_GT(c.control.speed.ki, 16.0);                      // not overridden: scaled
  // A later rover.preset forgets the overrides (it resets the rover and its controller).
  ReadLayer("rover: {preset: default}\n", c);
  EXPECT_EQ(c.control.speed_feedforward_V_per_m_s, 0.55 / 0.065);
  EXPECT_EQ(c.control.speed.kp, 8.0);
  EXPECT_EQ(c.rover.body.inertia_zz_kgm2, 0.60);
}

TEST(RunConfigDerived, ImpossibleRoversAreRefusedNamingTheKey) {
  EXPECT_THAT(ErrorOf("rover: {geometry: {rocker_length_m: 0.2}}\n"),
              HasSubstr("rover.geometry.rocker_length_m = 0.2: must lie strictly between"));
  EXPECT_THAT(ErrorOf("rover: {geometry: {bogie_length_m: 0.6}}\n"), HasSubstr("cfg.yaml:1:"));
  EXPECT_THAT(ErrorOf("rover: {geometry: {bogie_length_m: 0.6}}\n"), HasSubstr("rover.geometry.bogie_length_m"));
  EXPECT_THAT(ErrorOf("control: {voltage_limit_V: 15}\n"),
              HasSubstr("control.voltage_limit_V = 15: must be <= rover.motor.supply_voltage_V (12)"));
  EXPECT_THAT(ErrorOf("rover: {motor: {gear_ratio: 0.5}}\n"), HasSubstr("rover.motor.gear_ratio"));
  EXPECT_THAT(ErrorOf("rover: {body: {com_height_m: 0.05}}\n"), HasSubstr("body.com_height_m"));
  EXPECT_EQ(ErrorOf("rover: {motor: {supply_voltage_V: 24}}\ncontrol: {voltage_limit_V: 15}\n"), "");
}

TEST(RunConfigRefusal, FaultOnsetAtOrAfterTheEndOfTheMission) {
  const std::string e = ErrorOf("mission: {duration_s: 20}\nfaults:\n  - {type: gyro-offset, onset_s: 20}\n");
  EXPECT_THAT(e, HasSubstr("cfg.yaml:3:34: faults[0].onset_s = 20 is at or after the end of the mission "
                           "(mission.duration_s = 20)"));
  EXPECT_EQ(ErrorOf("mission: {duration_s: 20}\nfaults:\n  - {type: gyro-offset, onset_s: 19.9}\n"), "");
  // Type none is no fault: its onset does not matter.
  EXPECT_EQ(ErrorOf("mission: {duration_s: 20}\nfaults:\n  - {type: none, onset_s: 50}\n"), "");
  // A layer that a later one completes is not checked for it.
  RunConfig c;
  EXPECT_NO_THROW(ReadLayer("mission: {duration_s: 3}\nfaults: [{type: gyro-drift}]\n", c, false));
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

TEST(RunConfigRefusal, SeedsOutsideTheirRange) {
  EXPECT_THAT(ErrorOf("seed: -1\n"), HasSubstr("cfg.yaml:1:7: seed: expected an integer in 0 .. 18446744073709551615, got '-1'"));
  EXPECT_THAT(ErrorOf("seed: 18446744073709551616\n"), HasSubstr("got '18446744073709551616'"));
  EXPECT_THAT(ErrorOf("seed: 1.5\n"), HasSubstr("seed: expected an integer"));
  EXPECT_THAT(ErrorOf("seed: 1e3\n"), HasSubstr("seed: expected an integer"));
  EXPECT_THAT(ErrorOf("terrain: {synthetic: {seed: -3}}\n"), HasSubstr("terrain.synthetic.seed"));
  RunConfig c;
  ReadLayer("seed: 18446744073709551615\nrun_index: 0\n", c);
  EXPECT_EQ(c.seed, std::numeric_limits<uint64_t>::max());
}

TEST(RunConfigRefusal, PathsThatAreNotRegularFiles) {
  EXPECT_THAT(LoadError("/dev/zero"), HasSubstr("/dev/zero: is not a regular file"));
  EXPECT_THAT(LoadError(TempDir().string()), HasSubstr("is a directory"));
  const std::string fifo = (TempDir() / "fifo.yaml").string();
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(LoadError(fifo), HasSubstr("is not a regular file"));  // and does not block
  EXPECT_THAT(LoadError((TempDir() / "absent.yaml").string()), HasSubstr("no such file"));
  const std::string big = WriteFile("big.yaml", "# " + std::string(kMaxConfigFileBytes, 'x') + "\n");
  EXPECT_THAT(LoadError(big), HasSubstr("larger than the limit of 1048576 bytes"));
}

TEST(RunConfigRefusal, SamplePeriodThatImpliesAnAbsurdSampleCount) {
  EXPECT_THAT(ErrorOf("mission: {duration_s: 1000}\nsensors: {sample_period_s: 1e-6}\n"),
              HasSubstr("sensors.sample_period_s = 1e-06 gives 1e+09 samples over mission.duration_s = 1000"));
  // Just inside the limit: 1e6 samples.
  EXPECT_EQ(ErrorOf("mission: {duration_s: 1000}\nsensors: {sample_period_s: 1e-3}\n"), "");
}

TEST(RunConfigFile, FaultErrorsNameTheKeyAtItsOwnPosition) {
  const std::string e = ErrorOf("faults:\n  - {type: motor-degradation, magnitude: 1.5, wheel: rear-left}\n");
  EXPECT_THAT(e, HasSubstr("cfg.yaml:2:42: faults[0].magnitude = 1.5 is invalid (allowed: [0, 1)"));
  EXPECT_THAT(ErrorOf("faults:\n  - {type: motor-failure, wheel: middle}\n"),
              HasSubstr("cfg.yaml:2:34: faults[0].wheel: unknown value 'middle' (allowed: front-left|"));
  EXPECT_THAT(ErrorOf("faults:\n  - {type: gyro-offset, magnitude: 0.1, magnitude_deg: 5}\n"),
              HasSubstr("give magnitude or magnitude_deg, not both"));
  RunConfig c;
  ReadLayer("faults:\n  - {type: gyro-offset, magnitude_deg: 5}\n", c);
  EXPECT_DOUBLE_EQ(c.faults[0].magnitude, DegToRad(5.0));
}

TEST(RunConfigFile, UnknownKeysListTheValidOnes) {
  const std::string e = ErrorOf("mission:\n  kind: straight\n  durration_s: 30\n");
  EXPECT_THAT(e, HasSubstr("cfg.yaml:3:3: unknown key 'durration_s' in mission (valid: "));
  EXPECT_THAT(e, HasSubstr("duration_s"));
  EXPECT_THAT(ErrorOf("faults:\n  - {type: gyro-offset, onset: 3}\n"), HasSubstr("unknown key 'onset' in faults[0]"));
  EXPECT_THAT(ErrorOf("integrator: {fixed_step: 1}\n"), HasSubstr("fixed_step_s"));
}

}  // namespace
}  // namespace roverhm
