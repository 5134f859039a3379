#include "terrain/height_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "terrain/cubic_kernels.h"

namespace roverhm {
namespace {

// Slack, in posts, when deciding whether a node coordinate lies inside a crop rectangle.
constexpr double kCropSlackPosts = 1e-9;

std::string FieldValue(const char* field, double value) {
  std::ostringstream os;
  os.precision(17);
  os << field << " = " << value;
  return os.str();
}

// Catmull-Rom ghost nodes along one line of n >= 3 values p[0..n+1] (stride `stride`) whose
// entries 1..n hold data: p[0] and p[n+1] by quadratic extrapolation.
void ExtrapolateGhosts(double* p, int n, std::ptrdiff_t stride) {
  auto at = [&](int k) -> double& { return p[k * stride]; };
  at(0) = 3.0 * at(1) - 3.0 * at(2) + at(3);
  at(n + 1) = 3.0 * at(n) - 3.0 * at(n - 1) + at(n - 2);
}

// Interpolating cubic B-spline coefficients c_{-1..n} for data f_{0..n-1} (n >= 3) held in
// p[1..n]; the coefficients overwrite p[0..n+1]. End condition: the spline's second difference
// at each end equals the data's, c_{-1} - 2c_0 + c_1 = f_0 - 2f_1 + f_2, which with the first
// interpolation equation gives c_0 = f_0 - (f_0 - 2f_1 + f_2)/6 directly; the interior
// c_{i-1} + 4c_i + c_{i+1} = 6f_i is then tridiagonal, diagonally dominant (Thomas algorithm).
// `scratch` must hold 2n doubles.
void PrefilterBSpline(double* p, int n, std::ptrdiff_t stride, double* scratch) {
  double* f = scratch;
  double* cp = scratch + n;
  for (int i = 0; i < n; ++i) f[i] = p[(i + 1) * stride];
  const double d_left = f[0] - 2.0 * f[1] + f[2];
  const double d_right = f[n - 1] - 2.0 * f[n - 2] + f[n - 3];
  auto c = [&](int i) -> double& { return p[(i + 1) * stride]; };
  c(0) = f[0] - d_left / 6.0;
  c(n - 1) = f[n - 1] - d_right / 6.0;
  // Unknowns c_1..c_{n-2}: forward sweep storing the modified super-diagonal in cp and the
  // modified right-hand side in c(i), then back substitution.
  for (int i = 1; i <= n - 2; ++i) {
    double rhs = 6.0 * f[i];
    if (i == 1) rhs -= c(0);
    if (i == n - 2) rhs -= c(n - 1);
    const double denom = (i == 1) ? 4.0 : 4.0 - cp[i - 1];
    cp[i] = 1.0 / denom;
    c(i) = (i == 1 ? rhs : rhs - c(i - 1)) / denom;
  }
  for (int i = n - 3; i >= 1; --i) c(i) -= cp[i] * c(i + 1);
  c(-1) = d_left + 2.0 * c(0) - c(1);
  c(n) = d_right + 2.0 * c(n - 1) - c(n - 2);
}

}  // namespace

TerrainBounds GridGeometry::Bounds() const {
  TerrainBounds b;
  b.x_min_m = origin_x_m;
  b.x_max_m = NodeX_m(rows - 1);
  b.y_min_m = origin_y_m;
  b.y_max_m = NodeY_m(cols - 1);
  return b;
}

void GridGeometry::Validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("GridGeometry: " + what); };
  if (!std::isfinite(origin_x_m)) fail(FieldValue("origin_x_m", origin_x_m) + " must be finite");
  if (!std::isfinite(origin_y_m)) fail(FieldValue("origin_y_m", origin_y_m) + " must be finite");
  if (!(spacing_x_m > 0.0) || !std::isfinite(spacing_x_m))
    fail(FieldValue("spacing_x_m", spacing_x_m) + " must be finite and > 0");
  if (!(spacing_y_m > 0.0) || !std::isfinite(spacing_y_m))
    fail(FieldValue("spacing_y_m", spacing_y_m) + " must be finite and > 0");
  if (rows < 3) fail("rows = " + std::to_string(rows) + " must be >= 3 (bicubic stencil)");
  if (cols < 3) fail("cols = " + std::to_string(cols) + " must be >= 3 (bicubic stencil)");
  if (static_cast<long long>(rows) * cols > std::numeric_limits<int>::max())
    fail("rows*cols = " + std::to_string(static_cast<long long>(rows) * cols) +
         " exceeds the supported node count " + std::to_string(std::numeric_limits<int>::max()));
}

