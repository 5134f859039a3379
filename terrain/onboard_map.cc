#include "terrain/onboard_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace roverhm {
namespace {

// A node line closer than this (in source posts) to a footprint's end is not a split point:
// the sliver it would cut off is integrated with its neighbour's polynomial, which differs from
// its own by O(sliver²) (the interpolant is C¹), instead of sampling a cell it barely touches.
constexpr double kSliverPosts = 1e-9;

// Points and weights (summing to 1) of the mean over [centre - half, centre + half] along one
// axis, exact for every piecewise cubic with knots at origin + k·spacing: 2-point Gauss-Legendre
// on each piece between knots. half = 0 (to a sliver) is the point value itself; `lo`..`hi` is the source's
// extent, into which a point on its border is pulled by a few ulps so that Sample() reports it
// as inside (the border coordinate recomputed from origin and spacing may round outside).
struct AxisRule {
  std::vector<double> point, weight;
};

AxisRule MeanRule(double centre, double half, double origin, double spacing, double lo, double hi) {
  AxisRule rule;
  const double sliver = kSliverPosts * spacing;
  if (half <= sliver) {
    // (x - origin) / spacing of a border coordinate is exact to a few ulps of |lo| + |hi|.
    const double inside = 16 * std::numeric_limits<double>::epsilon() * (std::abs(lo) + std::abs(hi));
    rule.point.push_back(std::clamp(centre, lo + inside, hi - inside));
    rule.weight.push_back(1.0);
    return rule;
  }
  const double a = centre - half, b = centre + half;
  std::vector<double> ends = {a};
  for (double k = std::floor((a - origin) / spacing) + 1.0;; k += 1.0) {
    const double line = origin + k * spacing;
    if (line >= b - sliver) break;
    if (line > a + sliver) ends.push_back(line);
  }
  ends.push_back(b);
  const double g = 0.5 / std::sqrt(3.0);  // Gauss points at the piece's mid ± g·width
  for (size_t p = 0; p + 1 < ends.size(); ++p) {
    const double mid = 0.5 * (ends[p] + ends[p + 1]), width = ends[p + 1] - ends[p];
    for (double sign : {-1.0, 1.0}) {
      rule.point.push_back(mid + sign * g * width);
      rule.weight.push_back(0.5 * width / (b - a));
    }
  }
  return rule;
}

// Intervals of one axis of extent `length` at requested spacing: ceil(length / spacing) (the
// 1e-9 keeps an exact multiple from rounding up), at least 2.
int IntervalCount(double length, double spacing_m) {
  const double n = std::max(2.0, std::ceil(length / spacing_m - 1e-9));
  if (n + 1 > kMaxOnboardMapPostsPerAxis) {
    std::ostringstream os;
    os << "onboard map: spacing_m = " << spacing_m << " gives " << n + 1 << " posts along an axis of "
       << length << " m (at most " << kMaxOnboardMapPostsPerAxis << ")";
    throw std::invalid_argument(os.str());
  }
  return static_cast<int>(n);
}

}  // namespace

HeightField MakeOnboardMap(const HeightField& truth, double spacing_m) {
  if (!(spacing_m > 0) || !std::isfinite(spacing_m)) {
    std::ostringstream os;
    os << "onboard map: spacing_m = " << spacing_m << " is invalid (allowed: finite > 0)";
    throw std::invalid_argument(os.str());
  }
  const GridGeometry& src = truth.Geometry();
  const TerrainBounds b = truth.Bounds();
  const int nx = IntervalCount(b.x_max_m - b.x_min_m, spacing_m);
  const int ny = IntervalCount(b.y_max_m - b.y_min_m, spacing_m);
  HeightGrid map;
  map.geometry.origin_x_m = b.x_min_m;
  map.geometry.origin_y_m = b.y_min_m;
  map.geometry.spacing_x_m = (b.x_max_m - b.x_min_m) / nx;
  map.geometry.spacing_y_m = (b.y_max_m - b.y_min_m) / ny;
  map.geometry.rows = nx + 1;
  map.geometry.cols = ny + 1;

  auto rules = [](int n, double origin, double post_spacing, double src_origin, double src_spacing,
                  double lo, double hi) {
    std::vector<AxisRule> r(static_cast<size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) {
      const double c = origin + i * post_spacing;
      const double half = std::max(0.0, std::min({0.5 * post_spacing, c - lo, hi - c}));
      r[static_cast<size_t>(i)] = MeanRule(c, half, src_origin, src_spacing, lo, hi);
    }
    return r;
  };
  const std::vector<AxisRule> rx = rules(nx, map.geometry.origin_x_m, map.geometry.spacing_x_m,
                                         src.origin_x_m, src.spacing_x_m, b.x_min_m, b.x_max_m);
  const std::vector<AxisRule> ry = rules(ny, map.geometry.origin_y_m, map.geometry.spacing_y_m,
                                         src.origin_y_m, src.spacing_y_m, b.y_min_m, b.y_max_m);

  map.heights_m.assign(static_cast<size_t>(nx + 1) * (ny + 1), 0.0);
  for (int i = 0; i <= nx; ++i) {
    const AxisRule& qx = rx[static_cast<size_t>(i)];
    for (int j = 0; j <= ny; ++j) {
      const AxisRule& qy = ry[static_cast<size_t>(j)];
      double mean = 0.0;
      bool valid = true;
      for (size_t p = 0; p < qx.point.size() && valid; ++p) {
        double line = 0.0;
        for (size_t q = 0; q < qy.point.size(); ++q) {
          const TerrainSample s = truth.Sample(qx.point[p], qy.point[q]);
          if (!s.valid) {
            valid = false;
            break;
          }
          line += qy.weight[q] * s.height_m;
        }
        mean += qx.weight[p] * line;
      }
      map.heights_m[static_cast<size_t>(i) * (ny + 1) + j] =
          valid ? mean : std::numeric_limits<double>::quiet_NaN();
    }
  }
  if (std::none_of(map.heights_m.begin(), map.heights_m.end(), [](double h) { return std::isfinite(h); })) {
    std::ostringstream os;
    os << "onboard map: spacing_m = " << spacing_m << ": no post of the map of " << truth.BriefReport()
       << " has valid data under its footprint";
    throw std::invalid_argument(os.str());
  }
  HeightFieldOptions options = truth.Options();
  options.fill = NoDataFill::kNone;
  std::ostringstream description;
  description.precision(4);
  description << "onboard map (footprint mean at " << spacing_m << " m) of " << truth.BriefReport() << ":";
  return HeightField(std::move(map), options, description.str());
}

}  // namespace roverhm
