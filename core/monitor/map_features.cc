#include "core/monitor/map_features.h"

#include <cmath>

namespace roverhm {

const FieldTable<MapFeatureParams>& MapFeatureFields() {
  static const FieldTable<MapFeatureParams> table = [] {
    using P = MapFeatureParams;
    FieldTable<P> t;
    t.push_back(Number<P>("patch_spacing_m", [](auto& p) -> auto& { return p.patch_spacing_m; }, "m",
                          Between(0, 100, true),
                          "spacing d of the 3 x 3 lattice of map heights around the rover from which the "
                          "map's slope and roughness under it are read (docs/model.md 7.8)"));
    return t;
  }();
  return table;
}

MapFeatures CalcMapFeatures(const Terrain& map, double x_m, double y_m, const MapFeatureParams& p) {
  const double d = p.patch_spacing_m;
  double h[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const TerrainSample s = map.Sample(x_m + (i - 1) * d, y_m + (j - 1) * d);
      if (!s.valid || !std::isfinite(s.height_m)) return {};
      h[i][j] = s.height_m;
    }
  double mean = 0.0, sx = 0.0, sy = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      mean += h[i][j];
      sx += (i - 1) * h[i][j];
      sy += (j - 1) * h[i][j];
    }
  mean /= 9.0;
  const double bx = sx / (6.0 * d), by = sy / (6.0 * d);
  double ss = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double e = h[i][j] - mean - bx * (i - 1) * d - by * (j - 1) * d;
      ss += e * e;
    }
  MapFeatures f;
  f.slope = std::hypot(bx, by);
  f.roughness_m = std::sqrt(ss / 9.0);
  return f;
}

}  // namespace roverhm
