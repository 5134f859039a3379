// Terrain: the ground surface under the rover, as a height field h(x, y).
//
// Frames: the local Earth-fixed frame is NED (x north, y east, z down), origin at the
// terrain's local reference point. Height h is measured UP, so the ground point below
// (x, y) is  z_NED = -h(x, y).  A Sample carries h with its gradient and Hessian so that
// contact models can be differentiated analytically (C^1 at least, C^2 piecewise for the
// bicubic height field). All lengths in metres.
#pragma once

#include <string>

#include <Eigen/Core>

namespace roverhm {

// Height and its derivatives at one horizontal point.
struct TerrainSample {
  double height_m = 0.0;                                 // h(x, y), up positive
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();    // (dh/dx, dh/dy), dimensionless
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();     // second derivatives, 1/m
  bool valid = true;  // false outside the terrain or on a no-data cell
};

// Axis-aligned horizontal extent of a terrain in local NED metres.
struct TerrainBounds {
  double x_min_m = 0.0, x_max_m = 0.0;  // north
  double y_min_m = 0.0, y_max_m = 0.0;  // east
  bool Contains(double x_m, double y_m, double margin_m = 0.0) const {
    return x_m >= x_min_m + margin_m && x_m <= x_max_m - margin_m &&
           y_m >= y_min_m + margin_m && y_m <= y_max_m - margin_m;
  }
};

class Terrain {
 public:
  virtual ~Terrain() = default;
  // Height, gradient and Hessian at (x_m, y_m). Thread-safe (const, no caching).
  virtual TerrainSample Sample(double x_m, double y_m) const = 0;
  virtual TerrainBounds Bounds() const = 0;
  // Short description for reports ("synthetic seed=7 64x64 m", "DTM file.IMG crop ...").
  virtual std::string BriefReport() const = 0;
};

}  // namespace roverhm
