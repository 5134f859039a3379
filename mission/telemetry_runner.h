// MonitorTelemetry: the health monitor on a recorded log, from a RunConfig (the observer's
// rover, mission, terrain, monitor, solver) and a TelemetryLog (core/sim/telemetry_log.h) to
// a RunResult of the same shape RunMission returns — so that detection scoring, isolation and
// the run outputs apply unchanged. The config's rover is the observer's model (with
// config.mismatch, as in a simulated run) and config.observer_knowledge says what it knows
// (ObserverParameters, ObserverTerrain; the start from navigation is the log's first row:
// x_meas, y_meas and heading_est if logged, else heading_meas; `truth` is mission.start, the
// pose the operator gives). The config's faults are not simulated: the first
// onset only states when the fault is known to have started, for scoring detection delays
// (no fault: every alarm counts as a false alarm).
#pragma once

#include "core/sim/telemetry_log.h"
#include "mission/mission_runner.h"

namespace roverhm {

struct TelemetryRunResult {
  RunResult run;
  long held_samples = 0;  // sample instants bridged by holding the last row (dropped samples)
};

// config.observer must be closed_loop or open_loop. Throws std::invalid_argument otherwise.
TelemetryRunResult MonitorTelemetry(const RunConfig& config, const TelemetryLog& log,
                                    const RunOptions& options = {});

}  // namespace roverhm
