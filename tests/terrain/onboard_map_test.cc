#include "terrain/onboard_map.h"

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace roverhm {
namespace {

using Surface = std::function<double(double, double)>;

HeightGrid Grid(int rows, int cols, double dx, double dy, double x0, double y0, const Surface& f) {
  HeightGrid g;
  g.geometry = {x0, y0, dx, dy, rows, cols};
  g.heights_m.resize(static_cast<size_t>(rows) * cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) g.heights_m[static_cast<size_t>(r) * cols + c] = f(x0 + r * dx, y0 + c * dy);
  return g;
}

HeightField Field(HeightGrid g, HeightFieldInterpolation interpolation = HeightFieldInterpolation::kCatmullRom) {
  HeightFieldOptions o;
  o.interpolation = interpolation;
  return HeightField(std::move(g), o);
}

// A post's value is a weighted sum of ~100 samples of O(10 m) heights: a few ulps of 10 m each.
constexpr double kRoundingM = 1e-12;

class OnboardMapInterpolation : public ::testing::TestWithParam<HeightFieldInterpolation> {};

// Both interpolants reproduce planes and a symmetric footprint averages a plane to its centre
// value, so every post (border posts included, whose footprint is shrunk symmetrically) and
// every point of the map equals the plane. Source spacings 0.25 x 0.3 m and an origin off the
// map's posts make the footprints cut source cells at arbitrary places.
TEST_P(OnboardMapInterpolation, PlaneStaysThePlane) {
  const Surface plane = [](double x, double y) { return 1.5 + 0.2 * x - 0.1 * y; };
  const HeightField truth = Field(Grid(41, 35, 0.25, 0.3, -4.9, 2.05, plane), GetParam());
  const HeightField map = MakeOnboardMap(truth, 1.0);
  const GridGeometry& g = map.Geometry();
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
      ASSERT_NEAR(map.NodeHeight(r, c), plane(g.NodeX_m(r), g.NodeY_m(c)), kRoundingM) << r << "," << c;
  for (double x = -4.9; x <= 5.1; x += 0.37)
    for (double y = 2.05; y <= 12.25; y += 0.41) {
      const TerrainSample s = map.Sample(x, y);
      EXPECT_NEAR(s.height_m, plane(x, y), kRoundingM);
      EXPECT_NEAR(s.gradient.x(), 0.2, 1e-11);  // derivative of the interpolant: rounding / post
      EXPECT_NEAR(s.gradient.y(), -0.1, 1e-11);
    }
}

TEST_P(OnboardMapInterpolation, ConstantIsPreserved) {
  const HeightField truth = Field(Grid(33, 29, 0.25, 0.25, 0.0, 0.0, [](double, double) { return 3.25; }), GetParam());
  const HeightField map = MakeOnboardMap(truth, 1.0);
  for (double h : map.Heights()) ASSERT_NEAR(h, 3.25, kRoundingM);
  EXPECT_EQ(map.Options().interpolation, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Schemes, OnboardMapInterpolation,
                         ::testing::Values(HeightFieldInterpolation::kCatmullRom,
                                           HeightFieldInterpolation::kCubicBSpline));

// The map covers exactly the source's extent; its spacing is the largest <= the request that
// divides the extent.
TEST(OnboardMap, CoversTheSourceExtent) {
  const Surface flat = [](double, double) { return 0.0; };
  const HeightField whole = Field(Grid(321, 321, 0.25, 0.25, -40.0, -40.0, flat));
  const HeightField m1 = MakeOnboardMap(whole, 1.0);
  EXPECT_EQ(m1.Geometry().rows, 81);
  EXPECT_EQ(m1.Geometry().cols, 81);
  EXPECT_DOUBLE_EQ(m1.Geometry().spacing_x_m, 1.0);

  const HeightField odd = Field(Grid(41, 23, 0.25, 0.5, 3.0, -7.0, flat));  // 10 m x 11 m
  const HeightField m3 = MakeOnboardMap(odd, 3.0);
  EXPECT_EQ(m3.Geometry().rows, 5);  // ceil(10 / 3) = 4 intervals of 2.5 m
  EXPECT_EQ(m3.Geometry().cols, 5);  // ceil(11 / 3) = 4 intervals of 2.75 m
  EXPECT_DOUBLE_EQ(m3.Geometry().spacing_x_m, 2.5);
  EXPECT_DOUBLE_EQ(m3.Geometry().spacing_y_m, 2.75);
  const TerrainBounds a = odd.Bounds(), b = m3.Bounds();
  constexpr double kUlpsOfExtent = 1e-13;  // n·(L/n) rounds to L within a few ulps
  EXPECT_NEAR(b.x_min_m, a.x_min_m, kUlpsOfExtent);
  EXPECT_NEAR(b.x_max_m, a.x_max_m, kUlpsOfExtent);
  EXPECT_NEAR(b.y_min_m, a.y_min_m, kUlpsOfExtent);
  EXPECT_NEAR(b.y_max_m, a.y_max_m, kUlpsOfExtent);
  // A map spacing larger than the extent still keeps 3 posts per axis.
  EXPECT_EQ(MakeOnboardMap(odd, 100.0).Geometry().rows, 3);
}

// A spike at one source node is a feature narrower than the map's spacing. The Catmull-Rom
// kernel integrates to one source post and is supported on ±2 source posts (±0.5 m here, the
// footprint of the map post on the spike), so that post reads exactly H · (0.25 m)² / (1 m)²
// and its neighbours nothing: the feature keeps its volume, not its height.
TEST(OnboardMap, NarrowBumpKeepsOnlyItsVolume) {
  constexpr double kH = 0.12, kSource = 0.25, kSpacing = 1.0;
  HeightGrid g = Grid(81, 81, kSource, kSource, -10.0, -10.0, [](double, double) { return 0.0; });
  g.heights_m[40 * 81 + 40] = kH;  // node at (0, 0), a post of the 1 m map
  const HeightField map = MakeOnboardMap(Field(std::move(g)), kSpacing);
  const double factor = kSource * kSource / (kSpacing * kSpacing);
  EXPECT_NEAR(map.NodeHeight(10, 10), kH * factor, 1e-15);
  for (auto [r, c] : {std::pair{9, 10}, {11, 10}, {10, 9}, {10, 11}, {9, 9}, {11, 11}})
    EXPECT_NEAR(map.NodeHeight(r, c), 0.0, 1e-15) << r << "," << c;
}

// Relief at the post scale vanishes: a sinusoid of wavelength Δ sampled at Δ/4 has a periodic
// interpolant whose mean over any period is the mean of its four samples per period, zero.
TEST(OnboardMap, WavelengthOfOnePostVanishes) {
  const Surface ripple = [](double x, double y) {
    return 0.05 * std::sin(2 * M_PI * x + 0.3) + 0.03 * std::cos(2 * M_PI * y);
  };
  const HeightField map = MakeOnboardMap(Field(Grid(49, 49, 0.25, 0.25, 0.0, 0.0, ripple)), 1.0);
  const GridGeometry& g = map.Geometry();
  for (int r = 1; r + 1 < g.rows; ++r)
    for (int c = 1; c + 1 < g.cols; ++c) ASSERT_NEAR(map.NodeHeight(r, c), 0.0, 1e-14) << r << "," << c;
}

// The box average's gain on a sinusoid of wavelength λ is sin(πΔ/λ)/(πΔ/λ): 0.900 at λ = 4Δ.
// The source samples λ = 4 m at 0.05 m posts; its Catmull-Rom interpolant differs from the
// sinusoid by O((2π h / λ)³) ≈ 5e-4 of the amplitude, hence the tolerance.
TEST(OnboardMap, LongWavelengthPassesWithTheBoxGain) {
  constexpr double kA = 0.2, kLambda = 4.0, kSpacing = 1.0;
  const Surface wave = [](double x, double) { return kA * std::cos(2 * M_PI * x / kLambda); };
  const HeightField map = MakeOnboardMap(Field(Grid(321, 5, 0.05, 0.5, 0.0, 0.0, wave)), kSpacing);
  const double u = M_PI * kSpacing / kLambda, gain = std::sin(u) / u;
  const GridGeometry& g = map.Geometry();
  for (int r = 1; r + 1 < g.rows; ++r)
    EXPECT_NEAR(map.NodeHeight(r, 2), gain * wave(g.NodeX_m(r), 0.0), 5e-4 * kA) << r;
}

// A post whose footprint touches a source cell without data is no-data; posts whose footprint
// does not are the same as without the hole.
TEST(OnboardMap, NoDataUnderTheFootprintIsNoData) {
  const Surface hill = [](double x, double y) { return 0.3 * std::sin(0.2 * x) * std::cos(0.15 * y); };
  const HeightGrid full = Grid(81, 81, 0.25, 0.25, 0.0, 0.0, hill);
  HeightGrid holed = full;
  holed.heights_m[40 * 81 + 40] = std::numeric_limits<double>::quiet_NaN();  // node (10 m, 10 m)
  const HeightField a = MakeOnboardMap(Field(full), 1.0);
  const HeightField b = MakeOnboardMap(Field(holed), 1.0);
  EXPECT_EQ(a.NoDataNodeCount(), 0);
  // The hole invalidates the source cells whose 4x4 stencil holds it, x and y in [9.5, 10.5] m:
  // exactly the footprint of post (10, 10). Every other footprint samples other cells only.
  EXPECT_EQ(b.NoDataNodeCount(), 1);
  EXPECT_FALSE(b.NodeValid(10, 10));
  EXPECT_FALSE(b.Sample(10.0, 10.0).valid);
  for (int r = 0; r <= 20; ++r)
    for (int c = 0; c <= 20; ++c) {
      if (r == 10 && c == 10) continue;
      ASSERT_TRUE(b.NodeValid(r, c)) << r << "," << c;
      ASSERT_EQ(b.NodeHeight(r, c), a.NodeHeight(r, c)) << r << "," << c;
    }
}

TEST(OnboardMap, RejectsBadSpacingAndMapsWithoutData) {
  const HeightField truth = Field(Grid(9, 9, 0.25, 0.25, 0.0, 0.0, [](double, double) { return 0.0; }));
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      MakeOnboardMap(truth, bad);
      ADD_FAILURE() << "accepted spacing " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("spacing_m"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(MakeOnboardMap(truth, 1e-6), std::invalid_argument);  // 2e6 posts per axis
  HeightGrid one = Grid(3, 3, 1.0, 1.0, 0.0, 0.0, [](double, double) { return 0.0; });
  for (size_t k = 1; k < one.heights_m.size(); ++k) one.heights_m[k] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(MakeOnboardMap(Field(std::move(one)), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
