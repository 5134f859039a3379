#include "core/sim/run_status.h"

#include <stdexcept>

namespace roverhm {

const char* ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kTimeLimit: return "time-limit";
    case RunStatus::kTipOverRoll: return "tip-over-roll";
    case RunStatus::kTipOverPitch: return "tip-over-pitch";
    case RunStatus::kLeftTerrain: return "left-terrain";
    case RunStatus::kSolverFailure: return "solver-failure";
    case RunStatus::kInvalidConfiguration: return "invalid-configuration";
    case RunStatus::kError: return "error";
  }
  return "?";
}

RunStatus ParseRunStatus(const std::string& text, const std::string& context) {
  std::string allowed;
  for (RunStatus s : kRunStatuses) {
    if (text == ToString(s)) return s;
    allowed += std::string(allowed.empty() ? "" : "|") + ToString(s);
  }
  throw std::invalid_argument(context + ": unknown run status '" + text + "' (expected " +
                              allowed + ")");
}

}  // namespace roverhm
