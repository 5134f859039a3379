// Report of a Monte Carlo study: detection statistics per fault type, mission and threshold
// kind, false alarms per hour, the study's targets, minimum-health distributions and ROC
// curves, from the stored run records.
//
// Only runs with status ok enter the statistics; the others are counted per status. Every run
// is scored by the one rule of core/monitor/detection_metrics.h (ScoreRun): a faulty run is
// exactly one of false alarm (an alarm before the onset), detected within the window, missed.
// Per row (fault type × mission ("all" pools both) × residual (each family of
// core/monitor/residuals.h, or "any" = an alarm on any residual) × threshold kind):
//   false alarm        runs with an alarm before the onset (any alarm in a fault-free run) / runs
//   false alarms per hour   those runs / the runs' monitored time at risk (before the onset and
//                      their first false alarm), with Garwood's exact 95 % interval
//   detected           faulty runs detected within their scoring.detection.window_s / runs
//   missed             faulty runs with neither a false alarm nor a detection (count)
//   delay              median, p90 (nearest rank: the ⌈0.9 n⌉-th smallest) and max over the
//                      detected runs
//   within 1 s / 5 s   faulty runs detected within 1 s / 5 s / runs
// Isolation (fault type × mission, the adaptive detector's signature table, fault_isolation.h),
// scored twice: the final decision (after every revision; what the targets' *_isolated metrics
// read) and the first decision (the window after the first alarm; *_isolated_first):
//   accuracy           runs whose isolated class is the injected one / runs, and of those with
//                      the right wheel / side. An undetected run is isolated as "none" (wrong); a
//                      run that false-alarmed is wrong whatever its answer (ScoreIsolation);
//                      and the runs whose first decision was revised;
//   confusion matrices injected fault type (rows) × isolated answer (columns), counts, one of
//                      the final and one of the first decision; a run that false-alarmed is
//                      counted in the column "false alarm", not under the answer its false alarm
//                      decided.
// Headline (summary.md opens with it): per fault type, both missions pooled, the monitor as a
// whole (residual "any", adaptive): false alarms per run and per hour, detection within 1 s and
// 5 s, isolation; and one row "all runs" with the false alarms per hour of all the study's
// monitored pre-onset driving.
// Rates carry Wilson 95 % score intervals (core/monitor/detection_metrics.h), both bounds printed.
// Targets (studies/montecarlo/study_targets.h), when the study states them: measured rate, its
// interval, the bound that judges it (Wilson lower for "≥ p", upper for "≤ p"; Garwood upper for
// false alarms per hour) and met / missed; a target without runs is missed.
// Health: distribution (min, p10, median) of the per-run minimum of H — after onset for faulty
// runs (the start-up turn dominates the whole-run minimum), over the run for fault-free runs.
// ROC: for each threshold scale s of the study, false-alarm rate over the fault-free runs (or,
// if the study has none, over the faulty runs before onset) against the detection rate of each
// fault type (detected within the run's window under the rule), residual "any", adaptive vs
// static.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/monitor/detection_metrics.h"
#include "studies/montecarlo/run_record.h"
#include "studies/io/provenance.h"
#include "studies/montecarlo/study_targets.h"

