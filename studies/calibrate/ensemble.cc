#include "studies/calibrate/ensemble.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

namespace roverhm {

const RunRecord& Ensemble::RecordOf(size_t trace) const {
  const uint64_t index = trace_run_index.at(trace);
  const auto it = std::lower_bound(records.begin(), records.end(), index,
                                   [](const RunRecord& r, uint64_t i) { return r.run_index < i; });
  if (it == records.end() || it->run_index != index)
    throw std::logic_error("Ensemble::RecordOf: no record of run " + std::to_string(index));
  return *it;
}

Ensemble RunEnsemble(const StudySpec& spec, const StudyExecutionOptions& options, const TraceStore* store) {
  std::mutex mutex;
  std::map<uint64_t, RunRecord> records;
  std::map<uint64_t, RunTrace> traces;
  Ensemble e;
  e.execution = ForEachRun(
      spec.RunIndices(),
      [&](uint64_t i, const TerrainProvider& terrain) {
        std::string key;
        if (store) {
          key = TraceKey(MakeStudyRun(spec, i).config);
          if (std::optional<StoredRun> s = store->Load(i, key)) {
            std::lock_guard<std::mutex> lock(mutex);
            ++e.reused;
            traces.emplace(i, std::move(s->trace));
            records.emplace(i, s->record);
            return s->record;
          }
        }
        RunTrace trace;
        bool have_trace = false;
        RunRecord rec = ExecuteStudyRun(spec, i, terrain, [&](const StudyRun& run, const RunResult& r) {
          if (!r.monitored) return;
          const double onset = r.fault_onset_s ? *r.fault_onset_s : NAN;
          trace = RunTraceFromSeries(r.series, onset, run.config.sample_period_s);
          have_trace = true;
        });
        if (store && rec.ok() && have_trace) store->Save(key, rec, trace);
        std::lock_guard<std::mutex> lock(mutex);
        if (rec.ok() && have_trace) traces.emplace(i, std::move(trace));
        records.emplace(i, rec);
        return rec;
      },
      options);
  for (auto& [i, r] : records) e.records.push_back(std::move(r));
  for (auto& [i, t] : traces) {
    e.trace_run_index.push_back(i);
    e.traces.push_back(std::move(t));
  }
  return e;
}

}  // namespace roverhm
