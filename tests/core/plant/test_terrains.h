// Small analytic terrains for the plant tests (curved surfaces with exact gradient and Hessian,
// which terrain/analytic_terrain.h's PlaneTerrain does not cover).
#pragma once

#include <cmath>
#include <string>

#include "terrain/terrain.h"

namespace roverhm {
namespace testing_terrain {

// h = amplitude sin(kx x + phase) cos(ky y) + slope_x x: a curved, tilted surface.
class WavyTerrain final : public Terrain {
 public:
  WavyTerrain(double amplitude_m, double kx_per_m, double ky_per_m, double phase_rad,
              double slope_x)
      : a_(amplitude_m), kx_(kx_per_m), ky_(ky_per_m), ph_(phase_rad), sx_(slope_x) {}
  TerrainSample Sample(double x, double y) const override {
    const double sx = std::sin(kx_ * x + ph_), cx = std::cos(kx_ * x + ph_);
    const double sy = std::sin(ky_ * y), cy = std::cos(ky_ * y);
    TerrainSample s;
    s.height_m = a_ * sx * cy + sx_ * x;
    s.gradient = {a_ * kx_ * cx * cy + sx_, -a_ * ky_ * sx * sy};
    s.hessian << -a_ * kx_ * kx_ * sx * cy, -a_ * kx_ * ky_ * cx * sy, -a_ * kx_ * ky_ * cx * sy,
        -a_ * ky_ * ky_ * sx * cy;
    return s;
  }
  TerrainBounds Bounds() const override { return {-1e4, 1e4, -1e4, 1e4}; }
  std::string BriefReport() const override { return "wavy test terrain"; }

 private:
  double a_, kx_, ky_, ph_, sx_;
};

// A Gaussian bump of height H and width sigma at (x0, y0) on flat ground.
class BumpTerrain final : public Terrain {
 public:
  BumpTerrain(double x0_m, double y0_m, double height_m, double sigma_m)
      : x0_(x0_m), y0_(y0_m), h_(height_m), s_(sigma_m) {}
  TerrainSample Sample(double x, double y) const override {
    const double dx = x - x0_, dy = y - y0_, s2 = s_ * s_;
    const double e = h_ * std::exp(-(dx * dx + dy * dy) / (2.0 * s2));
    TerrainSample s;
    s.height_m = e;
    s.gradient = {-dx / s2 * e, -dy / s2 * e};
    s.hessian << (dx * dx / s2 - 1.0) / s2 * e, dx * dy / (s2 * s2) * e, dx * dy / (s2 * s2) * e,
        (dy * dy / s2 - 1.0) / s2 * e;
    return s;
  }
  TerrainBounds Bounds() const override { return {-1e4, 1e4, -1e4, 1e4}; }
  std::string BriefReport() const override { return "bump test terrain"; }

 private:
  double x0_, y0_, h_, s_;
};

}  // namespace testing_terrain
}  // namespace roverhm
