#include "terrain/slope_statistics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace roverhm {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kMaxSamples = 1e8;  // keeps the slope vector under ~1 GB

double NearestRank(const std::vector<double>& sorted, double percent) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(percent / 100.0 * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

}  // namespace

std::string SlopeStatistics::BriefReport() const {
  std::ostringstream os;
  os.precision(3);
  os << "slope mean " << mean_deg << " p50 " << p50_deg << " p95 " << p95_deg << " p99 " << p99_deg
     << " max " << max_deg << " deg, " << 100.0 * fraction_above_10_deg
     << "% above 10 deg; relief rms " << height_rms_m << " m, range [" << height_min_m << ", "
     << height_max_m << "] m; " << samples << " samples";
  return os.str();
}

SlopeStatistics ComputeSlopeStatistics(const Terrain& terrain, double sample_spacing_m) {
  if (!(sample_spacing_m > 0.0) || !std::isfinite(sample_spacing_m)) {
    std::ostringstream os;
    os << "ComputeSlopeStatistics: sample_spacing_m = " << sample_spacing_m
       << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  const TerrainBounds b = terrain.Bounds();
  const double nx = std::floor((b.x_max_m - b.x_min_m) / sample_spacing_m) + 1.0;
  const double ny = std::floor((b.y_max_m - b.y_min_m) / sample_spacing_m) + 1.0;
  if (!(nx >= 1.0 && ny >= 1.0 && nx * ny <= kMaxSamples)) {
    std::ostringstream os;
    os << "ComputeSlopeStatistics: sample_spacing_m = " << sample_spacing_m << " over "
       << terrain.BriefReport() << " gives " << nx << "x" << ny << " samples (limit " << kMaxSamples
       << ")";
    throw std::invalid_argument(os.str());
  }
  std::vector<double> slopes_deg;
  std::vector<double> heights_m;
  slopes_deg.reserve(static_cast<std::size_t>(nx * ny));
  heights_m.reserve(slopes_deg.capacity());
  for (long i = 0; i < static_cast<long>(nx); ++i) {
    const double x = std::min(b.x_min_m + i * sample_spacing_m, b.x_max_m);
    for (long j = 0; j < static_cast<long>(ny); ++j) {
      const double y = std::min(b.y_min_m + j * sample_spacing_m, b.y_max_m);
      const TerrainSample s = terrain.Sample(x, y);
      if (!s.valid) continue;
      slopes_deg.push_back(std::atan(s.gradient.norm()) * kRadToDeg);
      heights_m.push_back(s.height_m);
    }
  }
  if (slopes_deg.empty())
    throw std::runtime_error("ComputeSlopeStatistics: no valid sample on " + terrain.BriefReport());

  SlopeStatistics stats;
  stats.samples = static_cast<long>(slopes_deg.size());
  const double n = static_cast<double>(slopes_deg.size());
  double slope_sum = 0.0, height_sum = 0.0;
  long above = 0;
  for (std::size_t k = 0; k < slopes_deg.size(); ++k) {
    slope_sum += slopes_deg[k];
    height_sum += heights_m[k];
    if (slopes_deg[k] > 10.0) ++above;
  }
  stats.mean_deg = slope_sum / n;
  stats.fraction_above_10_deg = above / n;
  stats.height_mean_m = height_sum / n;
  double square_sum = 0.0;
  for (double h : heights_m) square_sum += (h - stats.height_mean_m) * (h - stats.height_mean_m);
  stats.height_rms_m = std::sqrt(square_sum / n);
  const auto [min_it, max_it] = std::minmax_element(heights_m.begin(), heights_m.end());
  stats.height_min_m = *min_it;
  stats.height_max_m = *max_it;
  std::sort(slopes_deg.begin(), slopes_deg.end());
  stats.p50_deg = NearestRank(slopes_deg, 50.0);
  stats.p95_deg = NearestRank(slopes_deg, 95.0);
  stats.p99_deg = NearestRank(slopes_deg, 99.0);
  stats.max_deg = slopes_deg.back();
  return stats;
}

}  // namespace roverhm
