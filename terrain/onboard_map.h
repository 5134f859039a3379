// Onboard map: the terrain as a rover's onboard model knows it — a digital terrain model made
// from orbit, resampled from the true terrain the way such a DTM is made: heights on a grid of
// posts Δ apart, each the AREA AVERAGE of the true surface over the post's footprint (not a
// point sample), so relief below the post scale (decimetre rocks, sub-metre roughness) is
// absent. Orbital DTMs post at about 4 image pixels: HiRISE's 0.25-0.5 m images give 1-2 m
// posts (docs/model.md, "What the onboard model knows", with the sources).
//
// Posts. The map covers exactly the source's extent [x_min, x_max] x [y_min, y_max] (so that a
// rover and its observer leave the terrain at the same place): along x, n_x = max(2,
// ceil(L_x / Δ)) intervals of Δ_x = L_x / n_x <= Δ (L_x = x_max - x_min), posts at
// x_i = x_min + i Δ_x, i = 0..n_x; the same along y. Δ_x and Δ_y equal Δ when Δ divides the
// extent (the default 80 m synthetic patch at Δ = 1 m: 81 x 81 posts).
//
// Average. The value of post (i, j) is
//     H_ij = 1 / (4 a_x a_y) ∫_{x_i - a_x}^{x_i + a_x} ∫_{y_j - a_y}^{y_j + a_y} h(x, y) dy dx,
// with the footprint half-widths a_x = min(Δ_x / 2, x_i - x_min, x_max - x_i) (and a_y alike):
// the posts' footprints tile the extent, except on the outermost posts, where the footprint is
// shrunk symmetrically to stay inside the source (a post on the border line averages along the
// line only, a corner post is the point value). A symmetric footprint keeps every plane exact.
// h is the source's interpolant (terrain/height_field.h), a bicubic polynomial in every source
// cell, so the integral is evaluated exactly (to rounding): the footprint is split at the
// source's node lines and each piece integrated by 2 x 2-point Gauss-Legendre quadrature, exact
// for polynomials of degree <= 3 in each axis. The map is then a HeightField on those posts
// with the source's interpolation scheme.
//
// What the average keeps and removes. The footprint average is a convolution with a box of
// width Δ in each axis; on a sinusoid of wavelength λ along x it multiplies the amplitude by
//     G(λ) = sin(π Δ / λ) / (π Δ / λ),
// e.g. G = 0.984 at λ = 10 Δ, 0.90 at 4 Δ, 0.64 at 2 Δ, 0 at λ = Δ (and at Δ/2, Δ/3, ...), and
// |G| <= 0.22 for every λ < Δ (the largest side lobe of sin u / u); the 2-D response is
// G(λ_x) G(λ_y). Sampling at Δ then folds what is left below 2 Δ onto longer wavelengths, and
// the map's interpolant smooths again between posts. A compact feature inside one footprint
// keeps only its volume: the post reads V / Δ² instead of the feature's height — a rock of
// diameter D and height H with the synthetic terrain's profile H (1 - ρ²)³ has V = π D² H / 16,
// so its height is multiplied by π D² / (16 Δ²) ≈ 0.20 (D / Δ)², 0.07 for D = 0.6 m at Δ = 1 m
// (less when the rock straddles posts). Means, planes and slopes at scales of several Δ pass.
//
// No-data. A post whose footprint touches a source cell without valid data (Terrain::Sample
// valid = false: no-data left after the source's NoDataFill) is itself no-data; the map keeps
// the source's interpolation with NoDataFill kNone, so it reports those cells invalid as the
// source does. Filled source nodes count as data.
//
// Cost: about (Δ / source spacing + 1)² · 4 Sample() calls per post; the default synthetic
// patch (321² nodes at 0.25 m) to 1 m takes ~30 ms (a tenth of a second of simulated mission).
#pragma once

#include "terrain/height_field.h"

namespace roverhm {

// Largest number of posts of an onboard map along one axis.
constexpr int kMaxOnboardMapPostsPerAxis = 20000;

// The onboard map of `truth` at requested post spacing `spacing_m` (> 0, finite; the actual
// spacing per axis is the largest <= spacing_m that divides the extent, with at least 3 posts
// per axis). Throws std::invalid_argument naming spacing_m when it is invalid or gives more than
// kMaxOnboardMapPostsPerAxis posts along an axis, and when every post is no-data.
HeightField MakeOnboardMap(const HeightField& truth, double spacing_m);

}  // namespace roverhm