namespace roverhm {

struct RateEstimate {
  long successes = 0, trials = 0;
  double rate = NAN;  // successes / trials (NaN when trials = 0)
  WilsonInterval ci;
};
RateEstimate EstimateRate(long successes, long trials);

struct ReportRow {
  std::string fault_type, mission, residual, kind;
  long runs = 0;
  RateEstimate false_alarm;           // alarm before the onset (fault-free: any alarm)
  PoissonRate false_alarms_per_hour;  // the same runs per hour of monitored pre-onset driving
  RateEstimate detection;  // detected within the run's window; faulty rows only (trials = 0 otherwise)
  long missed = 0;         // faulty rows: runs − false alarms − detected
  double delay_median_s = NAN, delay_p90_s = NAN, delay_max_s = NAN;
  RateEstimate within_1s, within_5s;  // faulty rows only
};

// False alarms of every ok run of the study (fault-free runs and the pre-onset parts of faulty
// runs), per residual and threshold kind.
struct PooledFalseAlarmRow {
  std::string residual, kind;
  long runs = 0;
  RateEstimate false_alarm;
  PoissonRate false_alarms_per_hour;
};

struct TargetRow {
  StudyTarget target;
  long runs = 0;
  RateEstimate rate;        // the rate metrics (trials = runs)
  PoissonRate per_hour;     // false_alarms_per_hour
  double measured = NAN;    // rate.rate or per_hour.per_hour
  double judged = NAN;      // the bound that judges it: lower (≥ p) or upper (≤ p) 95 % bound
  const char* judged_on = "";  // "Wilson lower" | "Wilson upper" | "Garwood upper"
  bool met = false;
};

struct IsolationRow {
  std::string fault_type, mission;
  long runs = 0;
  RateEstimate fault, wheel, side;  // the final decision: right class; and right wheel; and right side
  RateEstimate first_fault, first_wheel, first_side;  // the same of the first decision
  long revised = 0;                 // runs whose first decision was revised
};

// The confusion matrix's column of the runs that false-alarmed (their answer is not counted).
constexpr const char* kFalseAlarmColumn = "false alarm";

struct ConfusionMatrix {
  std::vector<std::string> injected, isolated;  // row and column labels
  std::vector<std::vector<long>> counts;        // [injected][isolated]
};

struct HealthRow {
  std::string fault_type;
  long runs = 0;
  double min = NAN, p10 = NAN, median = NAN;
  std::vector<double> values;  // sorted per-run minima (for the plot)
};

struct RocCurve {
  std::string fault_type, kind;   // residual "any"
  std::vector<double> scale, false_alarm_rate, detection_rate;
};

// One point of a ROC curve; scale 0 = none.
struct RocPoint {
  double scale = 0.0, false_alarm_rate = 0.0, detection_rate = 0.0;
};
// The point with the highest detection rate among those with a false-alarm rate ≤ the budget
// (the first such scale on ties; scale 0 if none is within the budget).
RocPoint BestWithinBudget(const RocCurve& c, double false_alarm_budget);

struct StudyReport {
  long total_runs = 0, ok_runs = 0;
  // Runs the study plans (0: unknown). Fewer stored runs make the report incomplete: its
  // headline says so (summary.md first line, summary.json runs.complete = false).
  long planned_runs = 0;
  bool Incomplete() const { return planned_runs > total_runs; }
  std::map<RunStatus, long> runs_by_status;
  std::vector<ReportRow> rows;
  std::vector<HealthRow> health;
  std::vector<RocCurve> roc;
  std::vector<IsolationRow> isolation;
  ConfusionMatrix confusion;        // the final decision, all missions
  ConfusionMatrix confusion_first;  // the first decision, all missions
  std::vector<PooledFalseAlarmRow> pooled_false_alarms;
  std::vector<TargetRow> targets;
  double wall_s_sum = 0.0, simulated_s_sum = 0.0;  // over stored runs

  nlohmann::json ToJson() const;
  std::string ToMarkdown() const;
  std::string ToCsv() const;
};

StudyReport MakeStudyReport(const std::vector<RunRecord>& runs, const std::vector<double>& roc_scales,
                            const std::vector<StudyTarget>& targets = {});

// summary.json, summary.md, summary.csv, roc.{png,svg}, health.{png,svg}, delay.{png,svg} in
// `dir`. A missing gnuplot is reported on stderr, not fatal.
// summary.json carries "provenance" and summary.md ends with its section (studies/io/provenance.h).
void WriteStudyReport(const StudyReport& report, const Provenance& provenance, const std::string& dir,
                      const std::string& title);

}  // namespace roverhm
