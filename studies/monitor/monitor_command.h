// `roverhm monitor LOG.csv [CONFIG...]`: the health monitor on recorded telemetry.
//
// Question: given a log of a real rover (not a simulation), when does the monitor alarm, and
// which fault does it isolate? Reads LOG.csv (the column contract of core/sim/telemetry_log.h;
// the timeseries.csv of `run` is one valid log) or a ROS 1 bag (studies/io/telemetry_input.h)
// and the run configuration layers (the observer's rover, mission, terrain, monitor; an optional
// `log:` section maps the log's own column names and units, log: {columns: {heading_meas:
// my_heading}, units: {heading_meas: deg}}, or a bag's topics, log: {topics: {...}});
// runs the observer (closed or open loop) and the monitor over the log with CVODE
// (mission/telemetry_runner.h); writes DIR/timeseries.csv, DIR/summary.json (detection,
// isolation, the log's statistics) and DIR/monitor.{png,svg} (residuals against thresholds,
// health); prints the detection table and the isolation line. Exit codes: studies/io/exit_codes.h.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/sim/telemetry_log.h"
#include "mission/run_config.h"
#include "studies/io/telemetry_input.h"

namespace roverhm {

void AddMonitorCommand(CLI::App& app);

// Applies the config layers in order and collects their `log:` sections. The result's log
// options take the configured sample period and the mission's waypoint count. Throws
// ConfigError / std::invalid_argument with file:line:col.
RunConfig ResolveMonitorConfig(const std::vector<std::string>& config_paths, LogSection& log);

// The fault onset `config` states, checked against the log's span [t_0, t_end] (its clock):
// outside it, std::invalid_argument naming faults[i].onset_s and the span.
void CheckOnsetInLog(const RunConfig& config, const TelemetryLog& log);

}  // namespace roverhm
