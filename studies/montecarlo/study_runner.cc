#include "studies/montecarlo/study_runner.h"

#include <chrono>
#include <cstdlib>
#include <thread>

#ifdef ROVERHM_WITH_MPI
#include <mpi.h>
#endif

#include "mission/mission_runner.h"
#include "studies/io/exit_codes.h"
#include "studies/io/progress.h"

namespace roverhm {

std::string TerrainCache::KeyOf(const RunConfig& config) {
  const std::string y = WriteRunConfig(config);
  const size_t begin = y.find("\nterrain:\n");
  const size_t end = y.find("\nrover:", begin);
  if (begin == std::string::npos || end == std::string::npos)
    throw std::logic_error("WriteRunConfig: terrain section not found");
  return y.substr(begin, end - begin);
}

std::shared_ptr<const Terrain> TerrainCache::Get(const TerrainConfig& config,
                                                 const std::string& key) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = terrains_.find(key);
    if (it != terrains_.end()) return it->second;
  }
  // Built outside the lock (seconds for a large DTM); a rare duplicate build is harmless
  // because terrains are pure functions of their configuration.
  std::shared_ptr<const Terrain> t = BuildTerrain(config);
  std::lock_guard<std::mutex> lock(mutex_);
  return terrains_.emplace(key, std::move(t)).first->second;
}

StudyExecution ForEachRun(const std::vector<uint64_t>& indices, const RunVisitor& visit,
                          const StudyExecutionOptions& options) {
  if (options.threads < 1) throw std::invalid_argument("--threads must be >= 1");
  TerrainCache own_terrains;
  TerrainCache& terrains = options.terrains ? *options.terrains : own_terrains;
  const TerrainProvider terrain = [&](const RunConfig& c) {
    return terrains.Get(c.terrain, TerrainCache::KeyOf(c));
  };
  std::atomic<size_t> next{0};
  std::atomic<long> done{0}, failed{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  WorkerErrors fatal;  // the first exception of a worker, whole: its class is the exit code
  double simulated = 0.0;
  ProgressReporter progress(options.label, static_cast<double>(indices.size()), "runs",
                            options.progress);
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&]() {
    while (!stop) {
      if (options.stop_after >= 0 && done.load() >= options.stop_after) break;
      const size_t j = next++;
      if (j >= indices.size()) break;
      RunRecord rec;
      try {
        rec = visit(indices[j], terrain);
      } catch (...) {
        fatal.Capture();
        stop = true;
        break;
      }
      if (!rec.ok()) ++failed;
      std::lock_guard<std::mutex> lock(progress_mutex);
      simulated += rec.simulated_s;
      progress.Update(static_cast<double>(++done));
    }
  };
  std::vector<std::thread> pool;
  const int n = std::min<int>(options.threads, std::max<size_t>(indices.size(), 1));
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  progress.Finish();
  fatal.RethrowIfAny();
  StudyExecution ex;
  ex.executed = done;
  ex.failed = failed;
  ex.simulated_s = simulated;
  ex.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ex;
}

StudyExecution ExecuteRuns(const StudySpec& spec, const std::vector<uint64_t>& indices,
                           ResultStore& store, const StudyExecutionOptions& options) {
  return ForEachRun(
      indices,
      [&](uint64_t i, const TerrainProvider& terrain) {
        RunRecord rec = ExecuteStudyRun(spec, i, terrain);
        store.Insert(rec);
        return rec;
      },
      options);
}

std::vector<uint64_t> PendingRuns(const StudySpec& spec, const std::set<uint64_t>& stored,
                                  int rank, int size) {
  std::vector<uint64_t> all, mine;
  for (uint64_t i : spec.RunIndices())
    if (!stored.count(i)) all.push_back(i);
  for (size_t j = static_cast<size_t>(rank); j < all.size(); j += static_cast<size_t>(size))
    mine.push_back(all[j]);
  return mine;
}

// ---- MPI ----

namespace {
bool LaunchedByMpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

bool MpiWorld::Available() {
#ifdef ROVERHM_WITH_MPI
  return true;
#else
  return false;
#endif
}

MpiWorld::MpiWorld() {
#ifdef ROVERHM_WITH_MPI
  if (!LaunchedByMpirun()) return;
  int already = 0;
  MPI_Initialized(&already);
  if (!already) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    initialised_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#else
  if (LaunchedByMpirun())
    throw std::runtime_error(
        "started under mpirun, but this roverhm was built without MPI (configure with "
        "-DROVERHM_WITH_MPI=ON and an MPI installation)");
#endif
}

MpiWorld::~MpiWorld() {
#ifdef ROVERHM_WITH_MPI
  if (initialised_) MPI_Finalize();
#endif
}

void MpiWorld::Barrier() const {
#ifdef ROVERHM_WITH_MPI
  if (size_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

double MpiWorld::SumAll(double v) const {
#ifdef ROVERHM_WITH_MPI
  if (size_ > 1) {
    double sum = 0;
    MPI_Allreduce(&v, &sum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return sum;
  }
#endif
  return v;
}

bool MpiWorld::AllOk(bool ok) const {
#ifdef ROVERHM_WITH_MPI
  if (size_ > 1) {
    int in = ok ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return out == 1;
  }
#endif
  return ok;
}

}  // namespace roverhm
