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
// From results/calibration/calibration.yaml: roverhm calibrate studies/evaluation/development.yaml --fit detector: 1220 runs (400 fault-free, 820 faulty).
constexpr Calibrated kHeading{0.025299941240311943, 0.2, 0.5, 1.0, 5.548143263846957, 45.504271151663964, 0.5, 24.179750252800552, 0.2709962273733383};
constexpr Calibrated kVelocity{0.05293495125091684, 0.0, 0.5, 0.5, 22.19257305538783, 22.752135575831982, 0.1, 30.478273597860074, 0.18232592556956215};
constexpr Calibrated kWheelSpeed{0.11187914016514885, 0.0, 0.5, 1.0, 22.19257305538783, 22.752135575831982, 0.1, 52.994715492441685, 1.1865532600673006};
constexpr Calibrated kMotorCurrent{0.06901309522853838, 0.0, 0.5, 1.0, 0.0, 45.504271151663964, 0.1, 34.06103755059729, 0.2912133258347217};
constexpr Calibrated kEffort{0.2529194531739972, 0.0, 0.5, 0.5, 0.0, 91.00854230332793, 0.5, 28.20442783906182, 1.7777343639853271};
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
