// Single-writer lock of an output directory (a run's --out, a Monte Carlo study directory):
// an exclusive flock(2) on DIR/.roverhm.lock, held for the life of the DirectoryLock (the
// command), so that a second roverhm process writing the same directory refuses at once
//     "--out DIR is being written by another roverhm process (pid N)"
// instead of interleaving files or SQLite transactions with the first.
//
// flock locks belong to the open file and vanish when the process dies (even by SIGKILL), so a
// killed writer never leaves a lock that blocks the next run; the file holds the writer's pid
// for the message only. On release the file is removed. Acquisition re-checks that the locked
// file is still the one at DIR/.roverhm.lock (a concurrent release may have unlinked it) and
// retries otherwise. NFS without lock support makes flock fail: refused with the reason.
#pragma once

#include <string>

namespace roverhm {

class DirectoryLock {
 public:
  static constexpr const char* kFileName = ".roverhm.lock";

  // Creates `dir` (and its parents) if missing and locks it. `flag` names the option in
  // messages ("--out"). Throws OutputRefusedError (studies/io/exit_codes.h) if another process
  // holds the lock, std::runtime_error if `dir` is not a directory or cannot be created/locked.
  DirectoryLock(const std::string& flag, const std::string& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  const std::string& path() const { return path_; }  // the lock file

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace roverhm
