// The roverhm executable of this build tree, which the command-line tests run as a process, and
// a quiet way to run it.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace roverhm {
namespace cli_test {

inline const std::string kRoverhm = std::string(ROVERHM_BINARY_DIR) + "/roverhm";

// Runs `roverhm ARGS` with its output discarded; returns its exit status (-1: it did not exit).
inline int RunRoverhmQuietly(const std::string& args) {
  const int rc = std::system((kRoverhm + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace cli_test
}  // namespace roverhm
