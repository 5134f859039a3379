// Map features under the rover (core/monitor/map_features.h): the plane fit through the 3 × 3
// patch and its RMS departure on a hand-built map whose answer is known in closed form, and the
// off-map rule.
#include "core/monitor/map_features.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

constexpr double kFeatureHandTol = 1e-12;  // nine O(1) heights summed and squared

// h = 0.1 x + 0.2 y + 3, with one bump of `bump` at exactly (x0, y0); no data for x > 50.
class BumpOnPlane final : public Terrain {
 public:
  BumpOnPlane(double x0, double y0, double bump) : x0_(x0), y0_(y0), bump_(bump) {}
  TerrainSample Sample(double x, double y) const override {
    TerrainSample s;
    s.height_m = 0.1 * x + 0.2 * y + 3.0 + (x == x0_ && y == y0_ ? bump_ : 0.0);
    s.valid = x <= 50.0;
    return s;
  }
  TerrainBounds Bounds() const override { return {-100, 50, -100, 100}; }
  std::string BriefReport() const override { return "bump on a plane"; }

 private:
  double x0_, y0_, bump_;
};

// The lattice is symmetric, so the bump at the centre moves neither slope; the plane's own
// heights fit exactly. S = |(0.1, 0.2)| = √0.05. The mean rises by bump/9 = 0.01, so the
// departures are 0.08 at the centre and −0.01 at the eight others: Q = √((0.0064 + 8·1e-4)/9)
// = √0.0008.
TEST(MapFeatures, PlaneFitAndRoughnessByHand) {
  const BumpOnPlane map(2.0, -1.0, 0.09);
  MapFeatureParams p;
  p.patch_spacing_m = 0.5;
  const MapFeatures f = CalcMapFeatures(map, 2.0, -1.0, p);
  EXPECT_NEAR(f.slope, std::sqrt(0.05), kFeatureHandTol);
  EXPECT_NEAR(f.roughness_m, std::sqrt(0.0008), kFeatureHandTol);
  // Away from the bump the plane is all there is.
  const MapFeatures plain = CalcMapFeatures(map, 10.0, 4.0, p);
  EXPECT_NEAR(plain.slope, std::sqrt(0.05), kFeatureHandTol);
  EXPECT_NEAR(plain.roughness_m, 0.0, 1e-12);  // rounding of O(1) heights, ~1e-16
}

// One lattice point without data: the map says nothing, both features are 0.
TEST(MapFeatures, OffTheMapIsTerrainBlind) {
  const BumpOnPlane map(0.0, 0.0, 0.0);
  const MapFeatures f = CalcMapFeatures(map, 49.5, 0.0, MapFeatureParams{});  // 50.5 is off
  EXPECT_EQ(f.slope, 0.0);
  EXPECT_EQ(f.roughness_m, 0.0);
  EXPECT_GT(CalcMapFeatures(map, 49.0, 0.0, MapFeatureParams{}).slope, 0.0);  // 50.0 is on
}

}  // namespace
}  // namespace roverhm
