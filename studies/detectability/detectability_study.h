// Executes a detectability study (detectability_spec.h): the minimum detectable magnitude of
// each fault type per cell, by log-spaced bisection (bisection.h) with Monte Carlo runs at
// each step, on the worker pool and result store of `roverhm montecarlo`.
//
// What is searched. For a cell (setting × fault type), an alarm family f (alarm_rule.h:
// adaptive "alarm_*" or static "static_alarm_*" columns) and a window w:
//   P_f,w(m) = #{ok runs j: no alarm before the onset, first alarm at or after it within w}
//              / #{ok runs j}
// — the toolkit's one scoring rule (core/monitor/detection_metrics.h DetectedWithin) on each
// run's alarm facts (alarm_rule.h EvaluateRule)
// over the study's `runs` runs at magnitude m (only runs that ran to their end count, as in a
// Monte Carlo report). The detector is used as configured — its false-alarm rate is the
// study's fault-free level, measured per setting on fault-free runs with the same nuisance
// draws and noise and reported beside the answer: a run that false-alarms before the onset
// counts as not detected, so P ≤ 1 − (false-alarm rate) and a setting whose fault-free
// false-alarm rate exceeds 1 − p* has no detectable magnitude. The answer is the bisection's
// U: the smallest magnitude evaluated with P ≥ p*. Motor failure (no magnitude): P_f,w itself.
//
// Cost. Every evaluation re-simulates its runs (a fault changes the plant, and the thresholds
// adapt to the residuals, so stored traces cannot be replayed at another magnitude). The four
// bisections of a cell (2 families × 2 windows, say) share the bracket, so the runs of a tree
// node they both visit are simulated once. Each round runs the next node of every open
// bisection together on the pool; rounds ≤ 1 + bisection_steps.
//
// Store and resume. Each run is one record of a ResultStore (studies/montecarlo/result_store.h)
// under the index ((setting·8 + fault slot)·512 + node)·1000 + j (fault slot 0: fault-free,
// i + 1: faults[i]; node: bisection.h); its outcome under the alarm rule rides in the record's
// `sampled` map as detectability.<family>.false_alarm (0/1) and .delay_s (text, "nan": none),
// next to the resolved configuration (replay: `roverhm run`). The search is a deterministic
// function of the stored records, so a resumed study re-derives the same path, runs only the
// missing runs, and ends with the same answer as an uninterrupted one.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "studies/detectability/alarm_rule.h"
#include "studies/detectability/bisection.h"
#include "studies/detectability/detectability_spec.h"
#include "studies/montecarlo/result_store.h"
#include "studies/montecarlo/study_runner.h"

namespace roverhm {

// Store index of run j of (setting, fault slot, node); see the top comment.
uint64_t DetectabilityRunIndex(int setting, int fault_slot, int node, long j);

// A rate k/n (n = ok runs).
struct Count {
  long k = 0, n = 0;
  double rate() const { return n > 0 ? static_cast<double>(k) / static_cast<double>(n) : NAN; }
};

// Fault-free level of one setting and alarm family.
struct FaultFreeLevel {
  long runs = 0, failed = 0;             // records, of which not ok
  Count false_alarm;                     // alarm before the onset
  std::vector<Count> chance_detection;   // per window: "detected" with no fault (P at m = 0)
};

// One evaluation of a bisection (or the motor-failure probability).
struct NodeEvaluation {
  int node = 0;
  double magnitude = NAN;  // report unit
  Count detected;
};

struct CellAnswer {
  int fault = 0;      // index into spec.faults
  int setting = 0;    // index into spec.settings
  AlarmFamily family = AlarmFamily::kAdaptive;
  int window = 0;     // index into spec.windows_s
  BisectionResult bisection;          // magnitude faults
  std::vector<NodeEvaluation> evaluations;
  Count probability;                  // motor failure: P_f,w
};

struct DetectabilityResult {
  std::map<std::pair<int, AlarmFamily>, FaultFreeLevel> fault_free;  // (setting, family)
  std::vector<CellAnswer> cells;
  long stored_runs = 0, failed_runs = 0;
  double stored_wall_s = 0;   // sum of the per-run wall times of every stored run
  long executed = 0;          // runs executed by this call
  double wall_s = 0;          // of this call
  int rounds = 0;
};

// Runs the study (only the runs `store` does not hold yet) and derives the answers.
DetectabilityResult RunDetectabilityStudy(const DetectabilitySpec& spec, ResultStore& store,
                                          const StudyExecutionOptions& options);

}  // namespace roverhm
