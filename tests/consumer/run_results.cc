// What did the monitor see on this run? Loads a run config (YAML, argv[1]), runs the mission
// with the health monitor and prints every result a run produces: the verdict of each residual
// channel, family and the monitor as a whole for both thresholds, the isolated fault, health
// and the vitals, and the run re-scored with the one scoring rule.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "core/config/yaml_reader.h"        // ConfigError
#include "core/monitor/detection_metrics.h"  // DetectionResult, AlarmOutcome, ScoreRun
#include "core/monitor/fault_isolation.h"    // IsolationResult, IsolationDecision, ScoreIsolation
#include "core/monitor/residuals.h"          // channels: ChannelName, ChannelAt, UnitOf
#include "core/sim/signals.h"                // Signal: the columns of result.series
#include "mission/mission_runner.h"          // RunMission, RunResult
#include "mission/run_config.h"              // LoadRunConfig

namespace {

void PrintDetection(const char* name, const roverhm::ResidualDetection& d) {
  for (const auto& [kind, r] : {std::pair{"adaptive", &d.adaptive}, std::pair{"static", &d.fixed}}) {
    std::printf("  %-32s %-8s %-11s", name, kind, roverhm::ToString(r->verdict));
    if (r->any_alarm) std::printf(" first alarm %6.2f s", r->first_alarm_s);  // NaN without alarm
    if (r->detected) std::printf(" delay %.2f s", r->detection_delay_s);
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CONFIG.yaml\n", argv[0]);
    return 2;
  }
  try {
    const roverhm::RunConfig config = roverhm::LoadRunConfig(argv[1]);
    const roverhm::RunResult result = roverhm::RunMission(config);
    std::printf("run: %s\n", result.BriefReport().c_str());
    if (!result.ok() || !result.monitored) return 1;  // solver failure; or no observer: no monitor

    // Detection per channel (heading, velocity, 6 wheel speeds, 6 motor currents, 2 efforts),
    // per family of several channels (an alarm of any of them) and of the monitor as a whole.
    const roverhm::RunDetection& det = result.detection;
    for (int c = 0; c < config.monitor.ChannelsUsed(); ++c) {
      const std::string name = roverhm::ChannelName(c) + " [" + roverhm::UnitOf(roverhm::ChannelAt(c).family) + "]";
      PrintDetection(name.c_str(), det.channel[c]);
    }
    for (roverhm::ResidualFamily f : roverhm::kResidualFamilies)
      if (roverhm::ChannelCount(f) > 1 && config.monitor.actuator_residuals)
        PrintDetection(roverhm::ToString(f), det.of(f));
    PrintDetection("any", det.any);

    // Isolation: every decision (the first, then each revision by later evidence); the final
    // one is the answer. Fault class, and the wheel or side where it applies (-1 otherwise).
    for (const roverhm::IsolationDecision& d : result.isolation.decisions) {
      std::printf("isolation decision at %.2f s: %s", d.decided_s, d.fault.c_str());
      if (d.wheel >= 0) std::printf(", wheel %s", roverhm::WheelName(d.wheel));
      if (d.side >= 0) std::printf(", side %s", roverhm::SideName(d.side));
      std::printf(" (alarm at %.2f s; %s)\n", d.time_s, d.evidence.c_str());
    }
    const roverhm::IsolationDecision& iso = result.isolation.Final();
    std::printf("isolated: %s after %d revision(s)\n", iso.fault.c_str(), result.isolation.Revisions());

    // Health and the vitals: per-sample columns of the series (the columns of timeseries.csv).
    std::printf("health: min %.3f at %.2f s", result.health_min, result.health_min_time_s);
    if (std::isfinite(result.health_min_after_onset))  // NaN for a fault-free run
      std::printf(", after the onset min %.3f at %.2f s", result.health_min_after_onset,
                  result.health_min_after_onset_time_s);
    const long last = result.series.RowCount() - 1;
    std::printf("\nlast sample t = %.2f s:", result.series.At(last, result.series.Find(roverhm::Signal::kTime)));
    for (roverhm::Signal s : {roverhm::Signal::kVitalAccel, roverhm::Signal::kVitalDistanceRate,
                              roverhm::Signal::kVitalHeadingRate, roverhm::Signal::kVitalVoltageRate,
                              roverhm::Signal::kProbability, roverhm::Signal::kHealth})
      std::printf(" %s %.3f", roverhm::ColumnName(s).c_str(), result.series.At(last, result.series.Find(s)));
    std::printf("\n");

    // The scoring rule: the verdict is ScoreRun of the run's AlarmOutcome and the window W;
    // the same rule scores the OR of two detectors and the isolation answer.
    const double window_s = config.scoring.detection.window_s;
    const roverhm::AlarmOutcome& any = det.any.adaptive.alarms;
    const roverhm::AlarmOutcome paper =
        roverhm::EitherAlarm(result.heading().adaptive.alarms, result.velocity().adaptive.alarms);
    std::printf("scoring (W = %g s): any adaptive %s, heading or velocity adaptive %s\n", window_s,
                roverhm::ToString(roverhm::ScoreRun(any, window_s)),
                roverhm::ToString(roverhm::ScoreRun(paper, window_s)));
    if (!config.faults.empty()) {
      const roverhm::FaultSpec& f = config.faults.front();
      const int wheel = roverhm::IsWheelFault(f.type) ? roverhm::Index(f.wheel) : -1;
      const roverhm::IsolationScore s = roverhm::ScoreIsolation(iso, roverhm::ToString(f.type), wheel, any);
      const roverhm::IsolationScore s1 =
          roverhm::ScoreIsolation(result.isolation.First(), roverhm::ToString(f.type), wheel, any);
      std::printf("isolation against the injected %s: class %s, wheel %s, side %s (first decision: class %s, "
                  "wheel %s)\n", roverhm::ToString(f.type), s.fault ? "right" : "wrong", s.wheel ? "right" : "wrong",
                  s.side ? "right" : "wrong", s1.fault ? "right" : "wrong", s1.wheel ? "right" : "wrong");
    }
    return 0;
  } catch (const roverhm::ConfigError& e) {
    std::fprintf(stderr, "config error: %s\n", e.what());
    return 1;
  }
}
