// Output of one mission run: DIR/timeseries.csv (one row per sample, named columns with
// units) and DIR/summary.json (mission, detection per residual and threshold kind, health,
// solver statistics, the full resolved configuration). Both written atomically.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "mission/mission_runner.h"
#include "studies/io/provenance.h"

namespace roverhm {

// summary.json["provenance"] = provenance.ToJson() (studies/io/provenance.h).
nlohmann::json SummaryJson(const RunResult& result, const RunConfig& config, const Provenance& provenance);
void WriteRunOutputs(const RunResult& result, const RunConfig& config, const Provenance& provenance,
                     const std::string& dir);

// Prepares an output directory: creates it, refuses a non-empty existing one unless `force`,
// and checks that it is writable. Throws std::runtime_error with a clear message.
void PrepareOutputDirectory(const std::string& dir, bool force);

}  // namespace roverhm
