// The roverhm executable of this build tree, which the command-line tests run as a process.
#pragma once

#include <string>

namespace roverhm {
namespace cli_test {

inline const std::string kRoverhm = std::string(ROVERHM_BINARY_DIR) + "/roverhm";

}  // namespace cli_test
}  // namespace roverhm
