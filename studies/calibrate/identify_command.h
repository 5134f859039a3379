// `roverhm identify LOG.csv|BAG.bag [CONFIG.yaml] --out observer.yaml`: observer identification
// from a nominal telemetry log, CSV or ROS 1 bag (studies/io/telemetry_input.h; the config's `log:`
// section as for `monitor`), (calibration/observer_identification.h): Ceres fits the observer's
// model-error factors (mass, motor R, motor Kt = Ke, friction) so that the observer's rover
// model, driven open loop by the logged voltages, reproduces the logged speed and yaw rate.
// Writes a run-config overlay `observer: {mismatch: {...}}` (accepted by run, reproduce,
// montecarlo --config, calibrate/tune --config) and a summary.
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddIdentifyCommand(CLI::App& app);

}  // namespace roverhm
