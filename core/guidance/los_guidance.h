// Line-of-sight (LOS) guidance over a list of waypoints (Breivik & Fossen, 2003/2004).
//
// Heading reference toward the active waypoint w_j from the rover position p = (x, y), NED:
//   kDirect     ψ_ref = atan2(w_j,y − y, w_j,x − x)                     (paper's default)
//   kLookahead  ψ_ref = α_j + atan2(−e, Δ),   α_j = path angle of leg w_{j−1} → w_j,
//               e = cross-track error of p from the leg, Δ = lookahead distance > 0.
// A waypoint is collected when |w_j − p| < acceptance radius (the paper: half the rover
// length); the mission is complete after the last one. Speed reference: the cruise speed
// until complete, then 0.
#pragma once

#include <string>
#include <vector>

namespace roverhm {

struct Waypoint {
  double x_m = 0.0;  // north
  double y_m = 0.0;  // east
};

enum class LosMode { kDirect, kLookahead };
const char* ToString(LosMode m);
LosMode ParseLosMode(const std::string& s, const std::string& option);

struct LosGuidanceParams {
  LosMode mode = LosMode::kDirect;
  double acceptance_radius_m = 0.3;  // > 0; the mission config sets half the rover length
  double lookahead_m = 1.0;          // kLookahead only, > 0
  double cruise_speed_m_s = 0.25;    // paper's nominal speed, > 0
  void Validate() const;             // throws std::invalid_argument naming the field
};

struct GuidanceOutput {
  double heading_ref_rad = 0.0;
  double speed_ref_m_s = 0.0;
  int target_index = 0;              // index of the active waypoint (== count when complete)
  Waypoint target;                   // active waypoint (last one when complete)
  double distance_to_target_m = 0.0;
  bool complete = false;
};

// Discrete guidance state: which waypoint is active. Cheap to copy.
class LosGuidance {
 public:
  LosGuidance(const LosGuidanceParams& params, std::vector<Waypoint> waypoints, Waypoint start);
  // Updates the active waypoint from the (measured or true) position and returns the
  // references. Collecting several waypoints in one call is allowed.
  // follow_active: ≥ 0 makes this guidance a follower: the active waypoint is set to that
  // index (another vehicle's, clamped to the count) and this position collects nothing;
  // < 0 (default) collects on this position.
  GuidanceOutput Update(double x_m, double y_m, int follow_active = -1);
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  int active_index() const { return active_; }

 private:
  LosGuidanceParams params_;
  std::vector<Waypoint> waypoints_;
  Waypoint start_;
  int active_ = 0;
};

}  // namespace roverhm
