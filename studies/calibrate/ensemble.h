// Ensembles for calibration and detector comparison: the runs of a study file executed on the
// worker pool (studies/montecarlo/study_runner.h), each kept as a RunTrace (calibration/
// run_trace.h) — the per-sample signals from which vitals, health, thresholds and CUSUM are
// replayed — next to its RunRecord (status, fault, detection with the parameters it was
// simulated with). With a TraceStore (studies/calibrate/trace_store.h) every run whose trace is
// stored under its key is read instead of simulated, and every simulated run is stored.
#pragma once

#include <string>
#include <vector>

#include "calibration/run_trace.h"
#include "studies/calibrate/trace_store.h"
#include "studies/montecarlo/run_record.h"
#include "studies/montecarlo/study_runner.h"
#include "studies/montecarlo/study_spec.h"

namespace roverhm {

struct Ensemble {
  std::vector<RunRecord> records;  // every run, ordered by run index (stored runs: the fields of
                                   // StoredRun only)
  std::vector<RunTrace> traces;    // the ok runs only, in the same order
  std::vector<uint64_t> trace_run_index;  // run index of traces[i]
  long reused = 0;                 // runs read from the store instead of simulated
  StudyExecution execution;
  // The record of traces[i] (records holds every run, traces only the ok ones).
  const RunRecord& RecordOf(size_t trace) const;
};

// Runs every run of `spec` (reading from `store` what it holds, when not null). Failed runs are
// kept in `records` and left out of `traces`.
Ensemble RunEnsemble(const StudySpec& spec, const StudyExecutionOptions& options,
                     const TraceStore* store = nullptr);

}  // namespace roverhm
