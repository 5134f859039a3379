// PlaneTerrain: an exact planar terrain for physics tests (flat ground or a constant slope).
//
//     h(x, y) = height_at_origin_m + tan(slope_rad) * (x cos(uphill_azimuth_rad)
//                                                      + y sin(uphill_azimuth_rad))
//     grad h  = tan(slope_rad) * (cos(uphill_azimuth_rad), sin(uphill_azimuth_rad)),  Hessian = 0
//
// slope_rad is the angle between the plane and the horizontal (|grad h| = tan(slope_rad));
// uphill_azimuth_rad is the direction of steepest ascent measured from north (x) towards east
// (y), so pi/2 means "uphill towards east". Flat ground is slope_rad = 0 (PlaneTerrain::Flat).
// The formula holds everywhere; Sample() reports valid = false outside `bounds` (a large square
// by default) so tests can exercise the "rover left the map" path.
#pragma once

#include <string>

#include "terrain/terrain.h"

namespace roverhm {

struct PlaneTerrainOptions {
  double height_at_origin_m = 0.0;  // h(0, 0), finite
  double slope_rad = 0.0;           // inclination, in [0, pi/2)
  double uphill_azimuth_rad = 0.0;  // direction of steepest ascent from north towards east, finite
  TerrainBounds bounds{-1.0e4, 1.0e4, -1.0e4, 1.0e4};  // valid region, x_min < x_max, y_min < y_max
  // Throws std::invalid_argument naming the offending field and its value.
  void Validate() const;
};

class PlaneTerrain final : public Terrain {
 public:
  explicit PlaneTerrain(const PlaneTerrainOptions& options);
  // Horizontal ground at height_m.
  static PlaneTerrain Flat(double height_m = 0.0);

  TerrainSample Sample(double x_m, double y_m) const override;
  TerrainBounds Bounds() const override { return options_.bounds; }
  std::string BriefReport() const override;
  const PlaneTerrainOptions& Options() const { return options_; }

 private:
  PlaneTerrainOptions options_;
  Eigen::Vector2d gradient_;
};

}  // namespace roverhm
