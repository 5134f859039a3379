// Exit codes of `roverhm`: 0 means that the work was done, and every other outcome says which
// kind of "not done" it was, so that scripts and CI can trust the status without parsing text.
//
//   0  kExitDone          the command did what it was asked
//   1  kExitBadInput      bad usage or input: unknown flag, invalid value, a config, study, log
//                         or terrain file that cannot be read or validated, an output path that
//                         cannot be written (a file where a directory is needed, no permission),
//                         a size the input asks for beyond its limit
//   2  kExitWorkFailed    the work ran but failed: the solver failed, the mission could not start,
//                         every run of a study failed or was invalid, a fit could not identify
//                         its parameters, an output could not be written fully (disk full), the
//                         machine ran out of memory. Outputs already written stay (a failed
//                         run's timeseries.csv is evidence), the message on stderr says what
//                         failed.
//   3  kExitRefused       refused to write: the output exists and --force was not given, or
//                         another roverhm process is writing the same directory (lock)
//   4  kExitInternal      an internal error: a programmer error (std::logic_error other than
//                         the input errors below, or an exception that is no std::exception);
//                         the message asks for a bug report
//
// The classes (ExitCodeOf), not a default: WorkFailedError → 2, OutputRefusedError → 3;
// std::invalid_argument (ConfigError derives from it) and std::domain_error → 1 (input);
// every other std::logic_error → 4; std::bad_alloc → 2 ("out of memory": sizes the input drives
// are bounded before allocation, so this is the machine, not the input); every other
// std::runtime_error (I/O, solver, system errors) → 2. studies/main.cc maps them (and CLI11's
// parse errors, 1) to the codes. Worker pools carry the exception itself out of their threads
// (WorkerErrors), so its class and code survive.
#pragma once

#include <exception>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>

namespace roverhm {

enum ExitCode : int {
  kExitDone = 0,
  kExitBadInput = 1,
  kExitWorkFailed = 2,
  kExitRefused = 3,
  kExitInternal = 4,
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

// The exit code that the exception `e` stands for (file comment).
inline int ExitCodeOf(const std::exception& e) {
  if (dynamic_cast<const WorkFailedError*>(&e) != nullptr) return kExitWorkFailed;
  if (dynamic_cast<const OutputRefusedError*>(&e) != nullptr) return kExitRefused;
  if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) return kExitBadInput;
  if (dynamic_cast<const std::domain_error*>(&e) != nullptr) return kExitBadInput;
  if (dynamic_cast<const std::logic_error*>(&e) != nullptr) return kExitInternal;
  return kExitWorkFailed;  // std::runtime_error, std::bad_alloc, std::system_error, ...
}

// The word main prints before the message: "error" (1), "failed" (2), "refused" (3),
// "internal error" (4).
inline const char* ExitCodeWord(int code) {
  switch (code) {
    case kExitBadInput: return "error";
    case kExitWorkFailed: return "failed";
    case kExitRefused: return "refused";
    case kExitInternal: return "internal error";
    default: return "done";
  }
}

// Rethrows the exception `error` with `prefix` before its message, as an exception of the same
// exit-code class (std::bad_alloc as WorkFailedError "out of memory").
[[noreturn]] inline void RethrowWithContext(std::exception_ptr error, const std::string& prefix) {
  try {
    std::rethrow_exception(error);
  } catch (const std::bad_alloc&) {
    throw WorkFailedError(prefix + "out of memory");
  } catch (const std::exception& e) {
    const std::string what = prefix + e.what();
    switch (ExitCodeOf(e)) {
      case kExitBadInput: throw std::invalid_argument(what);
      case kExitRefused: throw OutputRefusedError(what);
      case kExitInternal: throw std::logic_error(what);
      default: throw WorkFailedError(what);
    }
  }
}

// The first exception thrown by the workers of a pool, kept whole (std::exception_ptr) so that
// its class, and so its exit code, reaches main. Thread-safe.
class WorkerErrors {
 public:
  // Call in a catch block: keeps std::current_exception() if it is the first.
  void Capture() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!first_) first_ = std::current_exception();
  }
  bool any() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return first_ != nullptr;
  }
  std::exception_ptr first() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return first_;
  }
  // Rethrows the first exception, if any.
  void RethrowIfAny() const {
    const std::exception_ptr e = first();
    if (e) std::rethrow_exception(e);
  }

 private:
  mutable std::mutex mutex_;
  std::exception_ptr first_;
};

}  // namespace roverhm