void HeightGrid::Validate() const {
  geometry.Validate();
  const std::size_t n = static_cast<std::size_t>(geometry.rows) * geometry.cols;
  if (heights_m.size() != n)
    throw std::invalid_argument(
        "HeightGrid: heights_m.size() = " + std::to_string(heights_m.size()) +
        " must equal rows*cols = " + std::to_string(n));
  if (!node_valid.empty() && node_valid.size() != n)
    throw std::invalid_argument(
        "HeightGrid: node_valid.size() = " + std::to_string(node_valid.size()) +
        " must be 0 (all measured) or rows*cols = " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isfinite(heights_m[k]) && (node_valid.empty() || node_valid[k] != 0)) return;
  }
  throw std::invalid_argument("HeightGrid: every node is no-data (non-finite or node_valid = 0)");
}

const char* ToString(HeightFieldInterpolation interpolation) {
  switch (interpolation) {
    case HeightFieldInterpolation::kCatmullRom:
      return "catmull-rom";
    case HeightFieldInterpolation::kCubicBSpline:
      return "cubic-bspline";
  }
  return "unknown";
}

const char* ToString(NoDataFill fill) {
  switch (fill) {
    case NoDataFill::kNone:
      return "none";
    case NoDataFill::kNearest:
      return "nearest";
    case NoDataFill::kLaplace:
      return "laplace";
  }
  return "unknown";
}

HeightFieldInterpolation ParseHeightFieldInterpolation(const std::string& s,
                                                       const std::string& option) {
  if (s == "catmull-rom") return HeightFieldInterpolation::kCatmullRom;
  if (s == "cubic-bspline") return HeightFieldInterpolation::kCubicBSpline;
  throw std::invalid_argument(option + " = '" + s + "': expected catmull-rom or cubic-bspline");
}

NoDataFill ParseNoDataFill(const std::string& s, const std::string& option) {
  if (s == "none") return NoDataFill::kNone;
  if (s == "nearest") return NoDataFill::kNearest;
  if (s == "laplace") return NoDataFill::kLaplace;
  throw std::invalid_argument(option + " = '" + s + "': expected none, nearest or laplace");
}

void HeightFieldOptions::Validate() const {
  if (interpolation != HeightFieldInterpolation::kCatmullRom &&
      interpolation != HeightFieldInterpolation::kCubicBSpline)
    throw std::invalid_argument(
        "HeightFieldOptions: interpolation = " + std::to_string(static_cast<int>(interpolation)) +
        " is not a HeightFieldInterpolation");
  if (fill != NoDataFill::kNone && fill != NoDataFill::kNearest && fill != NoDataFill::kLaplace)
    throw std::invalid_argument("HeightFieldOptions: fill = " +
                                std::to_string(static_cast<int>(fill)) + " is not a NoDataFill");
}

HeightField::HeightField(HeightGrid grid, HeightFieldOptions options, std::string description)
    : geometry_(grid.geometry), options_(options), description_(std::move(description)) {
  grid.Validate();
  options_.Validate();
  heights_m_ = std::move(grid.heights_m);
  const std::size_t n = heights_m_.size();
  node_state_.assign(n, kMeasured);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(heights_m_[k]) || (!grid.node_valid.empty() && grid.node_valid[k] == 0)) {
      node_state_[k] = kNoData;
      ++no_data_count_;
    }
  }
  inv_spacing_x_ = 1.0 / geometry_.spacing_x_m;
  inv_spacing_y_ = 1.0 / geometry_.spacing_y_m;
  if (no_data_count_ > 0) FillNoData();
  BuildCoefficients();
  BuildCellValidity();
}

void HeightField::FillNoData() {
  // kNone keeps the nearest values as placeholders, so heights stay finite and continuous.
  if (options_.fill == NoDataFill::kLaplace) {
    FillLaplace();
  } else {
    FillNearest();
  }
  if (options_.fill != NoDataFill::kNone) {
    for (auto& state : node_state_)
      if (state == kNoData) state = kFilled;
    filled_count_ = no_data_count_;
    no_data_count_ = 0;
  }
}

