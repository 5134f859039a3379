// Observer-referenced vitals (issue 14, docs/model.md §6.7): with VitalReference::kObserver every
// vital input is s(real) − s(observer), each history differenced and smoothed on its own; kRaw is
// the paper preset and ignores the observer. Also the YAML key monitor.vitals.reference: a change
// resets the reference's constants, explicit keys override them, bad values name file, line, key.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "core/monitor/health_monitor.h"
#include "core/monitor/vitals.h"
#include "tests/config_error_of.h"

namespace roverhm {
namespace {

// Differences of exactly representable sample values: rounding only.
constexpr double kReferenceRoundTol = 1e-12;
constexpr double T = 0.02;

// A sample moving toward its target with varying heading, rate and voltages: sample k of a
// history that differs from another one by `shift` in every quantity.
VitalRawSample At(int k, double shift) {
  VitalRawSample s;
  // a_x and the gyro rate are read directly at the first sample, where the deviation form
  // starts at its nominal 0: the histories differ there from k = 1 on.
  const double later = k > 0 ? shift : 0.0;
  s.forward_accel_m_s2 = 0.1 * std::sin(0.3 * k) + later;
  s.x_m = 0.005 * k + 0.5 * shift * k * T;
  s.y_m = 0.001 * k * k * (1.0 + shift);
  s.target_x_m = k < 6 ? 10.0 : 10.0 + 20 * shift;  // a switch for the shifted history only
  s.target_y_m = k < 6 ? 0.0 : 5.0;
  s.heading_rad = 0.01 * k * (1.0 + shift);
  s.yaw_rate_rad_s = 0.2 * std::cos(0.2 * k) - later;
  s.v_left_V = 6.0 + 0.05 * k + shift * k * k * 0.01;
  s.v_right_V = 6.0 - 0.02 * k - shift * k * 0.03;
  return s;
}

VitalParams With(VitalReference r, VoltageSignal v, HeadingRateSource h) {
  VitalParams p;
  p.reference = r;
  p.voltage_signal = v;
  p.heading_rate_source = h;
  return p;
}

TEST(VitalReference, ObserverFormIsTheDifferenceOfTheTwoSmoothedRawSignals) {
  // Linear combinations (common-mode, left, right): the deviation equals the raw signal of the
  // real history minus that of the observer's, both through the same smoothing.
  for (VoltageSignal v : {VoltageSignal::kCommonMode, VoltageSignal::kLeft, VoltageSignal::kRight})
    for (HeadingRateSource h : {HeadingRateSource::kGyro, HeadingRateSource::kDifferencedHeading}) {
      const VitalSignalDifferentiator dev(With(VitalReference::kObserver, v, h));
      const VitalSignalDifferentiator raw(With(VitalReference::kRaw, v, h));
      VitalSignalHistory hd, ha, hb;  // one model, three histories
      for (int k = 0; k < 12; ++k) {
        const VitalRawSample r = At(k, 0.3), o = At(k, 0.0);
        const VitalInputs d = dev.Update(hd, k * T, r, o), a = raw.Update(ha, k * T, r, o),
                          b = raw.Update(hb, k * T, o, r);
        EXPECT_NEAR(d.forward_accel_m_s2, a.forward_accel_m_s2 - b.forward_accel_m_s2, kReferenceRoundTol) << k;
        EXPECT_NEAR(d.distance_rate_m_s, a.distance_rate_m_s - b.distance_rate_m_s, kReferenceRoundTol) << k;
        EXPECT_NEAR(d.heading_rate_rad_s, a.heading_rate_rad_s - b.heading_rate_rad_s, kReferenceRoundTol) << k;
        EXPECT_NEAR(d.voltage_rate_V_s, a.voltage_rate_V_s - b.voltage_rate_V_s, kReferenceRoundTol) << k;
        if (k > 0) {
          EXPECT_GT(std::abs(d.voltage_rate_V_s) + std::abs(d.distance_rate_m_s), 0.0) << k;
        }
      }
    }
}

TEST(VitalReference, MaxAbsSideTakesTheDeviationPerSide) {
  // Real and observer change both sides by ±1 V per sample but in opposite senses: the maxima
  // are equal (their difference 0), the per-side deviations are 2 V per sample.
  VitalParams p = With(VitalReference::kObserver, VoltageSignal::kMaxAbsSide, HeadingRateSource::kGyro);
  p.voltage_rate_smoothing_s = 0.0;
  const VitalSignalDifferentiator d(p);
  VitalSignalHistory h;
  VitalRawSample r, o;
  d.Update(h, 0.0, r, o);
  r.v_left_V = 1.0;
  r.v_right_V = -1.0;
  o.v_left_V = -1.0;
  o.v_right_V = 1.0;
  EXPECT_NEAR(d.Update(h, T, r, o).voltage_rate_V_s, 2.0 / T, 1e-9);
}

TEST(VitalReference, IdenticalHistoriesGiveZeroAndRawIgnoresTheObserver) {
  const VitalSignalDifferentiator dev(With(VitalReference::kObserver, VoltageSignal::kCommonMode,
                                           HeadingRateSource::kDifferencedHeading));
  const VitalSignalDifferentiator raw(With(VitalReference::kRaw, VoltageSignal::kCommonMode,
                                           HeadingRateSource::kDifferencedHeading));
  VitalSignalHistory hd, ha, hb;
  for (int k = 0; k < 10; ++k) {
    const VitalInputs d = dev.Update(hd, k * T, At(k, 0.2), At(k, 0.2));
    EXPECT_EQ(d.forward_accel_m_s2, 0.0);
    EXPECT_EQ(d.distance_rate_m_s, 0.0);
    EXPECT_EQ(d.heading_rate_rad_s, 0.0);
    EXPECT_EQ(d.voltage_rate_V_s, 0.0);
    // kRaw: the same signals whatever the observer does, and as the one-sample form.
    const VitalInputs a = raw.Update(ha, k * T, At(k, 0.2), At(k, 5.0 * k));
    const VitalInputs b = raw.Update(hb, k * T, At(k, 0.2));
    EXPECT_EQ(a.forward_accel_m_s2, b.forward_accel_m_s2);
    EXPECT_EQ(a.distance_rate_m_s, b.distance_rate_m_s);
    EXPECT_EQ(a.heading_rate_rad_s, b.heading_rate_rad_s);
    EXPECT_EQ(a.voltage_rate_V_s, b.voltage_rate_V_s);
  }
}

TEST(VitalReference, PaperPresetHasThePaperConstants) {
  const VitalParams p = VitalParams::Paper();
  EXPECT_EQ(p.reference, VitalReference::kRaw);
  EXPECT_EQ(p.sigma_accel, 0.4);
  EXPECT_EQ(p.sigma_heading_rate, 0.4);
  EXPECT_EQ(p.sigma_voltage_rate, 0.4);
  EXPECT_EQ(p.k_distance_rate, 20.0);
  EXPECT_EQ(p.x0_distance_rate_m_s, 0.1);
  EXPECT_EQ(p.gaussian_form, GaussianForm::kPaper);
  EXPECT_EQ(p.heading_rate_source, HeadingRateSource::kGyro);
  // The rest is the toolkit's (smoothing, voltage reading), unchanged by the preset.
  const VitalParams d;
  EXPECT_EQ(d.heading_rate_source, HeadingRateSource::kDifferencedHeading);
  EXPECT_EQ(p.voltage_signal, d.voltage_signal);
  EXPECT_EQ(p.accel_smoothing_s, 0.2);
  EXPECT_EQ(p.distance_rate_smoothing_s, 0.5);
  EXPECT_EQ(p.heading_rate_smoothing_s, 0.2);
  EXPECT_EQ(p.voltage_rate_smoothing_s, 0.5);
  // The default is the observer form with its own constants, and SetReference restores them.
  EXPECT_EQ(d.reference, VitalReference::kObserver);
  EXPECT_FALSE(d == p);
  VitalParams back = p;
  back.SetReference(VitalReference::kObserver);
  EXPECT_TRUE(back == d);
}

// ---- YAML ----

HealthMonitorParams ReadFrom(const std::string& text, HealthMonitorParams p = {}) {
  YamlMap root = YamlMap::LoadString(text, "m.yaml");
  YamlMap mon = root.Child("monitor");
  ReadFields(HealthMonitorFields(), mon, p);
  root.Finish();
  return p;
}

TEST(VitalReferenceYaml, ChangeResetsConstantsAndExplicitKeysOverrideInAnyOrder) {
  const HealthMonitorParams paper = ReadFrom("monitor:\n  vitals:\n    reference: raw\n");
  EXPECT_TRUE(paper.vitals == VitalParams::Paper());
  // sigma_accel before reference in the file: still applied after the reset.
  const HealthMonitorParams p =
      ReadFrom("monitor:\n  vitals:\n    sigma_accel: 0.3\n    reference: raw\n");
  VitalParams expected = VitalParams::Paper();
  expected.sigma_accel = 0.3;
  EXPECT_TRUE(p.vitals == expected);
  // Naming the current reference resets nothing (an overlay over a calibration keeps its σ).
  HealthMonitorParams calibrated;
  calibrated.vitals.sigma_heading_rate = 0.123;
  const HealthMonitorParams same = ReadFrom("monitor:\n  vitals:\n    reference: observer\n", calibrated);
  EXPECT_EQ(same.vitals.sigma_heading_rate, 0.123);
}

TEST(VitalReferenceYaml, RoundTripOfBothReferences) {
  for (VitalReference r : {VitalReference::kRaw, VitalReference::kObserver}) {
    HealthMonitorParams p;
    p.vitals.SetReference(r);
    p.vitals.sigma_voltage_rate = 1.0 / 3.0;  // a constant that differs from both presets
    const HealthMonitorParams back = ReadFrom("monitor:\n" + WriteFields(HealthMonitorFields(), p, {}, 2));
    EXPECT_TRUE(back.vitals == p.vitals) << ToString(r);
  }
}

TEST(VitalReferenceYaml, BadValueNamesFileLineKeyAndAllowedValues) {
  const std::string e = ConfigErrorOf([] { ReadFrom("monitor:\n  vitals:\n    reference: command\n"); });
  EXPECT_NE(e.find("m.yaml:3:16"), std::string::npos) << e;
  EXPECT_NE(e.find("monitor.vitals.reference"), std::string::npos) << e;
  EXPECT_NE(e.find("raw|observer"), std::string::npos) << e;
  const std::string u = ConfigErrorOf([] { ReadFrom("monitor:\n  vitals:\n    referense: raw\n"); });
  EXPECT_NE(u.find("unknown key 'referense' in monitor.vitals"), std::string::npos) << u;
  EXPECT_NE(u.find("reference"), std::string::npos) << u;
}

}  // namespace
}  // namespace roverhm
