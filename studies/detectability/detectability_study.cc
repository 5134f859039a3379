#include "studies/detectability/detectability_study.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <stdexcept>
#include <tuple>

#include "core/config/number_text.h"
#include "studies/montecarlo/run_record.h"

namespace roverhm {

namespace {

constexpr uint64_t kFaultSlots = 8, kNodes = 512, kRunsPerNode = 1000;

struct Request {
  int setting, slot, node;
  bool operator<(const Request& o) const {
    return std::tie(setting, slot, node) < std::tie(o.setting, o.slot, o.node);
  }
};

std::string OutcomeKey(AlarmFamily f, const char* field) {
  return std::string("detectability.") + ToString(f) + "." + field;
}

// The alarm facts of a stored run under the alarm rule (false when the record lacks them). Every
// detectability run, fault-free ones included, is scored at its setting's onset.
bool ReadOutcome(const RunRecord& r, AlarmFamily f, AlarmOutcome& out) {
  const auto fa = r.sampled.find(OutcomeKey(f, "false_alarm"));
  const auto d = r.sampled.find(OutcomeKey(f, "delay_s"));
  if (fa == r.sampled.end() || d == r.sampled.end()) return false;
  out.fault_present = true;
  out.alarm_before_onset = fa->second == "1";
  out.delay_s = d->second == "nan" ? NAN : std::stod(d->second);
  return true;
}

class Records {
 public:
  explicit Records(std::vector<RunRecord> loaded) {
    for (RunRecord& r : loaded) records_.emplace(r.run_index, std::move(r));
  }
  void Add(const RunRecord& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    records_.emplace(r.run_index, r);
  }
  bool Has(uint64_t i) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return records_.count(i) > 0;
  }
  // Detections within `window` of the ok runs j < runs of a request.
  Count Detected(const Request& q, long runs, AlarmFamily f, double window) const {
    std::lock_guard<std::mutex> lock(mutex_);
    Count c;
    for (long j = 0; j < runs; ++j) {
      auto it = records_.find(DetectabilityRunIndex(q.setting, q.slot, q.node, j));
      AlarmOutcome d;
      if (it == records_.end() || !it->second.ok() || !ReadOutcome(it->second, f, d)) continue;
      ++c.n;
      c.k += DetectedWithin(d, window);
    }
    return c;
  }
  FaultFreeLevel Level(int setting, long runs, AlarmFamily f, const std::vector<double>& windows) const {
    std::lock_guard<std::mutex> lock(mutex_);
    FaultFreeLevel level;
    level.chance_detection.resize(windows.size());
    for (long j = 0; j < runs; ++j) {
      auto it = records_.find(DetectabilityRunIndex(setting, 0, 0, j));
      if (it == records_.end()) continue;
      ++level.runs;
      AlarmOutcome d;
      if (!it->second.ok() || !ReadOutcome(it->second, f, d)) {
        ++level.failed;
        continue;
      }
      ++level.false_alarm.n;
      level.false_alarm.k += IsFalseAlarm(d);
      for (size_t w = 0; w < windows.size(); ++w) {
        ++level.chance_detection[w].n;
        level.chance_detection[w].k += DetectedWithin(d, windows[w]);
      }
    }
    return level;
  }
  void Totals(DetectabilityResult& r) const {
    std::lock_guard<std::mutex> lock(mutex_);
    r.stored_runs = static_cast<long>(records_.size());
    for (const auto& [i, rec] : records_) {
      r.failed_runs += !rec.ok();
      r.stored_wall_s += rec.wall_s;
    }
  }

