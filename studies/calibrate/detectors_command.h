// `roverhm detectors STUDY.yaml`: the three tests of monitor.detector (adaptive threshold, static
// level, CUSUM; docs/model.md §7.9) compared on the same runs, by exact replay of stored traces
// (calibration/threshold_scoring.h) — no test influences a run before its first alarm.
//
// For each detector d and scale s of all its levels (s = 1: the levels of the monitor in force,
// e.g. --config calibration.yaml) the scoring rule of docs/model.md §8.1 gives, over the runs:
//   false alarms per hour   F(s) / A(s): F the runs that alarm before their onset (every alarm of
//                           a fault-free run), A the time at risk (active driving before the
//                           onset and before a first false alarm), in hours
//   fault-free false alarms the fraction of fault-free runs with an alarm
//   per group               detected within W (scoring.detection.window_s) and the mean delay of
//                           the detected runs
// Operating points: s = 1, and for each --rates value r the smallest s with F(s)/A(s) ≤ r (the
// detectors at equal false-alarm rate: a point of each one's ROC curve). The study's groups name
// the faults; read the rates of a group with its run count beside it.
// Writes DIR/summary.md and DIR/summary.csv (one row per detector × operating point × group).
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddDetectorsCommand(CLI::App& app);

}  // namespace roverhm