// Nearest measured node by an exact Euclidean distance transform (Felzenszwalb & Huttenlocher,
// "Distance transforms of sampled functions", 2012): first the nearest measured row within each
// column, then per row the lower envelope of the parabolas g(c')^2 + ((c - c') dy)^2. Only
// no-data nodes are written and only measured nodes are read, so the fill works in place.
void HeightField::FillNearest() {
  const int rows = geometry_.rows, cols = geometry_.cols;
  const double dx = geometry_.spacing_x_m, dy = geometry_.spacing_y_m;
  auto measured = [&](int r, int c) { return node_state_[Index(r, c)] == kMeasured; };

  // near_row[r*cols+c]: nearest measured row in column c (-1 if the column has none).
  std::vector<int> near_row(heights_m_.size(), -1);
  for (int c = 0; c < cols; ++c) {
    int last = -1;
    for (int r = 0; r < rows; ++r) {
      if (measured(r, c)) last = r;
      near_row[Index(r, c)] = last;
    }
    int next = -1;
    for (int r = rows - 1; r >= 0; --r) {
      if (measured(r, c)) next = r;
      const int prev = near_row[Index(r, c)];
      if (next >= 0 && (prev < 0 || next - r < r - prev)) near_row[Index(r, c)] = next;
    }
  }
  std::vector<double> f(cols), z(cols + 1);
  std::vector<int> v(cols);
  for (int r = 0; r < rows; ++r) {
    bool row_has_hole = false;
    for (int c = 0; c < cols && !row_has_hole; ++c) row_has_hole = !measured(r, c);
    if (!row_has_hole) continue;
    int k = -1;
    for (int q = 0; q < cols; ++q) {
      const int nr = near_row[Index(r, q)];
      if (nr < 0) continue;
      const double g = (r - nr) * dx;
      f[q] = g * g;
      // Intersection (in column units) of parabola q with the envelope's last parabola v[k].
      while (k >= 0) {
        const int p = v[k];
        const double s =
            ((f[q] + dy * dy * q * q) - (f[p] + dy * dy * p * p)) / (2.0 * dy * dy * (q - p));
        if (s <= z[k]) {
          --k;
        } else {
          v[++k] = q;
          z[k] = s;
          break;
        }
      }
      if (k < 0) {
        k = 0;
        v[0] = q;
        z[0] = -std::numeric_limits<double>::infinity();
      }
      z[k + 1] = std::numeric_limits<double>::infinity();
    }
    int e = 0;
    for (int c = 0; c < cols; ++c) {
      if (node_state_[Index(r, c)] != kNoData) continue;
      while (z[e + 1] < c) ++e;
      const int qc = v[e];
      heights_m_[Index(r, c)] = heights_m_[Index(near_row[Index(r, qc)], qc)];
    }
  }
}

// Harmonic in-fill: one equation sum_n w_n (h - h_n) = 0 per no-data node over its in-grid
// 5-point neighbours (w = 1/dx^2 along x, 1/dy^2 along y); measured neighbours go to the
// right-hand side. The matrix is a weighted graph Laplacian plus positive Dirichlet terms, SPD
// because every connected hole touches a measured node (HeightGrid::Validate ensures one exists).
void HeightField::FillLaplace() {
  const int rows = geometry_.rows, cols = geometry_.cols;
  const double wx = 1.0 / (geometry_.spacing_x_m * geometry_.spacing_x_m);
  const double wy = 1.0 / (geometry_.spacing_y_m * geometry_.spacing_y_m);
  std::vector<int> unknown(heights_m_.size(), -1);
  int m = 0;
  for (std::size_t k = 0; k < heights_m_.size(); ++k)
    if (node_state_[k] == kNoData) unknown[k] = m++;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(m) * 5);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int row = unknown[Index(r, c)];
      if (row < 0) continue;
      double diag = 0.0;
      auto couple = [&](int rn, int cn, double w) {
        if (rn < 0 || rn >= rows || cn < 0 || cn >= cols) return;  // zero flux at the border
        diag += w;
        const int col = unknown[Index(rn, cn)];
        if (col >= 0) {
          triplets.emplace_back(row, col, -w);
        } else {
          rhs[row] += w * heights_m_[Index(rn, cn)];
        }
      };
      couple(r - 1, c, wx);
      couple(r + 1, c, wx);
      couple(r, c - 1, wy);
      couple(r, c + 1, wy);
      triplets.emplace_back(row, row, diag);
    }
  }
  Eigen::SparseMatrix<double> a(m, m);
  a.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("HeightField: Laplace no-data fill: sparse factorisation failed for " +
                             std::to_string(m) + " unknowns");
  const Eigen::VectorXd solution = solver.solve(rhs);
  for (std::size_t k = 0; k < heights_m_.size(); ++k)
    if (unknown[k] >= 0) heights_m_[k] = solution[unknown[k]];
}

