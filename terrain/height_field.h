// HeightField: a terrain given by heights on a regular grid, interpolated by a bicubic
// tensor-product scheme with exact analytic gradient and Hessian.
//
// Grid. Node (r, c), r = 0..rows-1, c = 0..cols-1, sits at
//     x_r = origin_x_m + r * spacing_x_m   (north),   y_c = origin_y_m + c * spacing_y_m   (east)
// and holds h_rc (metres, up). Storage is row-major, index r * cols + c. Note that row r grows
// NORTHWARD (unlike image rows, which grow southward; the DTM loader flips them).
//
// Interpolation. With u = (x - origin_x) / spacing_x = i + s and v = (y - origin_y) / spacing_y
// = j + t, i, j integer and s, t in [0, 1],
//     h(x, y)  = sum_{k,l = 0..3} w_k(s) w_l(t) P_{i-1+k, j-1+l}
//     dh/dx    = sum w'_k(s) w_l(t) P / spacing_x
//     d2h/dx2  = sum w''_k(s) w_l(t) P / spacing_x^2
//     d2h/dxdy = sum w'_k(s) w'_l(t) P / (spacing_x spacing_y), and symmetrically in y,
// i.e. the gradient and Hessian returned are the exact derivatives of the interpolant,
// with the 1-D weights w_k of terrain/cubic_kernels.h. Two schemes (HeightFieldInterpolation):
//   * kCatmullRom (default): Keys cubic convolution with a = -1/2, P = node heights.
//     Interpolating (h = h_rc at nodes), C^1 everywhere, C^2 inside each cell; the Hessian jumps
//     across cell lines. Local: a cell depends only on its 4x4 node stencil. Reproduces every
//     polynomial of degree <= 2 in each axis (so any biquadratic surface) exactly; error O(h^3).
//   * kCubicBSpline: interpolating cubic B-spline, C^2 everywhere (continuous Hessian, so a
//     contact force built from the normal is C^1 in the state). P are spline coefficients from
//     a tridiagonal prefilter (c_{i-1} + 4 c_i + c_{i+1} = 6 h_i along each axis) whose end
//     condition sets the spline's second difference at each end to the data's
//     (c_{-1} - 2 c_0 + c_1 = h_0 - 2 h_1 + h_2), so it too reproduces biquadratics exactly;
//     error O(h^4) inside. Non-local: a node's influence decays by a factor ~0.27 per node.
// At the grid border, Catmull-Rom uses ghost nodes from quadratic extrapolation
// (P_{-1} = 3 h_0 - 3 h_1 + h_2), the B-spline its end condition; both need >= 3 nodes per axis.
//
// Validity. Sample() is valid iff (x, y) lies inside Bounds() and the 4x4 node stencil of its
// cell (clipped to the grid) holds no no-data node. Outside the grid the sample reports the
// clamped extension h(clamp(x), clamp(y)) with the derivatives of that extension (zero along a
// clamped axis) and valid = false, so callers never read NaN.
//
// No-data (NoDataFill), applied once at construction:
//   * kNone: no-data nodes stay invalid (cells touching them report valid = false). Their
//     placeholder value, used only so heights stay finite and continuous, is the nearest
//     measured node's value. (Under kCubicBSpline the placeholder also leaks into nearby valid
//     cells through the prefilter, decaying ~0.27 per node; prefer kLaplace with holes.)
//   * kNearest: each no-data node takes the value of the measured node nearest in Euclidean
//     distance (metres; exact distance transform, ties resolved deterministically). Holes become
//     flat terraces joined by the interpolant. Filled nodes count as valid.
//   * kLaplace: harmonic in-fill. Filled values solve the 5-point discrete Laplace equation
//     (weights 1/spacing_x^2, 1/spacing_y^2) with measured nodes as Dirichlet data and zero flux
//     across the grid border; solved directly (sparse LDL^T). The fill is smooth, bounded by the
//     surrounding measured heights (discrete maximum principle) and, in holes enclosed by
//     measured nodes, reproduces planar data exactly. Filled nodes count as valid. One-off
//     cost: ~2 s for 3e5 filled nodes (crop large no-data margins away first).
//
// Cost: Sample() is O(1), allocation-free and thread-safe (const, no caching): 16 coefficients,
// about 100 floating-point operations: ~27 ns per call measured on an idle AMD EPYC core.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "terrain/terrain.h"

