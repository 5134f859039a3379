// The built-in monitor defaults are the committed calibration of the default rover on the
// development set (results/calibration/calibration.yaml, written by `roverhm calibrate
// studies/evaluation/development.yaml --fit detector ...`, the command in
// results/calibration/README.md). Every monitor key the file holds must equal the built-in
// default: when a model change moves the calibration, regenerating the file makes this test fail
// until the new values are copied into the defaults (core/monitor/adaptive_threshold.cc
// ThresholdParams::*Defaults, core/monitor/health_monitor.h static levels), so the two never
// drift apart silently.
#include <string>

#include <gtest/gtest.h>

#include "core/monitor/health_monitor.h"
#include "mission/run_config.h"

namespace roverhm {
namespace {

TEST(CommittedCalibration, BuiltInDefaultsEqualIt) {
  const std::string path = std::string(ROVERHM_SOURCE_DIR) + "/results/calibration/calibration.yaml";
  const RunConfig calibrated = LoadRunConfig(path);
  const RunConfig defaults;
  // Field by field first, so that a failure names the key and both values.
  for (const Field<RunConfig>& f : RunConfigFields()) {
    if (f.path.rfind("monitor.", 0) != 0) continue;
    EXPECT_EQ(f.write(defaults, 0).value_or(""), f.write(calibrated, 0).value_or("")) << f.path << ": built-in default vs " << path;
  }
  EXPECT_TRUE(calibrated.monitor == defaults.monitor);
}

}  // namespace
}  // namespace roverhm
