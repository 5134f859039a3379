#include "terrain/slope_statistics.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "terrain/analytic_terrain.h"
#include "terrain/height_field.h"

namespace roverhm {
namespace {

constexpr double kAngleTolerance_deg = 1e-9;  // atan of an exact gradient; rounding only

TEST(SlopeStatisticsTest, ConstantSlopePlaneHasThatSlopeEverywhere) {
  PlaneTerrainOptions options;
  options.slope_rad = 5.0 * M_PI / 180.0;
  options.uphill_azimuth_rad = 0.7;
  options.bounds = {-10.0, 10.0, -5.0, 5.0};
  const SlopeStatistics s = ComputeSlopeStatistics(PlaneTerrain(options), 0.5);
  EXPECT_EQ(s.samples, 41 * 21);
  EXPECT_NEAR(s.mean_deg, 5.0, kAngleTolerance_deg);
  EXPECT_NEAR(s.p95_deg, 5.0, kAngleTolerance_deg);
  EXPECT_NEAR(s.max_deg, 5.0, kAngleTolerance_deg);
  EXPECT_EQ(s.fraction_above_10_deg, 0.0);
}

// A terrain whose slope at x = i (i = 0..99, one sample per metre along a line) is i/10 degrees,
// in shuffled order, so the nearest-rank percentiles are known exactly.
class RampedSlopes final : public Terrain {
 public:
  TerrainSample Sample(double x_m, double y_m) const override {
    const int i = static_cast<int>(std::lround(x_m));
    const int shuffled = (i * 37) % 100;  // 37 is coprime with 100: a permutation
    TerrainSample s;
    s.gradient = Eigen::Vector2d(std::tan(shuffled * 0.1 * M_PI / 180.0), 0.0);
    s.height_m = i;
    return s;
  }
  TerrainBounds Bounds() const override { return {0.0, 99.0, 0.0, 0.0}; }
  std::string BriefReport() const override { return "ramped slopes"; }
};

TEST(SlopeStatisticsTest, PercentilesAreNearestRank) {
  const SlopeStatistics s = ComputeSlopeStatistics(RampedSlopes(), 1.0);
  EXPECT_EQ(s.samples, 100);
  EXPECT_NEAR(s.mean_deg, 4.95, kAngleTolerance_deg);
  EXPECT_NEAR(s.p50_deg, 4.9, kAngleTolerance_deg);  // 50th smallest of 0.0, 0.1, ..., 9.9
  EXPECT_NEAR(s.p95_deg, 9.4, kAngleTolerance_deg);
  EXPECT_NEAR(s.p99_deg, 9.8, kAngleTolerance_deg);
  EXPECT_NEAR(s.max_deg, 9.9, kAngleTolerance_deg);
  EXPECT_EQ(s.fraction_above_10_deg, 0.0);
  EXPECT_NEAR(s.height_mean_m, 49.5, 1e-12);
  EXPECT_NEAR(s.height_rms_m, std::sqrt((100.0 * 100.0 - 1.0) / 12.0), 1e-12);  // discrete uniform
  EXPECT_EQ(s.height_min_m, 0.0);
  EXPECT_EQ(s.height_max_m, 99.0);
}

TEST(SlopeStatisticsTest, RejectsBadSpacingAndTerrainWithoutValidSamples) {
  const PlaneTerrain flat = PlaneTerrain::Flat();
  EXPECT_THROW(ComputeSlopeStatistics(flat, 0.0), std::invalid_argument);
  EXPECT_THROW(ComputeSlopeStatistics(flat, 1e-3), std::invalid_argument);  // 2e7 x 2e7 samples
  HeightGrid grid;
  grid.geometry = {0.0, 0.0, 1.0, 1.0, 3, 3};
  grid.heights_m = {0, 0, 0, 0, 1, 0, 0, 0, 0};
  grid.node_valid = {1, 0, 1, 0, 1, 0, 1, 0, 1};  // every cell touches no-data
  EXPECT_THROW(ComputeSlopeStatistics(HeightField(grid), 0.5), std::runtime_error);
}

}  // namespace
}  // namespace roverhm