void HeightField::BuildCoefficients() {
  const int rows = geometry_.rows, cols = geometry_.cols;
  const std::ptrdiff_t stride = cols + 2;
  coefficients_.assign(static_cast<std::size_t>(rows + 2) * stride, 0.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      coefficients_[(r + 1) * stride + (c + 1)] = heights_m_[Index(r, c)];
  if (options_.interpolation == HeightFieldInterpolation::kCatmullRom) {
    for (int r = 1; r <= rows; ++r) ExtrapolateGhosts(&coefficients_[r * stride], cols, 1);
    for (int c = 0; c < cols + 2; ++c) ExtrapolateGhosts(&coefficients_[c], rows, stride);
  } else {
    std::vector<double> scratch(2 * static_cast<std::size_t>(std::max(rows, cols)));
    for (int r = 1; r <= rows; ++r)
      PrefilterBSpline(&coefficients_[r * stride], cols, 1, scratch.data());
    for (int c = 0; c < cols + 2; ++c)
      PrefilterBSpline(&coefficients_[c], rows, stride, scratch.data());
  }
}

// A cell is valid iff no node of its 4x4 stencil (clipped to the grid) is no-data. Computed
// with 1-D "any no-data within [i-1, i+2]" sweeps along rows, then along columns.
void HeightField::BuildCellValidity() {
  const int rows = geometry_.rows, cols = geometry_.cols;
  std::vector<std::uint8_t> bad_row_window(static_cast<std::size_t>(rows) * (cols - 1), 0);
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < cols - 1; ++j)
      for (int c = std::max(0, j - 1); c <= std::min(cols - 1, j + 2); ++c)
        if (node_state_[Index(r, c)] == kNoData) bad_row_window[r * (cols - 1) + j] = 1;
  cell_valid_.assign(static_cast<std::size_t>(rows - 1) * (cols - 1), 1);
  for (int i = 0; i < rows - 1; ++i)
    for (int j = 0; j < cols - 1; ++j)
      for (int r = std::max(0, i - 1); r <= std::min(rows - 1, i + 2); ++r)
        if (bad_row_window[r * (cols - 1) + j]) cell_valid_[i * (cols - 1) + j] = 0;
}

TerrainSample HeightField::Sample(double x_m, double y_m) const {
  const int rows = geometry_.rows, cols = geometry_.cols;
  double u = (x_m - geometry_.origin_x_m) * inv_spacing_x_;
  double v = (y_m - geometry_.origin_y_m) * inv_spacing_y_;
  const double u_max = rows - 1, v_max = cols - 1;
  bool clamped_u = false, clamped_v = false;
  if (!(u >= 0.0)) {  // also catches NaN
    u = 0.0;
    clamped_u = true;
  } else if (u > u_max) {
    u = u_max;
    clamped_u = true;
  }
  if (!(v >= 0.0)) {
    v = 0.0;
    clamped_v = true;
  } else if (v > v_max) {
    v = v_max;
    clamped_v = true;
  }
  const int i = std::min(static_cast<int>(u), rows - 2);
  const int j = std::min(static_cast<int>(v), cols - 2);
  const double s = u - i, t = v - j;

  double wx[4], dwx[4], ddwx[4], wy[4], dwy[4], ddwy[4];
  if (options_.interpolation == HeightFieldInterpolation::kCatmullRom) {
    CatmullRomWeights(s, wx, dwx, ddwx);
    CatmullRomWeights(t, wy, dwy, ddwy);
  } else {
    CubicBSplineWeights(s, wx, dwx, ddwx);
    CubicBSplineWeights(t, wy, dwy, ddwy);
  }
  // The clamped extension h(clamp(x), clamp(y)) is constant along a clamped axis.
  if (clamped_u)
    for (int k = 0; k < 4; ++k) dwx[k] = ddwx[k] = 0.0;
  if (clamped_v)
    for (int k = 0; k < 4; ++k) dwy[k] = ddwy[k] = 0.0;

  const std::ptrdiff_t stride = cols + 2;
  const double* p = coefficients_.data() + i * stride + j;  // P_{i-1, j-1}
  double h = 0.0, hx = 0.0, hxx = 0.0, hy = 0.0, hxy = 0.0, hyy = 0.0;
  for (int k = 0; k < 4; ++k, p += stride) {
    const double a = wy[0] * p[0] + wy[1] * p[1] + wy[2] * p[2] + wy[3] * p[3];
    const double b = dwy[0] * p[0] + dwy[1] * p[1] + dwy[2] * p[2] + dwy[3] * p[3];
    const double c = ddwy[0] * p[0] + ddwy[1] * p[1] + ddwy[2] * p[2] + ddwy[3] * p[3];
    h += wx[k] * a;
    hx += dwx[k] * a;
    hxx += ddwx[k] * a;
    hy += wx[k] * b;
    hxy += dwx[k] * b;
    hyy += wx[k] * c;
  }
  TerrainSample sample;
  sample.height_m = h;
  sample.gradient = Eigen::Vector2d(hx * inv_spacing_x_, hy * inv_spacing_y_);
  const double cross = hxy * inv_spacing_x_ * inv_spacing_y_;
  sample.hessian << hxx * inv_spacing_x_ * inv_spacing_x_, cross, cross,
      hyy * inv_spacing_y_ * inv_spacing_y_;
  sample.valid = !clamped_u && !clamped_v && cell_valid_[i * (cols - 1) + j] != 0;
  return sample;
}

