// Synthetic terrain: the toolkit's embedded default ground, a seeded, Jezero-crater-floor-like
// height field, so no DTM has to be downloaded to run a scenario.
//
// The patch is size_x_m x size_y_m (rounded down to whole posts) centred on the local origin,
// with heights at spacing_m posts. Height at a node is the sum of three layers:
//
//  1. fBm relief (fractional Brownian motion by octave value noise). Octave k = 0, 1, ... has a
//     square lattice of spacing L_k = fbm_largest_wavelength_m / 2^k (randomly offset) holding
//     independent values uniform in [-1, 1], smoothed by the uniform cubic B-spline
//     (terrain/cubic_kernels.h), with amplitude fbm_gain^k; octaves run while
//     L_k >= fbm_smallest_wavelength_m. The sum is shifted to zero mean and scaled so that its
//     RMS over the nodes is exactly fbm_rms_m. Doubling the wavelength multiplies the amplitude by
//     1/fbm_gain, i.e. a Hurst exponent H = -log2(fbm_gain) (0.5 -> H = 1: slopes equally
//     distributed over octaves; larger gain = rougher at small scale).
//
//  2. Craters (crater_count of them): centres uniform over the patch, diameters D from the
//     truncated power law N(>D) ~ D^-b on [crater_min_diameter_m, crater_max_diameter_m],
//     b = crater_sfd_exponent (inverse CDF D = D_min (1 - u (1 - (D_min/D_max)^b))^(-1/b)),
//     depth d = q D with q uniform in [crater_depth_ratio_min, crater_depth_ratio_max]. With
//     rho = r / (D/2), a C^2 bowl plus raised rim:
//         dh = -d (1 - rho^2)^3 [rho < 1]  +  e d (1 - ((rho - 1)/w)^2)^3 [|rho - 1| < w],
//     e = crater_rim_height_ratio (rim height / depth), w = crater_rim_width_ratio (rim
//     half-width in radii). The floor lies d below the surroundings, the rim crest ~e d above.
//     Steepest bowl wall ~ atan(3.4 q): q = 0.08 gives ~15 degrees (degraded, Jezero-floor-like).
//
//  3. Rocks (rock_count): centres uniform, diameters from the power law as above with
//     rock_sfd_exponent on [rock_min_diameter_m, rock_max_diameter_m], height H = p D with p
//     uniform in [rock_height_ratio_min, rock_height_ratio_max], profile the C^2 bump
//     dh = H (1 - rho^2)^3 [rho < 1]. Rocks narrower than two posts would alias, hence the bound
//     rock_min_diameter_m >= 2 spacing_m.
//
// The defaults give an 80 m x 80 m patch at 0.25 m posts (321 x 321 nodes) with 0.4 m RMS
// relief; over seeds 1..8 the mean slope is 2.3-3.6 degrees, p95 4.4-7.0 degrees, 0.2-1.2% of
// the area steeper than 10 degrees (crater walls, rock flanks) and the steepest point 24-28
// degrees on a rock flank: no cliffs (tests/terrain check these bounds). Traversable by a ~0.5 m
// rover at 0.25 m/s, with an occasional crater wall or rock as an obstacle.
//
// Determinism: three independent streams (fBm, craters, rocks), each a std::mt19937_64 (whose
// output the C++ standard fixes exactly) seeded by SplitMix64 mixing of (seed, stream), turned
// into uniforms as (bits >> 11) * 2^-53 by this code, never by a <random> distribution.
// Draws per item are fixed (4 per crater, 4 per rock), so changing crater_count keeps the
// craters already drawn. The synthesis uses only +, -, *, / and sqrt (IEEE-exact) except the
// power-law inverse CDF (std::pow), whose last-ulp rounding may differ between C libraries.
#pragma once

#include <cstdint>
#include <string>

#include "terrain/height_field.h"

namespace roverhm {

struct SyntheticTerrainOptions {
  std::uint64_t seed = 1;   // any value
  double size_x_m = 80.0;   // extent along x (north), >= 2 spacing_m
  double size_y_m = 80.0;   // extent along y (east), >= 2 spacing_m
  double spacing_m = 0.25;  // post spacing, > 0; at most 20000 posts per axis

  double fbm_rms_m = 0.4;                  // RMS of the fBm layer, >= 0
  double fbm_largest_wavelength_m = 40.0;  // lattice spacing of octave 0, >= fbm_smallest_...
  double fbm_smallest_wavelength_m = 1.0;  // last octave's lattice spacing bound, >= 2 spacing_m
  double fbm_gain = 0.55;                  // amplitude ratio of successive octaves, in (0, 1]

  int crater_count = 6;                   // >= 0
  double crater_min_diameter_m = 2.0;     // >= 4 spacing_m
  double crater_max_diameter_m = 16.0;    // >= crater_min_diameter_m
  double crater_sfd_exponent = 2.0;       // b in N(>D) ~ D^-b, > 0
  double crater_depth_ratio_min = 0.03;   // depth / diameter, >= 0
  double crater_depth_ratio_max = 0.08;   // >= crater_depth_ratio_min, <= 0.5
  double crater_rim_height_ratio = 0.25;  // rim height / depth, >= 0
  double crater_rim_width_ratio = 0.5;    // rim half-width / radius, in (0, 1]

  int rock_count = 40;                  // >= 0
  double rock_min_diameter_m = 0.6;     // >= 2 spacing_m
  double rock_max_diameter_m = 1.6;     // >= rock_min_diameter_m
  double rock_sfd_exponent = 2.5;       // > 0
  double rock_height_ratio_min = 0.05;  // height / diameter, >= 0
  double rock_height_ratio_max = 0.12;  // >= rock_height_ratio_min, <= 1

  HeightFieldOptions height_field;  // interpolation of the generated nodes

  // Throws std::invalid_argument naming the offending field and its value.
  void Validate() const;
};

// Generates the terrain described above. BriefReport() reads "synthetic seed=<seed> ...".
HeightField MakeSyntheticTerrain(const SyntheticTerrainOptions& options = {});

}  // namespace roverhm