 private:
  mutable std::mutex mutex_;
  std::map<uint64_t, RunRecord> records_;
};

// One run: setting s's nuisance draw j with the request's fault, simulated and scored.
RunRecord ExecuteRequestRun(const DetectabilitySpec& spec, const Request& q, long j,
                            const TerrainProvider& terrain) {
  StudySpec study = spec.nuisance;  // group q.setting gets the fault; the rest is untouched
  const Setting& s = spec.settings[static_cast<size_t>(q.setting)];
  std::string label = "fault-free";
  if (q.slot > 0) {
    const FaultSweep& f = spec.faults[static_cast<size_t>(q.slot - 1)];
    const double m = f.has_magnitude ? BisectionNodeMagnitude(f.lo, f.hi, q.node) : 0.0;
    study.groups[static_cast<size_t>(q.setting)].config.faults = {f.MakeFault(m, s.onset_s)};
    label = f.Name() + (f.has_magnitude ? "@" + RoundTripText(m) : std::string());
  }
  AlarmOutcome outcome[2];
  const RunResultSink sink = [&](const StudyRun&, const RunResult& result) {
    if (!result.monitored) throw std::runtime_error("the run has no monitor block");
    for (AlarmFamily fam : kAlarmFamilies)
      outcome[int(fam)] = EvaluateRule(result.series, fam, s.onset_s);
  };
  RunRecord rec = ExecuteStudyRun(study, static_cast<uint64_t>(q.setting) * kRunsPerGroupStride +
                                             static_cast<uint64_t>(j),
                                  terrain, sink);
  rec.run_index = DetectabilityRunIndex(q.setting, q.slot, q.node, j);
  rec.group = study.groups[static_cast<size_t>(q.setting)].name + "/" + label;
  if (rec.ok())
    for (AlarmFamily fam : kAlarmFamilies) {
      rec.sampled[OutcomeKey(fam, "false_alarm")] = outcome[int(fam)].alarm_before_onset ? "1" : "0";
      rec.sampled[OutcomeKey(fam, "delay_s")] =
          std::isfinite(outcome[int(fam)].delay_s) ? RoundTripText(outcome[int(fam)].delay_s) : "nan";
    }
  return rec;
}

}  // namespace

uint64_t DetectabilityRunIndex(int setting, int fault_slot, int node, long j) {
  if (setting < 0 || fault_slot < 0 || static_cast<uint64_t>(fault_slot) >= kFaultSlots || node < 0 ||
      static_cast<uint64_t>(node) >= kNodes || j < 0 || static_cast<uint64_t>(j) >= kRunsPerNode)
    throw std::out_of_range("DetectabilityRunIndex: index out of range");
  return ((static_cast<uint64_t>(setting) * kFaultSlots + static_cast<uint64_t>(fault_slot)) * kNodes +
          static_cast<uint64_t>(node)) * kRunsPerNode + static_cast<uint64_t>(j);
}

