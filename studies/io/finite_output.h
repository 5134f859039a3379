// No NaN reaches an output file where a number is required. A non-finite value there is a
// computation that went wrong (a parameter at the edge of its range, an overflow), not a
// result: the command fails (WorkFailedError, exit code 2) naming what and where, before the
// file is written, instead of writing "nan" or a JSON null that a reader would take as data.
//
// Where a missing value is legitimate it is written as such: the rover block of a monitored
// log holds NaN for the columns the log does not carry (core/sim/telemetry_system.h), and a
// JSON field without a value is an explicit null (nlohmann::json(nullptr)), never a NaN.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/sim/time_series.h"

namespace roverhm {

// Every cell of the observer and monitor blocks of `series` (the columns the toolkit computes)
// is finite; else WorkFailedError "<what>: column '<name>' is NaN at t = ... s (row r)".
void RequireFiniteComputedColumns(const TimeSeries& series, const std::string& what);

// Every number of `j` is finite; else WorkFailedError "<what>: <json path> is NaN".
void RequireFiniteJson(const nlohmann::json& j, const std::string& what);

// RequireFiniteJson(j, path), then WriteFileAtomically(path, j.dump(2) + "\n").
void WriteJsonAtomically(const std::string& path, const nlohmann::json& j);

}  // namespace roverhm