std::string HeightField::BriefReport() const {
  std::ostringstream os;
  os.precision(4);
  const TerrainBounds b = Bounds();
  os << description_ << " " << geometry_.rows << "x" << geometry_.cols << " nodes, "
     << (b.x_max_m - b.x_min_m) << "x" << (b.y_max_m - b.y_min_m) << " m at "
     << geometry_.spacing_x_m;
  if (geometry_.spacing_y_m != geometry_.spacing_x_m) os << "x" << geometry_.spacing_y_m;
  os << " m posts, " << ToString(options_.interpolation);
  if (filled_count_ > 0)
    os << ", " << filled_count_ << " nodes filled (" << ToString(options_.fill) << ")";
  if (no_data_count_ > 0) os << ", " << no_data_count_ << " no-data nodes";
  return os.str();
}

HeightField HeightField::Crop(const TerrainBounds& roi) const {
  auto fail = [&]() {
    std::ostringstream os;
    os << "HeightField::Crop: region x [" << roi.x_min_m << ", " << roi.x_max_m << "] m, y ["
       << roi.y_min_m << ", " << roi.y_max_m << "] m keeps fewer than 3x3 nodes of " << BriefReport();
    throw std::invalid_argument(os.str());
  };
  if (!(roi.x_max_m >= roi.x_min_m) || !(roi.y_max_m >= roi.y_min_m)) fail();
  // Node index range [first, last] whose coordinates lie in [lo_m, hi_m] along one axis.
  auto range = [](double lo_m, double hi_m, double origin_m, double spacing_m, int n) {
    const double slack = kCropSlackPosts;
    const double lo = std::ceil((lo_m - origin_m) / spacing_m - slack);
    const double hi = std::floor((hi_m - origin_m) / spacing_m + slack);
    return std::make_pair(static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(n))),
                          static_cast<int>(std::clamp(hi, -1.0, static_cast<double>(n - 1))));
  };
  const auto [r0, r1] =
      range(roi.x_min_m, roi.x_max_m, geometry_.origin_x_m, geometry_.spacing_x_m, geometry_.rows);
  const auto [c0, c1] =
      range(roi.y_min_m, roi.y_max_m, geometry_.origin_y_m, geometry_.spacing_y_m, geometry_.cols);
  if (r1 - r0 < 2 || c1 - c0 < 2) fail();
  HeightGrid sub;
  sub.geometry = geometry_;
  sub.geometry.origin_x_m = geometry_.NodeX_m(r0);
  sub.geometry.origin_y_m = geometry_.NodeY_m(c0);
  sub.geometry.rows = r1 - r0 + 1;
  sub.geometry.cols = c1 - c0 + 1;
  sub.heights_m.reserve(static_cast<std::size_t>(sub.geometry.rows) * sub.geometry.cols);
  sub.node_valid.reserve(sub.heights_m.capacity());
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      sub.heights_m.push_back(heights_m_[Index(r, c)]);
      sub.node_valid.push_back(node_state_[Index(r, c)] == kNoData ? 0 : 1);
    }
  }
  std::ostringstream os;
  os << description_ << " crop rows " << r0 << ".." << r1 << " cols " << c0 << ".." << c1;
  HeightField cropped(std::move(sub), options_, os.str());
  // Filled nodes of this field stay marked as filled in the crop.
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
      if (node_state_[Index(r, c)] == kFilled) {
        cropped.node_state_[cropped.Index(r - r0, c - c0)] = kFilled;
        ++cropped.filled_count_;
      }
  return cropped;
}

}  // namespace roverhm
