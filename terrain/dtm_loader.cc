#include "terrain/dtm_loader.h"

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "terrain/dtm_gdal_module.h"

namespace roverhm {
namespace {

// Where the module is looked for, in order: the build tree's (terrain/CMakeLists.txt), next to
// an installed binary (<prefix>/bin/roverhm -> <prefix>/<libdir>/roverhm/), and the configured
// install prefix's.
std::vector<std::string> ModuleCandidates() {
  std::vector<std::string> paths = {ROVERHM_GDAL_MODULE_BUILD_PATH};
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&ModuleCandidates), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::canonical(info.dli_fname, ec);
    if (!ec)
      paths.push_back((self.parent_path().parent_path() / ROVERHM_GDAL_MODULE_INSTALL_RELATIVE_PATH).string());
  }
  paths.push_back(ROVERHM_GDAL_MODULE_INSTALL_PATH);
  return paths;
}

const DtmGdalModule& LoadModule() {
  std::string tried;
  for (const std::string& path : ModuleCandidates()) {
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = dlerror();
      tried += "\n  " + path + ": " + (why != nullptr ? why : "not loadable");
      continue;
    }
    using Entry = const DtmGdalModule* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "roverhm_dtm_gdal_module"));
    const DtmGdalModule* m = entry != nullptr ? entry() : nullptr;
    if (m != nullptr && m->abi == kDtmGdalModuleAbi && m->options_size == sizeof(DtmLoadOptions) &&
        m->report_size == sizeof(DtmLoadReport) && m->field_size == sizeof(HeightField))
      return *m;  // kept loaded for the life of the process
    tried += "\n  " + path + ": built from another version of roverhm";
    dlclose(handle);
  }
  throw std::runtime_error("DTM support (GDAL) is not available: the module " +
                           std::string(ROVERHM_GDAL_MODULE_NAME) + " could not be loaded; tried:" + tried);
}

const DtmGdalModule& Module() {
  static std::mutex mutex;
  static const DtmGdalModule* module = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (module == nullptr) module = &LoadModule();  // a throw leaves it for the next call
  return *module;
}

}  // namespace

const char* ToString(DtmCrsKind kind) {
  switch (kind) {
    case DtmCrsKind::kProjected:
      return "projected";
    case DtmCrsKind::kGeographic:
      return "geographic";
    case DtmCrsKind::kLocal:
      return "local";
    case DtmCrsKind::kNone:
      return "none";
  }
  return "unknown";
}

void DtmLoadOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& expected) {
    std::ostringstream os;
    os.precision(17);
    os << "DtmLoadOptions: " << field << " = " << value << " " << expected;
    throw std::invalid_argument(os.str());
  };
  if (band < 1) fail("band", band, "must be >= 1");
  if (reference_crs && !reference_crs->allFinite())
    fail("reference_crs.x", reference_crs->x(), "and .y must be finite");
  if (crop_m && crop_pixels)
    throw std::invalid_argument(
        "DtmLoadOptions: crop_m and crop_pixels are both set; set at most one");
  if (crop_m) {
    if (!std::isfinite(crop_m->x_min_m) || !std::isfinite(crop_m->x_max_m) ||
        !(crop_m->x_min_m < crop_m->x_max_m))
      fail("crop_m.x_max_m", crop_m->x_max_m, "must be finite and > crop_m.x_min_m");
    if (!std::isfinite(crop_m->y_min_m) || !std::isfinite(crop_m->y_max_m) ||
        !(crop_m->y_min_m < crop_m->y_max_m))
      fail("crop_m.y_max_m", crop_m->y_max_m, "must be finite and > crop_m.y_min_m");
  }
  if (crop_pixels) {
    if (crop_pixels->first_col < 0)
      fail("crop_pixels.first_col", crop_pixels->first_col, "must be >= 0");
    if (crop_pixels->first_row < 0)
      fail("crop_pixels.first_row", crop_pixels->first_row, "must be >= 0");
    if (crop_pixels->cols < 3) fail("crop_pixels.cols", crop_pixels->cols, "must be >= 3");
    if (crop_pixels->rows < 3) fail("crop_pixels.rows", crop_pixels->rows, "must be >= 3");
  }
  if (!(body_radius_m > 0.0) || !std::isfinite(body_radius_m))
    fail("body_radius_m", body_radius_m, "must be finite and > 0");
  if (!(fallback_spacing_m >= 0.0) || !std::isfinite(fallback_spacing_m))
    fail("fallback_spacing_m", fallback_spacing_m, "must be finite and >= 0");
  if (std::isnan(min_valid_height_m))
    fail("min_valid_height_m", min_valid_height_m, "must not be NaN");
  if (!(max_valid_height_m > min_valid_height_m))
    fail("max_valid_height_m", max_valid_height_m, "must exceed min_valid_height_m");
  height_field.Validate();
}

Eigen::Vector2d DtmLoadReport::LocalToCrs(double x_m, double y_m) const {
  return {reference_crs.x() + (y_m + origin_in_p_frame_m.y()) / metres_per_unit_east,
          reference_crs.y() + (x_m + origin_in_p_frame_m.x()) / metres_per_unit_north};
}

std::string DtmLoadReport::BriefReport() const {
  std::ostringstream os;
  os.precision(10);
  os << path << " (" << driver << ", " << raster_cols << "x" << raster_rows << " px): read cols "
     << window.first_col << ".." << window.first_col + window.cols - 1 << " rows "
     << window.first_row << ".." << window.first_row + window.rows - 1 << "; CRS "
     << ToString(crs_kind);
  if (!crs_name.empty()) os << " '" << crs_name << "'";
  os << ", P = (" << reference_crs.x() << ", " << reference_crs.y() << "), k_north "
     << metres_per_unit_north << " k_east " << metres_per_unit_east << " m/unit; "
     << no_data_samples << " no-data samples, " << filled_nodes << " filled";
  return os.str();
}

HeightField LoadDtm(const std::string& path, const DtmLoadOptions& options, DtmLoadReport* report) {
  options.Validate();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::invalid_argument("LoadDtm: '" + path + "': file not found (or not a regular file)");
  return Module().load(path, options, report);
}

void ExportGeoTiff(const HeightField& field, const std::string& path) {
  Module().export_geotiff(field, path);
}

}  // namespace roverhm
