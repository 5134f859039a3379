// Atomic file output: write to a temporary sibling, flush, then rename over the target, so a
// killed run never leaves a half-written file (rename(2) is atomic within one filesystem).
//
// Temporaries are named "<target>.tmp.<pid>.<n>", created exclusively (a file of that name left
// by an earlier process never blocks a write: the next n is taken). A process killed between
// creating and renaming one leaves it behind; such a leftover is *stale* once no process of that
// pid is alive: RemoveStaleTemporaries deletes those, and output-directory checks ignore every
// temporary (DirectoryHoldsOutputs), so a killed run does not make its directory "non-empty".
//
// Output paths are checked before the work that produces them (CheckOutputFile,
// CheckOutputDirectory), so a wrong --out or --report fails in a second, not after an ensemble.
#pragma once

#include <string>

namespace roverhm {

// Writes `contents` to `path` atomically. Throws std::runtime_error naming the path and the
// cause (errno) when a byte cannot be written (disk full: exit code 2), and OutputRefusedError
// when `path` exists and is not a regular file (or symbolic link): a device node, FIFO or
// socket is never replaced.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// True if `file_name` (no directory part) is a temporary of WriteFileAtomically:
// "<name>.tmp.<digits>" or "<name>.tmp.<digits>.<digits>".
bool IsAtomicTemporaryName(const std::string& file_name);

// Deletes the stale temporaries in `dir` (those whose pid is not a live process); returns how
// many. A missing directory has none.
int RemoveStaleTemporaries(const std::string& dir);

// Whether `dir` holds anything but WriteFileAtomically temporaries and a DirectoryLock file
// (studies/io/directory_lock.h): what "non-empty" means when protecting an output directory.
bool DirectoryHoldsOutputs(const std::string& dir);

// Checks, without writing, that `path` can be written as a file: it is not a directory, its
// parent (or the nearest existing ancestor, the parents being created later) is a writable
// directory. If `path` exists and !force, or exists and is not a regular file (a device, FIFO,
// socket; --force or not): OutputRefusedError (studies/io/exit_codes.h). Messages start with
// `flag` ("--out calibration.yaml: ..."). std::invalid_argument otherwise (exit code 1).
void CheckOutputFile(const std::string& flag, const std::string& path, bool force);

// Checks, without creating it, that `dir` is or can become a writable directory (it is a
// directory, or its nearest existing ancestor is a writable directory). Messages start with
// `flag`; throws std::invalid_argument.
void CheckOutputDirectory(const std::string& flag, const std::string& dir);

}  // namespace roverhm
