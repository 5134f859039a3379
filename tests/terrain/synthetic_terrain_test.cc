#include "terrain/synthetic_terrain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "terrain/slope_statistics.h"

namespace roverhm {
namespace {

// Statistics sampled at half-post spacing, so maxima between nodes are seen.
constexpr double kStatisticsSpacing_m = 0.125;

TEST(SyntheticTerrainTest, DefaultGridIsCentredEightyMetreSquare) {
  const HeightField field = MakeSyntheticTerrain();
  const GridGeometry& g = field.Geometry();
  EXPECT_EQ(g.rows, 321);
  EXPECT_EQ(g.cols, 321);
  EXPECT_DOUBLE_EQ(g.spacing_x_m, 0.25);
  EXPECT_DOUBLE_EQ(field.Bounds().x_min_m, -40.0);
  EXPECT_DOUBLE_EQ(field.Bounds().y_max_m, 40.0);
  EXPECT_EQ(field.NoDataNodeCount(), 0);
  EXPECT_NE(field.BriefReport().find("synthetic seed=1"), std::string::npos) << field.BriefReport();
}

TEST(SyntheticTerrainTest, SameSeedGivesIdenticalHeightsOtherSeedsDiffer) {
  SyntheticTerrainOptions options;
  options.seed = 12345;
  const HeightField a = MakeSyntheticTerrain(options);
  const HeightField b = MakeSyntheticTerrain(options);
  EXPECT_EQ(a.Heights(), b.Heights());  // bitwise
  options.seed = 12346;
  const HeightField c = MakeSyntheticTerrain(options);
  double largest_difference = 0.0;
  for (std::size_t k = 0; k < a.Heights().size(); ++k)
    largest_difference = std::max(largest_difference, std::abs(a.Heights()[k] - c.Heights()[k]));
  EXPECT_GT(largest_difference, 0.5);  // independent 0.4 m RMS surfaces
}

// Golden values for seed 1 with the default options: they pin the generator (stream
// derivation, uniform mapping, draw order, layer formulas) so results stay identical across
// platforms, compilers and refactors. Only std::pow in the power-law diameters may round
// differently in another C library (last ulp), which moves heights by far less than 1e-12 m.
TEST(SyntheticTerrainTest, DefaultTerrainMatchesGoldenValues) {
  constexpr double kGoldenTolerance_m = 1e-12;
  struct Node {
    int r, c;
    double h_m;
  };
  const Node golden[] = {{0, 0, -0.32323943575332337},
                         {160, 160, -0.08679049597211963},
                         {37, 291, 0.39857401972207052},
                         {320, 5, 0.45015738993449955},
                         {200, 77, -0.1903672040081579}};
  const HeightField field = MakeSyntheticTerrain();
  for (const Node& n : golden)
    EXPECT_NEAR(field.NodeHeight(n.r, n.c), n.h_m, kGoldenTolerance_m) << n.r << "," << n.c;
}

// The traversability promise of the header, over several seeds.
TEST(SyntheticTerrainTest, DefaultIsGentleAndCliffFree) {
  constexpr double kMaxMeanSlope_deg = 5.0;   // "mean slope a few degrees"
  constexpr double kMaxP95Slope_deg = 10.0;   // "mostly under 10 degrees"
  constexpr double kMaxSteepest_deg = 35.0;   // no cliffs: below loose-regolith repose angle
  constexpr double kMaxSteepFraction = 0.03;  // at most 3% of the area above 10 degrees
  constexpr double kRmsTolerance_m = 0.05;    // craters and rocks add to the 0.4 m fBm RMS
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SyntheticTerrainOptions options;
    options.seed = seed;
    const SlopeStatistics s =
        ComputeSlopeStatistics(MakeSyntheticTerrain(options), kStatisticsSpacing_m);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + s.BriefReport());
    EXPECT_GT(s.mean_deg, 1.0);  // not a flat plane either
    EXPECT_LT(s.mean_deg, kMaxMeanSlope_deg);
    EXPECT_LT(s.p95_deg, kMaxP95Slope_deg);
    EXPECT_LT(s.max_deg, kMaxSteepest_deg);
    EXPECT_LT(s.fraction_above_10_deg, kMaxSteepFraction);
    EXPECT_NEAR(s.height_rms_m, options.fbm_rms_m, kRmsTolerance_m);
  }
}

TEST(SyntheticTerrainTest, FbmLayerHasExactlyTheRequestedRms) {
  constexpr double kRmsTolerance_m = 1e-12;  // normalised by construction; rounding only
  SyntheticTerrainOptions options;
  options.crater_count = 0;
  options.rock_count = 0;
  options.fbm_rms_m = 0.3;
  options.size_x_m = 20.0;
  options.size_y_m = 30.0;
  const HeightField field = MakeSyntheticTerrain(options);
  double sum = 0.0, square_sum = 0.0;
  for (double h : field.Heights()) sum += h;
  const double mean = sum / field.Heights().size();
  for (double h : field.Heights()) square_sum += (h - mean) * (h - mean);
  EXPECT_NEAR(mean, 0.0, kRmsTolerance_m);
  EXPECT_NEAR(std::sqrt(square_sum / field.Heights().size()), 0.3, kRmsTolerance_m);
}

// Each crater draws a fixed number of uniforms from its own stream, so adding a crater leaves
// the others (and the fBm and rocks) untouched: the difference is one crater's footprint.
TEST(SyntheticTerrainTest, AddingACraterChangesOnlyItsFootprint) {
  SyntheticTerrainOptions options;
  options.size_x_m = options.size_y_m = 40.0;
  options.crater_count = 3;
  const HeightField three = MakeSyntheticTerrain(options);
  options.crater_count = 4;
  const HeightField four = MakeSyntheticTerrain(options);
  const GridGeometry& g = three.Geometry();
  int r_min = g.rows, r_max = -1, c_min = g.cols, c_max = -1;
  double deepest = 0.0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const double d = four.NodeHeight(r, c) - three.NodeHeight(r, c);
      if (d == 0.0) continue;
      r_min = std::min(r_min, r), r_max = std::max(r_max, r);
      c_min = std::min(c_min, c), c_max = std::max(c_max, c);
      deepest = std::min(deepest, d);
    }
  ASSERT_GE(r_max, 0) << "the fourth crater left no trace";
  const double footprint_limit_m =
      options.crater_max_diameter_m * (1.0 + options.crater_rim_width_ratio);
  EXPECT_LE((r_max - r_min) * g.spacing_x_m, footprint_limit_m);
  EXPECT_LE((c_max - c_min) * g.spacing_y_m, footprint_limit_m);
  EXPECT_LT(deepest, 0.0);  // a bowl
}

TEST(SyntheticTerrainTest, ValidateNamesOffendingField) {
  auto message = [](const SyntheticTerrainOptions& o) {
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  SyntheticTerrainOptions o;
  o.spacing_m = 0.0;
  EXPECT_NE(message(o).find("spacing_m = 0"), std::string::npos) << message(o);
  o = {};
  o.rock_min_diameter_m = 0.3;  // < 2 posts
  EXPECT_NE(message(o).find("rock_min_diameter_m"), std::string::npos) << message(o);
  o = {};
  o.fbm_gain = 1.5;
  EXPECT_NE(message(o).find("fbm_gain"), std::string::npos) << message(o);
  o = {};
  o.crater_depth_ratio_max = 0.01;  // below the minimum
  EXPECT_NE(message(o).find("crater_depth_ratio_max"), std::string::npos) << message(o);
  o = {};
  o.size_y_m = 0.3;
  EXPECT_THROW(MakeSyntheticTerrain(o), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
