// Opening the result store of a study directory (DIR/study.sqlite) with the refusal semantics
// every store-backed study command shares (montecarlo, detectability):
//
//   store exists, no --resume   refused (exit 3) unless --force, which deletes it (and any MPI
//                               shards study.rank-R.sqlite left beside it) and starts over
//   no store, DIR not empty     refused (exit 3) unless --force: the directory may hold an
//                               earlier committed report or anything else
//   store exists, --resume      reopened; refused (exit 1) when its meta "fingerprint" is not
//                               the study's (a different study definition wrote it)
// The caller holds the directory lock (studies/io/directory_lock.h) for the command's life.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "studies/montecarlo/result_store.h"

namespace roverhm {

std::string StudyStorePath(const std::string& dir);  // DIR/study.sqlite

// MPI shards (study.rank-R.sqlite) in `dir`.
std::vector<std::string> LeftoverShards(const std::string& dir);

// Throws std::runtime_error when `store` holds a fingerprint other than `fingerprint`; `flag`
// names what reads it (--resume, --report-only).
void CheckStoreFingerprint(const ResultStore& store, const std::string& fingerprint,
                           const std::string& flag);

struct StudyStoreOptions {
  std::string dir;      // --out
  bool resume = false;  // --resume
  bool force = false;   // --force
};

// Creates or reopens DIR/study.sqlite as above and records `fingerprint` in its meta table.
std::unique_ptr<ResultStore> OpenStudyStore(const StudyStoreOptions& options,
                                            const std::string& fingerprint);

}  // namespace roverhm
