// Exit codes of `roverhm`: 0 means that the work was done, and every other outcome says which
// kind of "not done" it was, so that scripts and CI can trust the status without parsing text.
//
//   0  kExitDone          the command did what it was asked
//   1  kExitBadInput      bad usage or input: unknown flag, invalid value, a config, study, log
//                         or terrain file that cannot be read or validated, an output path that
//                         cannot be written (a file where a directory is needed, no permission)
//   2  kExitWorkFailed    the work ran but failed: the solver failed, the mission could not start,
//                         every run of a study failed or was invalid, a fit could not identify
//                         its parameters. Outputs already written stay (a failed run's
//                         timeseries.csv is evidence), the message on stderr says what failed.
//   3  kExitRefused       refused to write: the output exists and --force was not given, or
//                         another roverhm process is writing the same directory (lock)
//
// Commands signal 2 and 3 by throwing WorkFailedError / OutputRefusedError; every other
// std::exception is 1. studies/main.cc maps them (and CLI11's parse errors) to the codes.
#pragma once

#include <stdexcept>

namespace roverhm {

enum ExitCode : int {
  kExitDone = 0,
  kExitBadInput = 1,
  kExitWorkFailed = 2,
  kExitRefused = 3,
};

// The work was attempted and failed (exit code 2).
class WorkFailedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An output is protected: it exists without --force, or another process holds its lock (exit 3).
class OutputRefusedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The exit code that the exception `e` stands for (kExitWorkFailed, kExitRefused or
// kExitBadInput).
inline int ExitCodeOf(const std::exception& e) {
  if (dynamic_cast<const WorkFailedError*>(&e) != nullptr) return kExitWorkFailed;
  if (dynamic_cast<const OutputRefusedError*>(&e) != nullptr) return kExitRefused;
  return kExitBadInput;
}

}  // namespace roverhm
