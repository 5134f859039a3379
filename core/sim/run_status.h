// RunStatus: how a simulated mission ended — a value, never an exception (a tipped-over rover
// or one that drove off the terrain is an outcome of the experiment, not an error).
//
//   completed               the rover collected its last waypoint
//   time-limit              the mission's duration_s elapsed first
//   tip-over-roll           the roll witness |phi| = tip-over limit fired (rover or observer)
//   tip-over-pitch          the pitch witness |theta| = tip-over limit fired
//   left-terrain            a wheel probe left the terrain data (terrain-margin witness, or
//                           a contact without valid data at a sample)
//   solver-failure          CVODE failed (the message names the flag and the time)
//   invalid-configuration   the run's configuration was rejected before it started
//   error                   anything else that stopped the run (e.g. an unreadable terrain)
// ToString gives the text above (summary.json "status", the Monte Carlo store's status
// column, reports); ParseRunStatus is its inverse. The rover's root witnesses map onto these
// statuses in RoverModel::RootStatus (core/plant/rover_model.h). This header depends on
// nothing else, so that the plant can name its witnesses' outcomes.
#pragma once

#include <array>
#include <string>

namespace roverhm {

enum class RunStatus {
  kCompleted,
  kTimeLimit,
  kTipOverRoll,
  kTipOverPitch,
  kLeftTerrain,
  kSolverFailure,
  kInvalidConfiguration,
  kError,
};

constexpr std::array<RunStatus, 8> kRunStatuses = {
    RunStatus::kCompleted,   RunStatus::kTimeLimit,     RunStatus::kTipOverRoll,
    RunStatus::kTipOverPitch, RunStatus::kLeftTerrain,  RunStatus::kSolverFailure,
    RunStatus::kInvalidConfiguration, RunStatus::kError};

const char* ToString(RunStatus status);
// Inverse of ToString; throws std::invalid_argument naming `context` (e.g. the store file and
// run index), the text found and the allowed values.
RunStatus ParseRunStatus(const std::string& text, const std::string& context);

// The mission ran to its end (completed, or out of time): its detection and health statistics
// are valid. Every other status stopped it early.
constexpr bool RanToEnd(RunStatus s) {
  return s == RunStatus::kCompleted || s == RunStatus::kTimeLimit;
}

}  // namespace roverhm
