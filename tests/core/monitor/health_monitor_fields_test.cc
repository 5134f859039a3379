// The monitor's field table (HealthMonitorFields, the `monitor:` section): an exact YAML round
// trip; the threshold input of every residual family; strict rejection of bad values and unknown
// keys with file:line:col and the key; every key documented with a unit or dimensionless, a
// range and a meaning; and the ranges refuse the values that make NaN downstream (issue 22
// item 9: sigma_accel 4.9e-324), in the reader and in Validate alike.
#include "core/monitor/health_monitor.h"

#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "tests/config_error_of.h"

namespace roverhm {
namespace {

HealthMonitorParams ReadFrom(const std::string& text, const std::string& name = "mission.yaml") {
  YamlMap root = YamlMap::LoadString(text, name);
  YamlMap mon = root.Child("monitor");
  HealthMonitorParams p;
  ReadFields(HealthMonitorFields(), mon, p);
  root.Finish();
  return p;
}

std::string WriteOf(const HealthMonitorParams& p, int indent = 0) {
  return WriteFields(HealthMonitorFields(), p, {}, indent);
}

HealthMonitorParams RoundTrip(const HealthMonitorParams& p) { return ReadFrom("monitor:\n" + WriteOf(p, 2)); }

// Every field differs from its default, so a field the writer or reader forgets breaks equality.
HealthMonitorParams NonDefault() {
  HealthMonitorParams p;
  p.vitals.sigma_accel = 0.31;
  p.vitals.sigma_heading_rate = 0.27;
  p.vitals.sigma_voltage_rate = 15.5;
  p.vitals.k_distance_rate = 12.0;
  p.vitals.x0_distance_rate_m_s = -0.05;
  p.vitals.gaussian_form = GaussianForm::kNormalised;
  p.vitals.voltage_signal = VoltageSignal::kMaxAbsSide;
  p.vitals.heading_rate_source = HeadingRateSource::kDifferencedHeading;
  p.vitals.accel_smoothing_s = 0.1;
  p.vitals.distance_rate_smoothing_s = 0.2;
  p.vitals.heading_rate_smoothing_s = 0.3;
  p.vitals.voltage_rate_smoothing_s = 1.0 / 3.0;  // not a short decimal: tests shortest round trip
  p.health.eta = 0.2;
  p.health.mode = HealthMode::kMonotone;
  p.health.filter_natural_frequency_hz = 0.8;
  p.health.filter_damping = 0.9;
  p.heading_threshold.c = 0.05;
  p.heading_threshold.kappa = 0.7;
  p.heading_threshold.input = ThresholdInput::kCommand;
  p.heading_threshold.unwrap_angle = false;
  p.heading_threshold.hpf = FilterSpec::HighPass(2, 0.4, 0.6);
  p.heading_threshold.lpf = FilterSpec::LowPass(2, 1.2, 0.8);
  p.velocity_threshold.c = 0.03;
  p.velocity_threshold.kappa = 2.0;
  p.velocity_threshold.unwrap_angle = true;
  p.velocity_threshold.hpf = FilterSpec::HighPass(1, 0.3);
  p.velocity_threshold.lpf = FilterSpec::LowPass(1, 2.5);
  p.heading_static.level = 0.1;
  p.velocity_static.level = 0.07;
  p.initial_state = FilterInit::kZero;
  p.actuator_residuals = false;
  return p;
}

TEST(MonitorFields, RoundTripIsExact) {
  for (const HealthMonitorParams& p : {HealthMonitorParams{}, NonDefault(), MonitorPreset("paper")}) {
    const std::string text = "monitor:\n" + WriteOf(p, 2);
    const HealthMonitorParams back = ReadFrom(text);
    EXPECT_TRUE(back == p) << text;
  }
  EXPECT_FALSE(NonDefault() == HealthMonitorParams{});
  // The written text is readable: the shortest form of 1/3 and of the 5° default.
  const std::string text = WriteOf(NonDefault());
  EXPECT_NE(text.find("voltage_rate_smoothing_s: 0.3333333333333333\n"), std::string::npos) << text;
  EXPECT_NE(text.find("gaussian_form: normalised\n"), std::string::npos) << text;
}

TEST(MonitorFields, AbsentKeysKeepDefaults) {
  const HealthMonitorParams p = ReadFrom("monitor:\n  health:\n    mode: monotone\n");
  HealthMonitorParams expected;
  expected.health.mode = HealthMode::kMonotone;
  EXPECT_TRUE(p == expected);
  EXPECT_TRUE(ReadFrom("monitor: {}\n") == HealthMonitorParams{});
  EXPECT_TRUE(ReadFrom("monitor:\n") == HealthMonitorParams{});  // null section
}

TEST(MonitorFields, RejectsBadValueWithFileLineAndKey) {
  const std::string e = ConfigErrorOf([] { ReadFrom("monitor:\n  health:\n    eta: -1\n", "m.yaml"); });
  EXPECT_NE(e.find("m.yaml:3:10"), std::string::npos) << e;
  EXPECT_NE(e.find("monitor.health.eta"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  const std::string f = ConfigErrorOf([] {
    ReadFrom("monitor:\n  heading_threshold:\n    hpf:\n      order: 3\n", "m.yaml");
  });
  EXPECT_NE(f.find("m.yaml:4:14"), std::string::npos) << f;
  EXPECT_NE(f.find("monitor.heading_threshold.hpf.order"), std::string::npos) << f;
  const std::string g = ConfigErrorOf([] { ReadFrom("monitor:\n  vitals:\n    gaussian_form: gauss\n", "m.yaml"); });
  EXPECT_NE(g.find("m.yaml:3:20"), std::string::npos) << g;
  EXPECT_NE(g.find("paper|normalised"), std::string::npos) << g;
  const std::string h = ConfigErrorOf([] { ReadFrom("monitor:\n  vitals:\n    sigma_accel: wide\n", "m.yaml"); });
  EXPECT_NE(h.find("expected a number, got 'wide'"), std::string::npos) << h;
}

TEST(MonitorFields, RejectsUnknownKeys) {
  // Inside a sub-mapping.
  const std::string e = ConfigErrorOf([] { ReadFrom("monitor:\n  vitals:\n    sigma_acel: 0.3\n", "m.yaml"); });
  EXPECT_NE(e.find("m.yaml:3:5: unknown key 'sigma_acel' in monitor.vitals"), std::string::npos) << e;
  EXPECT_NE(e.find("sigma_accel"), std::string::npos) << e;  // listed among the valid keys
  // At the monitor level, listing every family's threshold section.
  const std::string f = ConfigErrorOf([] { ReadFrom("monitor:\n  wheel_threshold: {}\n", "m.yaml"); });
  EXPECT_NE(f.find("m.yaml:2:3: unknown key 'wheel_threshold' in monitor"), std::string::npos) << f;
  for (ResidualFamily fam : kResidualFamilies)
    EXPECT_NE(f.find(std::string(ToString(fam)) + "_threshold"), std::string::npos) << f;
  // detection, isolation and preset left the monitor (the run configuration reads them as old
  // spellings of scoring.* and preset; a monitor table alone does not know them).
  for (const char* moved : {"detection: {window_s: 5}", "isolation: {window_s: 2}", "preset: paper"})
    EXPECT_NE(ConfigErrorOf([&] { ReadFrom(std::string("monitor:\n  ") + moved + "\n", "m.yaml"); }).find("unknown key"),
              std::string::npos)
        << moved;
}

TEST(MonitorFields, ThresholdInputRoundTripsForEveryFamily) {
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
      EXPECT_TRUE(back == p) << WriteOf(p);
      EXPECT_EQ(back.Threshold(f).input, input);
      EXPECT_EQ(back.Static(f).level, p.Static(f).level);
      for (ResidualFamily g : kResidualFamilies) {
        if (g != f) {
          EXPECT_TRUE(back.Threshold(g) == HealthMonitorParams{}.Threshold(g)) << ToString(g);
        }
      }
      EXPECT_FALSE(back == HealthMonitorParams{});  // the comparison sees the change
    }
  }
  for (ResidualFamily f : kResidualFamilies)
    for (const char* input : {"residual", "command"}) {
      const HealthMonitorParams p = ReadFrom("monitor:\n  " + ThresholdKey(f) + ":\n    input: " + input + "\n");
      EXPECT_STREQ(ToString(p.Threshold(f).input), input) << ThresholdKey(f);
    }
  EXPECT_FALSE(ReadFrom("monitor:\n  actuator_residuals: false\n").actuator_residuals);
}

TEST(MonitorFields, BadFamilyValuesNameFileLineAndKey) {
  for (ResidualFamily f : kResidualFamilies) {
    const std::string key = ThresholdKey(f);
    const std::string e = ConfigErrorOf([&] { ReadFrom("monitor:\n  " + key + ":\n    input: bogus\n", "m.yaml"); });
    EXPECT_NE(e.find("m.yaml:3:12"), std::string::npos) << e;
    EXPECT_NE(e.find("monitor." + key + ".input"), std::string::npos) << e;
    EXPECT_NE(e.find("residual|command"), std::string::npos) << e;
    const std::string c = ConfigErrorOf([&] { ReadFrom("monitor:\n  " + key + ":\n    c: -1\n", "m.yaml"); });
    EXPECT_NE(c.find("monitor." + key + ".c"), std::string::npos) << c;
  }
  const std::string act = ConfigErrorOf([] { ReadFrom("monitor:\n  actuator_residuals: maybe\n", "m.yaml"); });
  EXPECT_NE(act.find("m.yaml:2:23"), std::string::npos) << act;
  EXPECT_NE(act.find("monitor.actuator_residuals"), std::string::npos) << act;
  const std::string st = ConfigErrorOf([] { ReadFrom("monitor:\n  static_thresholds:\n    effort_V: -0.5\n", "m.yaml"); });
  EXPECT_NE(st.find("monitor.static_thresholds.effort_V"), std::string::npos) << st;
}

// Every key of the table has a unit (SI, or the residual's for c) or is dimensionless by its
// nature (a gain, a fraction, a choice), a range for numbers, and a meaning.
TEST(MonitorFields, EveryKeyIsDocumented) {
  const std::vector<ConfigKey> keys = KeysOf(HealthMonitorFields(), HealthMonitorParams{});
  // actuator, detector, vitals, health, thresholds (11 + terrain gains 2 + CUSUM 2 each), static,
  // init, terrain patch
  EXPECT_EQ(keys.size(), 1u + 1u + 13u + 4u + 5u * 15u + 5u + 1u + 1u);
  for (const ConfigKey& k : keys) {
    EXPECT_FALSE(k.doc.empty()) << k.path;
    EXPECT_EQ(k.doc.find("see "), std::string::npos) << k.path << ": " << k.doc;
    if (k.type == "number") {
      EXPECT_FALSE(k.range.empty() || k.range == "finite") << k.path;
    }
    EXPECT_NE(k.unit, "residual unit") << k.path;  // replaced by the family's unit
  }
  auto unit_of = [&](const std::string& path) {
    for (const ConfigKey& k : keys)
      if (k.path == path) return k.unit;
    return std::string("<missing>");
  };
  EXPECT_EQ(unit_of("vitals.sigma_accel"), "m/s^2");
  EXPECT_EQ(unit_of("heading_threshold.c"), "rad");
  EXPECT_EQ(unit_of("motor_current_threshold.c"), "A");
  EXPECT_EQ(unit_of("effort_threshold.lpf.cutoff_hz"), "Hz");
  EXPECT_EQ(unit_of("static_thresholds.wheel_speed_rad_s"), "rad/s");
  EXPECT_EQ(unit_of("heading_threshold.kappa"), "1");  // dimensionless, said so
}

// sigma_accel = 4.9e-324 (the smallest double) squares to 0 and the Gaussian vital at x = 0 is
// 0/0 = NaN: the range refuses it in a file and in code; at the smallest value the range allows
// the vital stays finite. Likewise a vanishing filter frequency.
TEST(MonitorFields, RangesRefuseValuesThatMakeNaN) {
  EXPECT_TRUE(std::isnan(GaussianVital(0.0, 4.9e-324, GaussianForm::kNormalised)));  // why the range
  const std::string e = ConfigErrorOf([] { ReadFrom("monitor:\n  vitals:\n    sigma_accel: 4.9e-324\n", "m.yaml"); });
  EXPECT_NE(e.find("m.yaml:3:18: monitor.vitals.sigma_accel: value"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  HealthMonitorParams p;
  p.vitals.sigma_accel = 4.9e-324;
  try {
    p.Validate();
    ADD_FAILURE() << "sigma_accel 4.9e-324 accepted by Validate";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("monitor.vitals.sigma_accel = "), std::string::npos) << ex.what();
  }
  for (double sigma : {1e-6, 1e3}) {
    EXPECT_TRUE(std::isfinite(GaussianVital(0.0, sigma, GaussianForm::kNormalised)));
    EXPECT_TRUE(std::isfinite(GaussianVital(0.0, sigma, GaussianForm::kPaper)));
    EXPECT_TRUE(std::isfinite(GaussianVital(50.0, sigma, GaussianForm::kPaper)));
  }
  for (const char* bad : {"health:\n    filter_natural_frequency_hz: 1e-300", "heading_threshold:\n    hpf: {cutoff_hz: 0}",
                          "heading_threshold:\n    lpf: {damping: 1e-9}", "vitals:\n    k_distance_rate: 1e300"})
    EXPECT_NE(ConfigErrorOf([&] { ReadFrom(std::string("monitor:\n  ") + bad + "\n", "m.yaml"); }).find("out of range"),
              std::string::npos)
        << bad;
}

}  // namespace
}  // namespace roverhm
