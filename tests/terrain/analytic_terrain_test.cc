#include "terrain/analytic_terrain.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

// The plane is evaluated in closed form: a few ulps of h ~ 1e3 m.
constexpr double kExact = 1e-12;
// Central differences of a linear function: only rounding, eps*|h|/step ~ 1e-16*1e3/1e-3.
constexpr double kFiniteDifferenceTolerance = 1e-9;

TEST(PlaneTerrainTest, SlopeAndAzimuthGiveExactGradient) {
  PlaneTerrainOptions options;
  options.height_at_origin_m = 12.5;
  options.slope_rad = 10.0 * M_PI / 180.0;
  options.uphill_azimuth_rad = M_PI / 2.0;  // uphill towards east
  const PlaneTerrain plane(options);
  const TerrainSample s = plane.Sample(3.0, 4.0);
  const double tan_slope = std::tan(options.slope_rad);
  EXPECT_NEAR(s.gradient.x(), 0.0, kExact);
  EXPECT_NEAR(s.gradient.y(), tan_slope, kExact);
  EXPECT_NEAR(s.height_m, 12.5 + 4.0 * tan_slope, kExact);
  EXPECT_NEAR(std::atan(s.gradient.norm()), options.slope_rad, kExact);
  EXPECT_TRUE(s.hessian.isZero(0.0));
  EXPECT_TRUE(s.valid);
}

TEST(PlaneTerrainTest, GradientMatchesFiniteDifferences) {
  PlaneTerrainOptions options;
  options.height_at_origin_m = -2500.0;
  options.slope_rad = 0.2;
  options.uphill_azimuth_rad = -2.0;
  const PlaneTerrain plane(options);
  const double step = 1e-3;
  for (const auto& [x, y] :
       {std::pair{0.0, 0.0}, std::pair{-37.0, 12.0}, std::pair{500.0, -80.0}}) {
    const TerrainSample s = plane.Sample(x, y);
    const double fd_x =
        (plane.Sample(x + step, y).height_m - plane.Sample(x - step, y).height_m) / (2 * step);
    const double fd_y =
        (plane.Sample(x, y + step).height_m - plane.Sample(x, y - step).height_m) / (2 * step);
    EXPECT_NEAR(s.gradient.x(), fd_x, kFiniteDifferenceTolerance);
    EXPECT_NEAR(s.gradient.y(), fd_y, kFiniteDifferenceTolerance);
  }
}

TEST(PlaneTerrainTest, FlatIsLevelAndValidOnlyInsideBounds) {
  const PlaneTerrain flat = PlaneTerrain::Flat(3.0);
  const TerrainSample inside = flat.Sample(100.0, -200.0);
  EXPECT_EQ(inside.height_m, 3.0);
  EXPECT_TRUE(inside.gradient.isZero(0.0));
  EXPECT_TRUE(inside.valid);
  const TerrainBounds b = flat.Bounds();
  EXPECT_GE(b.x_max_m - b.x_min_m, 1000.0);  // "large default" for physics tests
  const TerrainSample outside = flat.Sample(b.x_max_m + 1.0, 0.0);
  EXPECT_FALSE(outside.valid);
  EXPECT_EQ(outside.height_m, 3.0);
  EXPECT_NE(flat.BriefReport().find("flat"), std::string::npos);
}

TEST(PlaneTerrainTest, ValidateNamesOffendingField) {
  PlaneTerrainOptions options;
  options.slope_rad = M_PI / 2.0;
  try {
    options.Validate();
    FAIL() << "slope of 90 degrees accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slope_rad"), std::string::npos) << e.what();
  }
  options = {};
  options.bounds.x_max_m = options.bounds.x_min_m;
  EXPECT_THROW(PlaneTerrain{options}, std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
