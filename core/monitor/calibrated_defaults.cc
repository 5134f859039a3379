// The built-in detector constants of every residual family: the committed calibration of the
// default rover on the development set (docs/model.md §9.1), results/calibration/
// calibration.yaml. Everything `roverhm calibrate --fit detector` fits sits in kCalibrated
// below and nowhere else; scripts/calibration_defaults.py rewrites the table from the committed
// file, and tests/studies/calibrate/committed_calibration_test.cc fails when the two disagree.
// What calibrate does not fit stays here by hand: the HPF input (the command of the residual's
// quantity), the heading's angle unwrapping and demand gain g = 0.25 (with g = 1 the HPF of the
// commanded heading reaches ≈ 0.5 rad while the command sweeps through a serpentine turn, which
// hides a 5–15° gyro offset starting there; docs/model.md §7.2), the filter orders.
#include <stdexcept>

#include "core/monitor/adaptive_threshold.h"
#include "core/monitor/health_monitor.h"
#include "core/monitor/residuals.h"

namespace roverhm {

namespace {

struct Calibrated {
  double c, kappa, hpf_cutoff_hz, lpf_cutoff_hz, terrain_slope_gain, terrain_roughness_gain_per_m;
  double cusum_drift, cusum_threshold, static_level;
};

// BEGIN CALIBRATION (scripts/calibration_defaults.py)
// Not yet regenerated: the hand-set values of docs/model.md §7.4 and §7.7, terrain-blind, with
// the CUSUM at its unfitted start point.
constexpr Calibrated kHeading{0.017453292519943295, 0.3, 0.5, 1.0, 0.0, 0.0, 0.5, 5.0, 0.087266462599716474};
constexpr Calibrated kVelocity{0.025, 0.3, 0.5, 1.0, 0.0, 0.0, 0.5, 5.0, 0.05};
constexpr Calibrated kWheelSpeed{0.3, 0.3, 0.5, 1.0, 0.0, 0.0, 0.5, 5.0, 0.5};
constexpr Calibrated kMotorCurrent{0.1, 0.3, 0.5, 1.0, 0.0, 0.0, 0.5, 5.0, 0.15};
constexpr Calibrated kEffort{0.4, 0.3, 0.5, 1.0, 0.0, 0.0, 0.5, 5.0, 0.8};
// END CALIBRATION

const Calibrated& Of(ResidualFamily f) {
  switch (f) {
    case ResidualFamily::kHeading: return kHeading;
    case ResidualFamily::kVelocity: return kVelocity;
    case ResidualFamily::kWheelSpeed: return kWheelSpeed;
    case ResidualFamily::kMotorCurrent: return kMotorCurrent;
    case ResidualFamily::kEffort: return kEffort;
  }
  throw std::logic_error("calibrated defaults: unknown residual family");
}

ThresholdParams CommandInput(const Calibrated& k) {
  ThresholdParams p;
  p.c = k.c;
  p.kappa = k.kappa;
  p.hpf.cutoff_hz = k.hpf_cutoff_hz;
  p.lpf.cutoff_hz = k.lpf_cutoff_hz;
  p.terrain_slope_gain = k.terrain_slope_gain;
  p.terrain_roughness_gain_per_m = k.terrain_roughness_gain_per_m;
  p.cusum = {k.cusum_drift, k.cusum_threshold};
  p.input = ThresholdInput::kCommand;
  return p;
}

}  // namespace

ThresholdParams ThresholdParams::HeadingDefaults() {
  ThresholdParams p = CommandInput(kHeading);
  p.unwrap_angle = true;
  p.demand_gain = 0.25;
  return p;
}
ThresholdParams ThresholdParams::VelocityDefaults() { return CommandInput(kVelocity); }
ThresholdParams ThresholdParams::WheelSpeedDefaults() { return CommandInput(kWheelSpeed); }
ThresholdParams ThresholdParams::MotorCurrentDefaults() { return CommandInput(kMotorCurrent); }
ThresholdParams ThresholdParams::EffortDefaults() { return CommandInput(kEffort); }

StaticThreshold DefaultStaticThreshold(ResidualFamily f) { return {Of(f).static_level}; }

}  // namespace roverhm
