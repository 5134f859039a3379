// The message of the ConfigError that f throws, or "" when it throws none: for tests that
// assert what a reader says about bad input.
#pragma once

#include <functional>
#include <string>

#include "core/config/yaml_reader.h"

namespace roverhm {

inline std::string ConfigErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace roverhm
