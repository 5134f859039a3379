// Forward declaration of CLI11's App, for headers that only name it in a declaration
// (`void Register(CLI::App* cmd)`). CLI11 is header-only here and costs several CPU seconds of
// compile time in every translation unit that includes <CLI/CLI.hpp>, so only the .cc files that
// build options include it.
#pragma once

namespace CLI {
class App;
}  // namespace CLI
