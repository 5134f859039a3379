// Executes a Monte Carlo study: its runs on a thread pool (one integrator and workspace per
// run, so workers share nothing but the terrain cache and the result store), each finished run
// committed to the ResultStore at once, optionally split across MPI ranks.
//
// Determinism: a run's record depends only on (study, run index) — never on the thread or
// rank that executed it or on the order of execution — so the stored result set is identical
// for any thread count, between threaded and MPI runs, and between an interrupted-and-resumed
// study and an uninterrupted one (wall times excepted).
//
// MPI (when built with MPI and started under mpirun): rank 0 prepares the store (and merges
// shards left by a killed MPI run), every rank takes the pending runs j ≡ rank (mod size) and
// writes its own shard DIR/study.rank-R.sqlite, and rank 0 merges the shards when all are done.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "studies/montecarlo/result_store.h"
#include "studies/montecarlo/study_spec.h"
#include "terrain/terrain.h"

namespace roverhm {

// Terrains shared between runs with the same terrain configuration (built once, read-only).
class TerrainCache {
 public:
  std::shared_ptr<const Terrain> Get(const TerrainConfig& config, const std::string& key);
  // The part of a resolved RunConfig that defines its terrain (cache key).
  static std::string KeyOf(const RunConfig& config);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Terrain>> terrains_;
};

struct StudyExecutionOptions {
  int threads = 1;        // >= 1
  bool progress = true;   // progress bar / periodic lines on stderr
  std::string label = "montecarlo";
  // Test hook: stop taking new runs after this many have been stored (< 0: no limit). Runs
  // already started finish and are stored: what a kill between runs leaves behind.
  long stop_after = -1;
  // Terrains shared across calls (a study that runs in rounds, e.g. detectability); null: a
  // cache for this call only.
  TerrainCache* terrains = nullptr;
};

struct StudyExecution {
  long executed = 0;      // runs executed and stored by this call (this rank)
  long failed = 0;        // of which status != ok
  double wall_s = 0.0;
  double simulated_s = 0.0;
};

// What a worker does with one run: execute it and keep what it needs (thread-safe: called
// concurrently from the workers). Returns the run's record (status, simulated time).
using RunVisitor = std::function<RunRecord(uint64_t run_index, const TerrainProvider& terrain)>;

// Runs `visit` for every index on options.threads workers with a shared terrain cache and
// progress reporting; an exception from `visit` stops the pool and is rethrown.
StudyExecution ForEachRun(const std::vector<uint64_t>& indices, const RunVisitor& visit,
                          const StudyExecutionOptions& options);

// Runs `indices` of `spec` into `store` (ForEachRun with ExecuteStudyRun + Insert).
StudyExecution ExecuteRuns(const StudySpec& spec, const std::vector<uint64_t>& indices,
                           ResultStore& store, const StudyExecutionOptions& options);

// MPI world as seen by this process (size 1 when not under mpirun or built without MPI).
class MpiWorld {
 public:
  MpiWorld();   // initialises MPI when launched by mpirun and MPI is available
  ~MpiWorld();  // finalises it
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  void Barrier() const;
  // Sum of a value over ranks, on every rank.
  double SumAll(double v) const;
  // True if `ok` is true on every rank (used to fail all ranks together).
  bool AllOk(bool ok) const;
  static bool Available();  // built with MPI

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false;
};

// Pending run indices of rank `rank` of `size`: the study's indices not in `stored`, every
// size-th starting at rank.
std::vector<uint64_t> PendingRuns(const StudySpec& spec, const std::set<uint64_t>& stored,
                                  int rank, int size);

}  // namespace roverhm
