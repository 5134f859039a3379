// Does a 10° gyro offset raise an alarm, and when? Loads a run config (YAML, argv[1]), runs
// the mission with the health monitor and prints the first alarm of the adaptive heading
// threshold. A bad config is a roverhm::ConfigError naming file, line, column and key.
#include <cmath>
#include <cstdio>

#include "core/config/yaml_reader.h"
#include "mission/mission_runner.h"
#include "mission/run_config.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CONFIG.yaml\n", argv[0]);
    return 2;
  }
  try {
    const roverhm::RunConfig config = roverhm::LoadRunConfig(argv[1]);
    const roverhm::RunResult result = roverhm::RunMission(config);
    if (!result.ok()) {
      std::fprintf(stderr, "mission failed: %s\n", result.BriefReport().c_str());
      return 1;
    }
    const roverhm::DetectionResult& d = result.heading().adaptive;
    if (d.any_alarm)  // no alarm: any_alarm false, first_alarm_s NaN
      std::printf("first alarm at %.2f s (delay %.2f s)\n", d.first_alarm_s, d.detection_delay_s);
    else
      std::printf("no alarm\n");
    return 0;
  } catch (const roverhm::ConfigError& e) {
    std::fprintf(stderr, "config error: %s\n", e.what());
    return 1;
  }
}
