// TraceStore: a directory that keeps the RunTrace of every simulated run of an ensemble
// (calibrate, detectors), so that a later command on the same runs replays them instead of
// simulating them again. Replay is exact (calibration/run_trace.h), so a stored trace is as good
// as a fresh simulation for everything calibration and scoring compute.
//
// Layout: DIR/run-<index>.trace, one file per run, each written atomically as soon as its run
// has finished (a killed command keeps every run it completed). A file holds, in this order
// (little-endian, the host's IEEE doubles):
//   "roverhm-trace 1\n"                         magic and format version
//   key       (u64 length, bytes)               what the trace depends on (TraceKey)
//   record    run_index, group, seed, mission_kind, fault_type, fault_wheel, fault_onset_s,
//             fault_magnitude, status, config_yaml  (the RunRecord fields calibration reads)
//   trace     onset_s, sample_period_s, n, channel count, then the columns of RunTrace in
//             header order (t_s, active, 4 vital signals, residual and command of each
//             channel, map_slope, map_roughness_m), n values each
// A file is used only when its key equals the key of the run about to be simulated: the run's
// resolved configuration with the monitor reduced to what the trace columns depend on (the
// vital signals' source, reference, voltage signal and smoothing; the map patch). Thresholds,
// CUSUM, vitals' σ and the detector change nothing in a trace, so a calibration that changes
// them still reuses every stored run; any other change (seed, terrain, a sampled value, the
// rover, the code's format version) simulates the run again and replaces its file.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "calibration/run_trace.h"
#include "mission/run_config.h"
#include "studies/montecarlo/run_record.h"

namespace roverhm {

// What a run's trace depends on (header comment): WriteRunConfig of `config` with the monitor
// section reduced to its trace-relevant keys.
std::string TraceKey(const RunConfig& config);

struct StoredRun {
  RunRecord record;  // the fields named in the header comment; the rest default
  RunTrace trace;
};

class TraceStore {
 public:
  // Creates `dir` if needed. Throws std::invalid_argument when it cannot be a directory.
  explicit TraceStore(std::string dir);

  // The stored run `run_index` when its file exists and holds `key`; nullopt otherwise (no file,
  // another key, or a file of another format version). Throws std::runtime_error naming the file
  // when a file with the right header is truncated or malformed.
  std::optional<StoredRun> Load(uint64_t run_index, const std::string& key) const;
  // Writes the run's file atomically (replacing an older one).
  void Save(const std::string& key, const RunRecord& record, const RunTrace& trace) const;

  const std::string& dir() const { return dir_; }
  std::string PathOf(uint64_t run_index) const;

 private:
  std::string dir_;
};

}  // namespace roverhm