namespace roverhm {

// Placement of a regular grid in the local frame (see the file comment for the node formula).
struct GridGeometry {
  double origin_x_m = 0.0;   // north coordinate of row 0 (the southernmost row)
  double origin_y_m = 0.0;   // east coordinate of column 0 (the westernmost column)
  double spacing_x_m = 1.0;  // post spacing along x (between rows), > 0
  double spacing_y_m = 1.0;  // post spacing along y (between columns), > 0
  int rows = 0;              // nodes along x, >= 3
  int cols = 0;              // nodes along y, >= 3

  double NodeX_m(int r) const { return origin_x_m + r * spacing_x_m; }
  double NodeY_m(int c) const { return origin_y_m + c * spacing_y_m; }
  TerrainBounds Bounds() const;
  // Throws std::invalid_argument naming the offending field and its value.
  void Validate() const;
};

// Heights on a grid, as handed to HeightField.
struct HeightGrid {
  GridGeometry geometry;
  std::vector<double> heights_m;         // rows*cols, row-major; non-finite = no-data
  std::vector<std::uint8_t> node_valid;  // empty (all measured) or rows*cols, 0 = no-data
  // Throws std::invalid_argument naming the offending field (sizes, geometry, all no-data).
  void Validate() const;
};

enum class HeightFieldInterpolation { kCatmullRom, kCubicBSpline };
enum class NoDataFill { kNone, kNearest, kLaplace };

const char* ToString(HeightFieldInterpolation interpolation);
const char* ToString(NoDataFill fill);
// Parse "catmull-rom|cubic-bspline" and "none|nearest|laplace"; throw std::invalid_argument
// naming `option` and the allowed values otherwise.
HeightFieldInterpolation ParseHeightFieldInterpolation(const std::string& s,
                                                       const std::string& option);
NoDataFill ParseNoDataFill(const std::string& s, const std::string& option);

struct HeightFieldOptions {
  HeightFieldInterpolation interpolation = HeightFieldInterpolation::kCatmullRom;
  NoDataFill fill = NoDataFill::kNone;
  // Throws std::invalid_argument for an enumerator outside the declared set.
  void Validate() const;
};

class HeightField final : public Terrain {
 public:
  // Validates grid and options (std::invalid_argument), fills no-data per options.fill and
  // precomputes the interpolation coefficients. `description` prefixes BriefReport().
  explicit HeightField(HeightGrid grid, HeightFieldOptions options = {},
                       std::string description = "height field");

  TerrainSample Sample(double x_m, double y_m) const override;
  TerrainBounds Bounds() const override { return geometry_.Bounds(); }
  std::string BriefReport() const override;

  // The nodes whose coordinates lie inside `roi` (inclusive, to 1e-9 of a post), as a new
  // height field with the same options. Heights are the filled values of this field and
  // no-data nodes stay no-data, so with kCatmullRom the crop equals this field exactly in every
  // cell at least one cell away from the crop's border. Throws std::invalid_argument if fewer
  // than 3 x 3 nodes remain.
  HeightField Crop(const TerrainBounds& roi) const;

  const GridGeometry& Geometry() const { return geometry_; }
  const HeightFieldOptions& Options() const { return options_; }
  // Node heights after filling (metres), row-major rows*cols; placeholders at no-data nodes.
  const std::vector<double>& Heights() const { return heights_m_; }
  double NodeHeight(int r, int c) const { return heights_m_[Index(r, c)]; }  // metres
  bool NodeValid(int r, int c) const { return node_state_[Index(r, c)] != kNoData; }
  bool NodeFilled(int r, int c) const { return node_state_[Index(r, c)] == kFilled; }
  int NoDataNodeCount() const { return no_data_count_; }  // still no-data after filling
  int FilledNodeCount() const { return filled_count_; }

 private:
  enum NodeState : std::uint8_t { kMeasured = 0, kFilled = 1, kNoData = 2 };

  std::size_t Index(int r, int c) const { return static_cast<std::size_t>(r) * geometry_.cols + c; }
  void FillNoData();
  void FillNearest();
  void FillLaplace();
  void BuildCoefficients();
  void BuildCellValidity();

  GridGeometry geometry_;
  HeightFieldOptions options_;
  std::string description_;
  std::vector<double> heights_m_;         // rows*cols
  std::vector<std::uint8_t> node_state_;  // rows*cols, NodeState
  std::vector<double> coefficients_;      // (rows+2)*(cols+2): P_{r,c} at (r+1)*(cols+2)+(c+1)
  std::vector<std::uint8_t> cell_valid_;  // (rows-1)*(cols-1)
  int no_data_count_ = 0;
  int filled_count_ = 0;
  double inv_spacing_x_ = 1.0, inv_spacing_y_ = 1.0;
};

}  // namespace roverhm
