// Targets of a Monte Carlo study: what the study sets out to show, judged in its report
// (studies/montecarlo/study_report.h, the "Targets" table of summary.md and summary.json).
//
// Study file (optional top-level list; every entry a mapping, unknown keys rejected, errors
// name file:line:col):
//
//   targets:
//     - {fault: gyro-offset, metric: within_1s, at_least: 0.99}
//     - {fault: gyro-offset, metric: within_1s, at_least: 0.99, magnitude_deg_at_least: 5}
//     - {fault: none, metric: false_alarm, at_most: 0.01}
//     - {metric: false_alarms_per_hour, at_most: 0.5}
//     - {fault: motor-failure, metric: wheel_isolated, at_least: 0.97}
//
// Keys of one target:
//   metric      required. What is measured, over the runs the target selects (status ok only),
//               each run scored by the one rule of core/monitor/detection_metrics.h:
//                 false_alarm            runs with an alarm before the onset (fault-free: any
//                                        alarm) / runs                               (at_most)
//                 false_alarms_per_hour  those runs / their monitored time at risk [1/h], the
//                                        pre-onset driving of every selected run     (at_most)
//                 detected               detected within the run's scoring.detection.window_s
//                                        / runs                                      (at_least)
//                 within_1s, within_5s   detected within 1 s / 5 s / runs            (at_least)
//                 class_isolated         isolated class right / runs, the FINAL decision (after
//                 wheel_isolated           its revisions); a run that false-alarmed is wrong
//                 side_isolated            (fault_isolation.h ScoreIsolation); wheel and side as
//                                          in the report's isolation table (at_least)
//                 class_isolated_first   the same of the FIRST decision (the window after the
//                 wheel_isolated_first     first alarm, before any revision)     (at_least)
//                 side_isolated_first
//   at_least    the bound p of a "≥ p" metric, in [0, 1]: met when the Wilson 95 % lower
//               bound is ≥ p.
//   at_most     the bound p of a "≤ p" metric: met when the upper bound is ≤ p — Wilson for
//               false_alarm (p in [0, 1]), Garwood's exact Poisson bound for
//               false_alarms_per_hour (p ≥ 0, per hour). Exactly one of at_least / at_most,
//               the one the metric takes.
//   fault       a fault type (gyro-offset, gyro-drift, motor-failure, motor-degradation,
//               friction) or none; absent: every run (false_alarm, false_alarms_per_hour and
//               the isolation metrics) or every faulty run (detected, within_*). The detection
//               metrics need a faulty type.
//   mission     straight | serpentine | waypoints; absent: every mission.
//   residual    heading | velocity | wheel_speed | motor_current | effort | any (default any):
//               the residual group whose alarms are scored (false_alarm*, detected, within_*).
//   threshold   adaptive | static (default adaptive), likewise. Isolation metrics take neither:
//               fault isolation reads the adaptive alarms of every residual.
//   magnitude_at_least, magnitude_at_most
//               keep the runs whose sampled fault magnitude (RunRecord::fault_magnitude, SI:
//               gyro-offset rad, gyro-drift rad/s, motor-degradation and friction fractions)
//               lies in the range (inclusive); needs a fault with a magnitude.
//   magnitude_deg_at_least, magnitude_deg_at_most
//               the same in degrees (deg, deg/s) for gyro-offset and gyro-drift; a bound is
//               given in one unit only.
// Targets do not change what is simulated: they are not part of the study's fingerprint, so a
// store can be re-reported (--report-only) under new targets.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/config/yaml_reader.h"

namespace roverhm {

enum class TargetMetric {
  kFalseAlarm,
  kFalseAlarmsPerHour,
  kDetected,
  kWithin1s,
  kWithin5s,
  kClassIsolated,
  kWheelIsolated,
  kSideIsolated,
  kClassIsolatedFirst,
  kWheelIsolatedFirst,
  kSideIsolatedFirst
};
// "false_alarm", "false_alarms_per_hour", "detected", "within_1s", "within_5s",
// "class_isolated", "wheel_isolated", "side_isolated", "class_isolated_first",
// "wheel_isolated_first", "side_isolated_first"
const char* ToString(TargetMetric m);
bool IsAtMostMetric(TargetMetric m);    // false_alarm, false_alarms_per_hour
bool IsDetectionMetric(TargetMetric m); // detected, within_1s, within_5s
bool IsIsolationMetric(TargetMetric m);

struct StudyTarget {
  TargetMetric metric = TargetMetric::kFalseAlarm;
  double bound = 0.0;                 // p of at_least (≥) or at_most (≤), by IsAtMostMetric
  std::optional<std::string> fault;   // a fault type name or "none"; nullopt: header comment
  std::optional<std::string> mission; // nullopt: every mission
  std::string residual = "any";       // run_record.h ToString(Residual)
  std::string threshold = "adaptive"; // "adaptive" | "static"
  double magnitude_min = -INFINITY, magnitude_max = INFINITY;  // SI, inclusive
  std::string where;                  // file:line:col of the entry
  // "gyro-offset, magnitude >= 5 deg: within_1s >= 0.99", for the report's table.
  std::string description;
};

// Reads the optional `targets` list of a study file (header comment); throws ConfigError
// naming file:line:col and the key.
std::vector<StudyTarget> ReadStudyTargets(YamlMap& root);

}  // namespace roverhm
