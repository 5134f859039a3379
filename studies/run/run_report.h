// What `run`, `simulate` and `reproduce` say about one mission, in one vocabulary.
//
// How the run ended (RunEnd), one word and a detail, the same on screen and in summary.md:
//   completed       the rover collected every waypoint ("completed at 71.84 s")
//   time limit      the integration reached mission.duration_s before the last waypoint
//   stopped         the simulation stopped the rover early: tip-over, left the terrain
//   solver failure  the integrator failed (flag and time in the detail)
// "completed" means the mission, never merely that the integrator reached its final time.
//
// The verdict of the monitor (FormatDetectionTable): the fault and its onset, the detection
// window, then one row per (residual, threshold kind) with the verdict of the toolkit's one
// scoring rule (core/monitor/detection_metrics.h ScoreRun):
//   fault run:       false alarm   an alarm before the onset: not a detection, whatever follows
//                                  (its delay is not scored)
//                    detected      no alarm before the onset, first alarm within the window
//                    missed        neither (a later alarm is shown with its delay, marked as
//                                  after the window)
//   fault-free run:  false alarm   any alarm
//                    no alarm
// The table is a function of a list of (residual name, ResidualDetection) rows so that further
// residuals are further rows.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mission/mission_runner.h"

namespace roverhm {

struct RunEnd {
  std::string word;    // "completed" | "time limit" | "stopped" | "solver failure"
  std::string detail;  // "at 71.84 s", "120 s reached before the last waypoint", ...
  std::string Text() const { return word + " (" + detail + ")"; }
};
RunEnd DescribeRunEnd(const RunResult& result);

// "motor-failure of the front-left wheel at 15 s", "gyro-offset 10 deg at 5 s", ... joined by
// "; " for several faults; "none (fault-free run)" without one.
std::string FaultText(const std::vector<FaultSpec>& faults);

// One verdict word of a detection (header comment): "detected", "missed", "false alarm",
// "no alarm".
std::string DetectionVerdict(const DetectionResult& d);

// The verdict with its time: "detected, delay 0.40 s", "missed, first alarm 56.84 s after the
// onset", "missed", "false alarm at 3.20 s" (fault-free), "false alarm at 8.50 s (before the
// onset)", "no alarm".
std::string BriefVerdict(const DetectionResult& d);

using DetectionRow = std::pair<std::string, ResidualDetection>;  // residual name, detection

// The fault line, the window line and the table (header comment); lines end in '\n'.
// onset_s: the first fault onset (none for a fault-free run); window_s: the missed-detection
// window (scoring.detection.window_s).
std::string FormatDetectionTable(const std::vector<FaultSpec>& faults,
                                 std::optional<double> onset_s, double window_s,
                                 const std::vector<DetectionRow>& rows);
// The final decision, "motor-failure, middle-left wheel, decided by the alarm at t = 12.00 s" or
// "none (no alarm)", and when it was revised " (revised at t = 14.02 s; first decision at
// t = 9.00 s: gyro-offset, decided by the alarm at t = 8.00 s; 1 revision)". One line.
std::string IsolationText(const IsolationResult& isolation);
// One line per decision ("  first decision at t = …: … (row 4, heading z = …)", "  revision at
// t = …: …"), each ending in '\n'.
std::string IsolationDecisionsText(const IsolationResult& isolation);

// IsolationText of a monitored run, with " (an alarm before the onset decided it: scored
// wrong)" when the adaptive alarms isolation reads false-alarmed before the onset.
std::string RunIsolationText(const RunResult& result);

// What `run` and `monitor` print of a monitored run: the detection table with one row per
// residual family the monitor ran and "any", then the "isolation: …" line (which says so when a
// false alarm before the onset decided the answer) and, when the decision was revised, every
// decision (IsolationDecisionsText).
std::string FormatMonitorVerdict(const RunResult& result, const RunConfig& config);

}  // namespace roverhm
