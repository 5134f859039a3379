// What the observer's map says about the ground under the rover: its slope and its roughness at
// the map's own scale (docs/model.md §7.8). The monitor reads them to let each threshold's
// constant level grow where the map shows steep or rough ground (adaptive_threshold.h:
// th_c = c·(1 + β_s·S + β_q·Q)); they come from the map the observer drives on (the onboard map
// by default, observer.map), never from the true terrain of the run.
//
// Patch. The map is sampled at a 3 × 3 lattice of points centred on the rover, aligned with the
// map's axes, spaced d apart (`monitor.terrain.patch_spacing_m`, default 1 m = the default
// post spacing of the onboard map: the map holds no relief below its posts, so a finer patch
// would only read its interpolant):
//     h_ij = H(x + i d, y + j d),   i, j ∈ {−1, 0, 1}.
// The least-squares plane h ≈ a + b_x (x' − x) + b_y (y' − y) through the nine heights has, on
// this symmetric lattice, the closed form
//     a = mean h_ij,   b_x = Σ i·h_ij / (6 d),   b_y = Σ j·h_ij / (6 d)
// (Σ i² = 6 over the lattice, and the columns 1, i, j are orthogonal), and
//     S = √(b_x² + b_y²)                           slope: tan of the plane's tilt [1]
//     Q = √( (1/9) Σ (h_ij − a − b_x i d − b_y j d)² )   roughness: RMS departure from it [m].
// Why these two. The nominal residuals grow with the load the ground puts on the drive (on a
// slope the motors carry m g sin θ ≈ m g S for small θ, and every error in the observer's mass,
// motor constants or soil multiplies that load) and with relief the map does not hold (the real
// rover climbs rocks and sub-post bumps the observer never sees). S measures the first. For the
// second the map cannot see the unresolved relief itself, but on self-similar terrain (fBm, the
// synthetic terrain of docs/model.md §2.7) the relief below the post scale is proportional to
// the relief at it: the height variogram is 2γ(L) = C·L^{2H} at every scale, and Q at scale d
// estimates C locally.
//
// Off the map: when any of the nine points is outside the map or on no-data (Terrain::Sample
// valid = false) both features are 0 — the map says nothing there, and the threshold keeps its
// terrain-blind level.
#pragma once

#include "core/config/field_table.h"
#include "terrain/terrain.h"

namespace roverhm {

struct MapFeatures {
  double slope = 0.0;         // S, tan of the tilt of the plane through the patch [1]
  double roughness_m = 0.0;   // Q, RMS departure of the patch from that plane [m]
};

// Monitor parameters of the map features (`monitor.terrain`).
struct MapFeatureParams {
  double patch_spacing_m = 1.0;  // d, in (0, 100]
  bool operator==(const MapFeatureParams& o) const { return patch_spacing_m == o.patch_spacing_m; }
};
const FieldTable<MapFeatureParams>& MapFeatureFields();

// The features of `map` at (x_m, y_m) (header comment). Does not allocate.
MapFeatures CalcMapFeatures(const Terrain& map, double x_m, double y_m, const MapFeatureParams& p);

}  // namespace roverhm