DetectabilityResult RunDetectabilityStudy(const DetectabilitySpec& spec, ResultStore& store,
                                          const StudyExecutionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Records records(store.LoadAll());
  DetectabilityResult out;
  TerrainCache terrains;
  StudyExecutionOptions eo = options;
  eo.terrains = &terrains;

  // Open bisections: (fault, setting, family, window), magnitude faults only.
  struct Path {
    CellAnswer cell;
    LogBisection bisection;
  };
  std::vector<Path> paths;
  BisectionOptions bo;
  bo.steps = spec.bisection_steps;
  bo.probability = spec.probability;
  for (size_t f = 0; f < spec.faults.size(); ++f) {
    if (!spec.faults[f].has_magnitude) continue;
    bo.lo = spec.faults[f].lo;
    bo.hi = spec.faults[f].hi;
    for (size_t s = 0; s < spec.settings.size(); ++s)
      for (AlarmFamily fam : kAlarmFamilies)
        for (size_t w = 0; w < spec.windows_s.size(); ++w) {
          CellAnswer c;
          c.fault = static_cast<int>(f);
          c.setting = static_cast<int>(s);
          c.family = fam;
          c.window = static_cast<int>(w);
          paths.push_back({c, LogBisection(bo)});
        }
  }

  // Round 0 also holds the fault-free runs and the motor-failure runs (one node each).
  std::set<Request> requests;
  for (size_t s = 0; s < spec.settings.size(); ++s) {
    requests.insert({static_cast<int>(s), 0, 0});
    for (size_t f = 0; f < spec.faults.size(); ++f)
      if (!spec.faults[f].has_magnitude) requests.insert({static_cast<int>(s), static_cast<int>(f + 1), 0});
  }
  const int max_rounds = 1 + spec.bisection_steps;
  for (int round = 0;; ++round) {
    for (const Path& p : paths)
      if (!p.bisection.done()) requests.insert({p.cell.setting, p.cell.fault + 1, p.bisection.NextNode()});
    if (requests.empty()) break;
    std::vector<std::pair<Request, long>> pending;
    for (const Request& q : requests)
      for (long j = 0; j < spec.runs; ++j)
        if (!records.Has(DetectabilityRunIndex(q.setting, q.slot, q.node, j))) pending.push_back({q, j});
    long open = 0;
    for (const Path& p : paths) open += !p.bisection.done();
    if (options.progress || !pending.empty())
      std::fprintf(stderr, "detectability: round %d of at most %d: %ld bisections open, %zu magnitudes, %zu runs to run (%zu stored)\n",
                   round + 1, max_rounds, open, requests.size(), pending.size(),
                   requests.size() * static_cast<size_t>(spec.runs) - pending.size());
    if (!pending.empty()) {
      std::vector<uint64_t> indices;
      for (size_t i = 0; i < pending.size(); ++i) indices.push_back(i);  // positions in `pending`
      eo.label = "detectability round " + std::to_string(round + 1);
      const StudyExecution ex = ForEachRun(
          indices,
          [&](uint64_t i, const TerrainProvider& terrain) {
            const auto& [q, j] = pending[static_cast<size_t>(i)];
            RunRecord rec = ExecuteRequestRun(spec, q, j, terrain);
            store.Insert(rec);
            records.Add(rec);
            return rec;
          },
          eo);
      out.executed += ex.executed;
    }
    for (Path& p : paths) {
      if (p.bisection.done()) continue;
      const FaultSweep& f = spec.faults[static_cast<size_t>(p.cell.fault)];
      const Request q{p.cell.setting, p.cell.fault + 1, p.bisection.NextNode()};
      const Count c = records.Detected(q, spec.runs, p.cell.family, spec.windows_s[static_cast<size_t>(p.cell.window)]);
      p.cell.evaluations.push_back({q.node, BisectionNodeMagnitude(f.lo, f.hi, q.node), c});
      p.bisection.Report(c.rate());
    }
    requests.clear();
    out.rounds = round + 1;
  }

  for (Path& p : paths) {
    p.cell.bisection = p.bisection.result();
    out.cells.push_back(p.cell);
  }
  for (size_t f = 0; f < spec.faults.size(); ++f) {
    if (spec.faults[f].has_magnitude) continue;
    for (size_t s = 0; s < spec.settings.size(); ++s)
      for (AlarmFamily fam : kAlarmFamilies)
        for (size_t w = 0; w < spec.windows_s.size(); ++w) {
          CellAnswer c;
          c.fault = static_cast<int>(f);
          c.setting = static_cast<int>(s);
          c.family = fam;
          c.window = static_cast<int>(w);
          c.probability = records.Detected({c.setting, c.fault + 1, 0}, spec.runs, fam, spec.windows_s[w]);
          c.evaluations.push_back({0, NAN, c.probability});
          out.cells.push_back(c);
        }
  }
  for (size_t s = 0; s < spec.settings.size(); ++s)
    for (AlarmFamily fam : kAlarmFamilies)
      out.fault_free[{static_cast<int>(s), fam}] = records.Level(static_cast<int>(s), spec.runs, fam, spec.windows_s);
  records.Totals(out);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace roverhm
