#include "core/guidance/los_guidance.h"

#include "core/config/validation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace roverhm {

const char* ToString(LosMode m) { return m == LosMode::kDirect ? "direct" : "lookahead"; }

LosMode ParseLosMode(const std::string& s, const std::string& option) {
  if (s == "direct") return LosMode::kDirect;
  if (s == "lookahead") return LosMode::kLookahead;
  throw std::invalid_argument(option + ": unknown value '" + s + "' (allowed: direct|lookahead)");
}

void LosGuidanceParams::Validate() const {
  if (!(acceptance_radius_m > 0) || !std::isfinite(acceptance_radius_m))
    ThrowInvalidField("guidance", "acceptance_radius_m", acceptance_radius_m, "finite > 0");
  if (!(lookahead_m > 0) || !std::isfinite(lookahead_m)) ThrowInvalidField("guidance", "lookahead_m", lookahead_m, "finite > 0");
  if (!(cruise_speed_m_s > 0) || !std::isfinite(cruise_speed_m_s))
    ThrowInvalidField("guidance", "cruise_speed_m_s", cruise_speed_m_s, "finite > 0");
}

LosGuidance::LosGuidance(const LosGuidanceParams& params, std::vector<Waypoint> waypoints,
                         Waypoint start)
    : params_(params), waypoints_(std::move(waypoints)), start_(start) {
  params_.Validate();
  if (waypoints_.empty()) throw std::invalid_argument("guidance: the mission has no waypoints");
  for (const Waypoint& w : waypoints_)
    if (!std::isfinite(w.x_m) || !std::isfinite(w.y_m))
      throw std::invalid_argument("guidance: waypoint coordinates must be finite");
}

GuidanceOutput LosGuidance::Update(double x_m, double y_m, int follow_active) {
  const int n = static_cast<int>(waypoints_.size());
  if (follow_active >= 0) active_ = std::min(follow_active, n);
  while (follow_active < 0 && active_ < n && std::hypot(waypoints_[active_].x_m - x_m,
                                   waypoints_[active_].y_m - y_m) < params_.acceptance_radius_m)
    ++active_;
  GuidanceOutput out;
  out.target_index = active_;
  out.complete = active_ >= n;
  const Waypoint& w = waypoints_[std::min(active_, n - 1)];
  out.target = w;
  const double dx = w.x_m - x_m, dy = w.y_m - y_m;
  out.distance_to_target_m = std::hypot(dx, dy);
  if (out.complete) {
    out.heading_ref_rad = std::atan2(dy, dx);
    out.speed_ref_m_s = 0.0;
    return out;
  }
  out.speed_ref_m_s = params_.cruise_speed_m_s;
  if (params_.mode == LosMode::kDirect) {
    out.heading_ref_rad = std::atan2(dy, dx);
  } else {
    const Waypoint& prev = active_ == 0 ? start_ : waypoints_[active_ - 1];
    const double alpha = std::atan2(w.y_m - prev.y_m, w.x_m - prev.x_m);
    // Cross-track error: position relative to the leg, rotated into the path frame.
    const double e = -(x_m - prev.x_m) * std::sin(alpha) + (y_m - prev.y_m) * std::cos(alpha);
    out.heading_ref_rad = alpha + std::atan2(-e, params_.lookahead_m);
  }
  return out;
}

}  // namespace roverhm
