// YAML of the residual-channel options (core/monitor/monitor_yaml.h): the threshold input
// (residual | command) round-trips for every residual family, together with preset,
// actuator_residuals, the static levels and the isolation keys; bad values name file:line:col
// and the key, an unknown key under monitor.isolation lists the valid ones, and a preset is
// applied before the keys beside it whatever their order in the file.
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "core/monitor/monitor_yaml.h"

namespace roverhm {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

HealthMonitorParams ReadFrom(const std::string& text, const std::string& name = "m.yaml") {
  YamlMap root = YamlMap::LoadString(text, name);
  YamlMap mon = root.Child("monitor");
  HealthMonitorParams p;
  ReadHealthMonitorParams(mon, p);
  mon.Finish();
  root.Finish();
  return p;
}

HealthMonitorParams RoundTrip(const HealthMonitorParams& p) {
  return ReadFrom("monitor:\n" + WriteHealthMonitorParams(p, 2));
}

TEST(MonitorYamlResiduals, ThresholdInputRoundTripsForEveryFamily) {
  for (ResidualFamily f : kResidualFamilies) {
    for (ThresholdInput input : {ThresholdInput::kResidual, ThresholdInput::kCommand}) {
      SCOPED_TRACE(std::string(ToString(f)) + " " + ToString(input));
      HealthMonitorParams p;
      ThresholdParams& t = p.Threshold(f);
      t.input = input;
      t.c = 0.123 + static_cast<int>(f);
      t.kappa = 0.7;
      t.unwrap_angle = !t.unwrap_angle;
      t.hpf = FilterSpec::HighPass(2, 0.35, 0.65);
      t.lpf = FilterSpec::LowPass(2, 1.7, 0.9);
      p.Static(f).level = 0.0625 + 0.25 * static_cast<int>(f);
      const HealthMonitorParams back = RoundTrip(p);
      EXPECT_TRUE(back == p) << WriteHealthMonitorParams(p);
      EXPECT_EQ(back.Threshold(f).input, input);
      EXPECT_EQ(back.Static(f).level, p.Static(f).level);
      // The other families keep their defaults.
      for (ResidualFamily g : kResidualFamilies) {
        if (g != f) {
          EXPECT_TRUE(back.Threshold(g) == HealthMonitorParams{}.Threshold(g)) << ToString(g);
        }
      }
      EXPECT_FALSE(back == HealthMonitorParams{});  // the comparison sees the change
    }
  }
  // The key as text, per family.
  for (ResidualFamily f : kResidualFamilies) {
    const std::string key = std::string(ToString(f)) + "_threshold";
    for (const char* input : {"residual", "command"}) {
      const HealthMonitorParams p = ReadFrom("monitor:\n  " + key + ":\n    input: " + input + "\n");
      EXPECT_STREQ(ToString(p.Threshold(f).input), input) << key;
    }
  }
}

TEST(MonitorYamlResiduals, PresetActuatorResidualsAndIsolationRoundTrip) {
  HealthMonitorParams p = MonitorPreset("paper");
  p.actuator_residuals = true;  // a preset's value overridden by a key
  p.isolation.window_s = 1.75;
  p.isolation.locked_fraction = 0.3;
  p.isolation.step_fraction = 1.0 / 3.0;
  HealthMonitorParams back = RoundTrip(p);
  EXPECT_TRUE(back == p) << WriteHealthMonitorParams(p);
  EXPECT_EQ(back.preset, "paper");
  EXPECT_TRUE(back.actuator_residuals);
  EXPECT_TRUE(back.isolation == p.isolation);
  for (const char* name : {"default", "paper"}) {
    const HealthMonitorParams q = MonitorPreset(name);
    EXPECT_TRUE(RoundTrip(q) == q) << name;
  }
  // Each isolation key on its own.
  back = ReadFrom("monitor:\n  isolation:\n    window_s: 2.5\n    locked_fraction: 1\n");
  EXPECT_EQ(back.isolation.window_s, 2.5);
  EXPECT_EQ(back.isolation.locked_fraction, 1.0);
  EXPECT_EQ(back.isolation.step_fraction, IsolationParams{}.step_fraction);
  EXPECT_FALSE(ReadFrom("monitor:\n  actuator_residuals: false\n").actuator_residuals);
}

TEST(MonitorYamlResiduals, PresetIsAppliedBeforeTheKeysBesideIt) {
  const HealthMonitorParams paper = MonitorPreset("paper");
  EXPECT_TRUE(ReadFrom("monitor:\n  preset: paper\n") == paper);
  EXPECT_TRUE(ReadFrom("monitor:\n  preset: default\n") == HealthMonitorParams{});
  // The key before the preset in the file still overrides the preset.
  const HealthMonitorParams p =
      ReadFrom("monitor:\n  heading_threshold:\n    kappa: 0.5\n  preset: paper\n  actuator_residuals: true\n");
  HealthMonitorParams expected = paper;
  expected.heading_threshold.kappa = 0.5;
  expected.actuator_residuals = true;
  EXPECT_TRUE(p == expected) << WriteHealthMonitorParams(p);
}

TEST(MonitorYamlResiduals, BadValuesNameFileLineAndKey) {
  for (ResidualFamily f : kResidualFamilies) {
    const std::string key = std::string(ToString(f)) + "_threshold";
    const std::string e = ErrorOf([&] { ReadFrom("monitor:\n  " + key + ":\n    input: bogus\n"); });
    EXPECT_NE(e.find("m.yaml:3:12"), std::string::npos) << e;
    EXPECT_NE(e.find("monitor." + key + ".input"), std::string::npos) << e;
    EXPECT_NE(e.find("residual|command"), std::string::npos) << e;
    const std::string c = ErrorOf([&] { ReadFrom("monitor:\n  " + key + ":\n    c: -1\n"); });
    EXPECT_NE(c.find("monitor." + key + ".c"), std::string::npos) << c;
  }
  const std::string preset = ErrorOf([] { ReadFrom("monitor:\n  preset: figure\n"); });
  EXPECT_NE(preset.find("m.yaml:2:11"), std::string::npos) << preset;
  EXPECT_NE(preset.find("monitor.preset"), std::string::npos) << preset;
  EXPECT_NE(preset.find("default|paper"), std::string::npos) << preset;
  const std::string act = ErrorOf([] { ReadFrom("monitor:\n  actuator_residuals: maybe\n"); });
  EXPECT_NE(act.find("m.yaml:2:23"), std::string::npos) << act;
  EXPECT_NE(act.find("monitor.actuator_residuals"), std::string::npos) << act;
  for (const char* bad : {"window_s: 0", "locked_fraction: 1.5", "step_fraction: 0", "step_fraction: -0.2"}) {
    const std::string e = ErrorOf([&] { ReadFrom(std::string("monitor:\n  isolation:\n    ") + bad + "\n"); });
    const std::string field = std::string(bad).substr(0, std::string(bad).find(':'));
    EXPECT_NE(e.find("m.yaml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("monitor.isolation." + field), std::string::npos) << e;
  }
  const std::string st = ErrorOf([] { ReadFrom("monitor:\n  static_thresholds:\n    effort_V: -0.5\n"); });
  EXPECT_NE(st.find("monitor.static_thresholds.effort_V"), std::string::npos) << st;
}

TEST(MonitorYamlResiduals, UnknownIsolationKeyListsTheValidOnes) {
  const std::string e = ErrorOf([] { ReadFrom("monitor:\n  isolation:\n    window: 1\n"); });
  EXPECT_NE(e.find("m.yaml:3:5: unknown key 'window' in monitor.isolation"), std::string::npos) << e;
  for (const char* valid : {"window_s", "locked_fraction", "step_fraction"})
    EXPECT_NE(e.find(valid), std::string::npos) << e;
  // Unknown threshold family at the monitor level: the caller's Finish() lists the families.
  const std::string f = ErrorOf([] { ReadFrom("monitor:\n  wheel_threshold: {}\n"); });
  EXPECT_NE(f.find("unknown key 'wheel_threshold' in monitor"), std::string::npos) << f;
  for (ResidualFamily fam : kResidualFamilies)
    EXPECT_NE(f.find(std::string(ToString(fam)) + "_threshold"), std::string::npos) << f;
}

}  // namespace
}  // namespace roverhm
