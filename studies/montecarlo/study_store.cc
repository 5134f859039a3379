#include "studies/montecarlo/study_store.h"

#include <filesystem>
#include <system_error>

#include "studies/io/atomic_file.h"
#include "studies/io/exit_codes.h"
#include "studies/run/run_outputs.h"

namespace roverhm {

namespace fs = std::filesystem;

std::string StudyStorePath(const std::string& dir) { return dir + "/study.sqlite"; }

std::vector<std::string> LeftoverShards(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("study.rank-", 0) == 0 && name.size() > 7 &&
        name.compare(name.size() - 7, 7, ".sqlite") == 0)
      out.push_back(e.path().string());
  }
  return out;
}

void CheckStoreFingerprint(const ResultStore& store, const std::string& fingerprint,
                           const std::string& flag) {
  const std::string fp = store.GetMeta("fingerprint");
  if (!fp.empty() && fp != fingerprint)
    throw std::invalid_argument(store.path() + " was written by a different study definition (fingerprint " +
                             fp + ", this study " + fingerprint + "): " + flag +
                             " needs the same study file, base config and --config; use another --out" +
                             (flag == "--resume" ? " or --force" : ""));
}

std::unique_ptr<ResultStore> OpenStudyStore(const StudyStoreOptions& o, const std::string& fingerprint) {
  const std::string store_path = StudyStorePath(o.dir);
  const bool exists = fs::exists(store_path);
  if (exists && !o.resume) {
    if (!o.force)
      throw OutputRefusedError("--out " + o.dir +
                               " already holds a study (use --resume to continue it, --force to start over)");
    for (const std::string& s : LeftoverShards(o.dir))
      for (const char* suf : {"", "-wal", "-shm"}) fs::remove(s + suf);
    for (const char* suf : {"", "-wal", "-shm"}) fs::remove(store_path + suf);
  }
  // A directory without a store may hold an earlier report (e.g. a committed results/
  // directory) or anything else: only --force lets the study write there.
  if (!exists && !o.force && DirectoryHoldsOutputs(o.dir))
    throw OutputRefusedError("--out " + o.dir +
                             " is not empty and holds no study (use --force to write the study there, "
                             "replacing its report files, or another --out)");
  // Checks the directory is writable (the lock has created it).
  if (!fs::exists(store_path)) PrepareOutputDirectory(o.dir, true);
  auto store = std::make_unique<ResultStore>(store_path);
  CheckStoreFingerprint(*store, fingerprint, "--resume");
  store->SetMeta("fingerprint", fingerprint);
  return store;
}

}  // namespace roverhm
