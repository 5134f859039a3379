#include "terrain/analytic_terrain.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace roverhm {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void Fail(const char* field, double value, const char* expected) {
  std::ostringstream os;
  os.precision(17);
  os << "PlaneTerrainOptions: " << field << " = " << value << " " << expected;
  throw std::invalid_argument(os.str());
}

}  // namespace

void PlaneTerrainOptions::Validate() const {
  if (!std::isfinite(height_at_origin_m))
    Fail("height_at_origin_m", height_at_origin_m, "must be finite");
  if (!(slope_rad >= 0.0 && slope_rad < 0.5 * kPi))
    Fail("slope_rad", slope_rad, "must be in [0, pi/2)");
  if (!std::isfinite(uphill_azimuth_rad))
    Fail("uphill_azimuth_rad", uphill_azimuth_rad, "must be finite");
  if (!(bounds.x_min_m < bounds.x_max_m))
    Fail("bounds.x_max_m", bounds.x_max_m, "must exceed bounds.x_min_m");
  if (!(bounds.y_min_m < bounds.y_max_m))
    Fail("bounds.y_max_m", bounds.y_max_m, "must exceed bounds.y_min_m");
}

PlaneTerrain::PlaneTerrain(const PlaneTerrainOptions& options) : options_(options) {
  options_.Validate();
  const double tan_slope = std::tan(options_.slope_rad);
  gradient_ = tan_slope * Eigen::Vector2d(std::cos(options_.uphill_azimuth_rad),
                                          std::sin(options_.uphill_azimuth_rad));
}

PlaneTerrain PlaneTerrain::Flat(double height_m) {
  PlaneTerrainOptions options;
  options.height_at_origin_m = height_m;
  return PlaneTerrain(options);
}

TerrainSample PlaneTerrain::Sample(double x_m, double y_m) const {
  TerrainSample sample;
  sample.height_m = options_.height_at_origin_m + gradient_.x() * x_m + gradient_.y() * y_m;
  sample.gradient = gradient_;
  sample.valid = options_.bounds.Contains(x_m, y_m);
  return sample;
}

std::string PlaneTerrain::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  if (options_.slope_rad == 0.0) {
    os << "flat plane h=" << options_.height_at_origin_m << " m";
  } else {
    os << "plane h0=" << options_.height_at_origin_m
       << " m slope=" << options_.slope_rad * 180.0 / kPi
       << " deg uphill azimuth=" << options_.uphill_azimuth_rad * 180.0 / kPi << " deg";
  }
  return os.str();
}

}  // namespace roverhm
