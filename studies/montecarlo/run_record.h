// RunRecord: what a Monte Carlo study keeps of one run — enough to report detection and health
// statistics, draw ROC curves and replay the run alone with `roverhm run`.
//
// Status (core/sim/run_status.h; never stops a study): the run's RunStatus — completed or
// time-limit (the mission ran to its end), tip-over-roll, tip-over-pitch, left-terrain (the
// reason says who and when), solver-failure (flag name and time), invalid-configuration (the
// sampled configuration was rejected) or error (the run threw otherwise, e.g. its terrain
// could not be built). Only runs that ran to their end (ok()) enter rates and distributions;
// the others are counted per status.
//
// ROC data. A threshold scaled by s alarms where |R| > s·ΔR_tol (adaptive) or |R| > s·level
// (static). Thresholds do not feed back into the plant before an alarm, so for each scale of
// the study's grid the run's alarm series is re-evaluated from its own residual and threshold
// columns (core/monitor/detection_metrics.h, over the samples where the monitor is active):
// roc[residual][kind].false_alarm[j] and .delay_s[j] (NaN when not detected within the run's
// window under the scoring rule: a false-alarm run is never detected) per scale s_j.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <vector>

#include "mission/mission_runner.h"
#include "studies/montecarlo/study_spec.h"

namespace roverhm {

// What a study scores: each residual family (core/monitor/residuals.h; a family alarms when any
// of its channels does) and the monitor as a whole ("any": any channel).
enum class Residual { kHeading, kVelocity, kWheelSpeed, kMotorCurrent, kEffort, kAny };
constexpr int kResidualCount = 6;
enum class ThresholdKind { kAdaptive, kStatic };
constexpr Residual kResiduals[] = {Residual::kHeading,      Residual::kVelocity,
                                   Residual::kWheelSpeed,   Residual::kMotorCurrent,
                                   Residual::kEffort,       Residual::kAny};
constexpr ThresholdKind kThresholdKinds[] = {ThresholdKind::kAdaptive, ThresholdKind::kStatic};
// "heading" | "velocity" | "wheel_speed" | "motor_current" | "effort" | "any"
const char* ToString(Residual r);
const char* ToString(ThresholdKind k);  // "adaptive" | "static"

// The stored alarm facts of one residual group and threshold kind, scored by the rule of
// core/monitor/detection_metrics.h (ScoreRun) wherever they are read.
struct DetectionRecord {
  double first_alarm_s = NAN;  // NaN: no alarm
  AlarmOutcome alarms;         // false alarm (alarm before the onset) and δ of the first alarm at/after it
  double at_risk_s = 0.0;      // monitored time before the onset and the first false alarm
  bool detected = false;       // ScoreRun(alarms, the run's scoring.detection.window_s) == detected
  bool false_alarm() const { return IsFalseAlarm(alarms); }
};

// The record of a scored alarm series.
DetectionRecord MakeDetectionRecord(const DetectionResult& d);

struct RocRecord {
  std::vector<uint8_t> false_alarm;  // per scale
  std::vector<double> delay_s;       // per scale, NaN = not detected
};

struct RunRecord {
  uint64_t run_index = 0;
  std::string group;
  uint64_t seed = 0;               // study seed (with run_index: every random stream of the run)
  RunStatus status = RunStatus::kCompleted;
  std::string reason;              // the status's detail (message, flag name, exception text)
  std::string mission_kind;
  std::string fault_type = "none";
  std::string fault_wheel;         // wheel faults only
  double fault_onset_s = NAN, fault_magnitude = NAN;
  bool completed = false;
  double mission_time_s = NAN;     // completion time, or the time reached
  double health_min = NAN, health_min_time_s = NAN, health_min_after_onset = NAN;
  DetectionRecord detection[kResidualCount][2];  // [Residual][ThresholdKind]
  RocRecord roc[kResidualCount][2];
  // Fault isolation (core/monitor/fault_isolation.h): every decision of the signature table,
  // the first at t_a + window_s, then each revision; the final decision is the last.
  IsolationResult isolation;
  long steps = 0, rhs_evals = 0, jac_evals = 0;
  double wall_s = 0.0, simulated_s = 0.0;
  std::map<std::string, std::string> sampled;  // key → sampled value (text)
  std::string config_yaml;         // resolved RunConfig: `roverhm run FILE` replays the run

  bool ok() const { return RanToEnd(status); }
  DetectionRecord& at(Residual r, ThresholdKind k) { return detection[int(r)][int(k)]; }
  const DetectionRecord& at(Residual r, ThresholdKind k) const { return detection[int(r)][int(k)]; }
  // Equality of everything deterministic (all fields but wall_s).
  bool SameResult(const RunRecord& o) const;
};

// Supplies the (shared, read-only) terrain of a run's configuration; may be empty (each run
// builds its own).
using TerrainProvider = std::function<std::shared_ptr<const Terrain>(const RunConfig&)>;

// Called with the full result of a run that simulated (whatever its status), e.g. to keep its
// time series for calibration.
using RunResultSink = std::function<void(const StudyRun& run, const RunResult& result)>;

// Runs one study run (never throws: failures, including a terrain that cannot be built,
// become a status; an exception from `sink` is recorded the same way).
RunRecord ExecuteStudyRun(const StudySpec& spec, uint64_t run_index,
                          const TerrainProvider& terrain = {}, const RunResultSink& sink = {});

// Builds the record of a finished run.
RunRecord MakeRunRecord(const StudyRun& run, const RunResult& result,
                        const std::vector<double>& roc_scales);

}  // namespace roverhm
