// The built-in monitor defaults are the committed calibration of the default rover on the
// development set (results/calibration/calibration.yaml, written by `roverhm calibrate
// studies/evaluation/development.yaml --fit detector ...`, the calibration step of
// scripts/regenerate_results.sh). Every monitor key the file holds must equal the built-in
// default: when a model change moves the calibration, regenerating the file makes this test fail
// until scripts/calibration_defaults.py has copied the new values into the defaults
// (core/monitor/calibrated_defaults.cc), so the two never drift apart silently.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/monitor/health_monitor.h"
#include "mission/run_config.h"

namespace roverhm {
namespace {

TEST(CommittedCalibration, BuiltInDefaultsEqualIt) {
  const std::string path = std::string(ROVERHM_SOURCE_DIR) + "/results/calibration/calibration.yaml";
  // Until the committed file is that calibration (its first line names the command), there is
  // nothing to compare: say so rather than compare the defaults with another study's fit.
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  if (first.rfind("# roverhm calibrate studies/evaluation/development.yaml", 0) != 0 ||
      first.find("--fit detector") == std::string::npos)
    GTEST_SKIP() << path << " is not the development-set detector calibration yet (first line: '" << first
                 << "'); regenerate it with the calibration step of scripts/regenerate_results.sh, then run "
                    "scripts/calibration_defaults.py";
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
