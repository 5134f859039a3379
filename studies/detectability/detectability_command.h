// `roverhm detectability STUDY.yaml`: the minimum detectable fault map (detectability_study.h).
#pragma once

#include <CLI/CLI.hpp>

namespace roverhm {

void AddDetectabilityCommand(CLI::App& app);

}  // namespace roverhm
