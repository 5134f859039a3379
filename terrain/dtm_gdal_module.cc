// The GDAL half of terrain/dtm_loader.h: reading a raster DTM and writing a GeoTIFF. Built
// as the module libroverhm_gdal.so (terrain/CMakeLists.txt), not into the terrain layer, and
// loaded on the first LoadDtm or ExportGeoTiff (terrain/dtm_gdal_module.h says why).
#include "terrain/dtm_gdal_module.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <ogr_srs_api.h>

namespace roverhm {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// Pixel-index slack when deciding which pixel centres lie inside crop_m.
constexpr double kCropSlackPixels = 1e-9;
// A geotransform term below this fraction of the pixel size counts as zero rotation.
constexpr double kRotationTolerance = 1e-12;

const char* const kLocalFrameWkt =
    "LOCAL_CS[\"roverhm local frame\",LOCAL_DATUM[\"roverhm local datum\",32767],"
    "UNIT[\"metre\",1],AXIS[\"Easting\",EAST],AXIS[\"Northing\",NORTH]]";

void EnsureGdalRegistered() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

// Routes GDAL's errors on this thread to CPLGetLastErrorMsg() instead of stderr.
class ScopedQuietGdalErrors {
 public:
  ScopedQuietGdalErrors() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~ScopedQuietGdalErrors() { CPLPopErrorHandler(); }
  ScopedQuietGdalErrors(const ScopedQuietGdalErrors&) = delete;
  ScopedQuietGdalErrors& operator=(const ScopedQuietGdalErrors&) = delete;
};

struct DatasetCloser {
  void operator()(GDALDatasetH ds) const { GDALClose(ds); }
};
using DatasetPtr = std::unique_ptr<std::remove_pointer_t<GDALDatasetH>, DatasetCloser>;
struct SrsDeleter {
  void operator()(OGRSpatialReferenceH srs) const { OSRDestroySpatialReference(srs); }
};
using SrsPtr = std::unique_ptr<std::remove_pointer_t<OGRSpatialReferenceH>, SrsDeleter>;
struct TransformDeleter {
  void operator()(OGRCoordinateTransformationH ct) const { OCTDestroyCoordinateTransformation(ct); }
};
using TransformPtr =
    std::unique_ptr<std::remove_pointer_t<OGRCoordinateTransformationH>, TransformDeleter>;

std::string GdalMessage() {
  const char* msg = CPLGetLastErrorMsg();
  return (msg != nullptr && *msg != '\0') ? std::string(msg) : std::string("no GDAL message");
}

[[noreturn]] void FileError(const std::string& path, const std::string& what) {
  throw std::invalid_argument("LoadDtm: '" + path + "': " + what);
}

bool IsSupportedBandType(GDALDataType type) {
  switch (type) {
    case GDT_Byte:
    case GDT_UInt16:
    case GDT_Int16:
    case GDT_UInt32:
    case GDT_Int32:
    case GDT_Float32:
    case GDT_Float64:
      return true;
    default:
      return false;
  }
}

// Local scale factors (true metres per CRS unit, east and north) of a projected CRS at (x, y),
// from +-step offsets transformed to the CRS's geographic base and measured on its sphere.
std::pair<double, double> ProjectedScale(const std::string& path, OGRSpatialReferenceH srs,
                                         double x, double y, double step) {
  SrsPtr projected(OSRClone(srs));
  SrsPtr geographic(OSRCloneGeogCS(srs));
  if (!projected || !geographic)
    FileError(path, "cannot derive the CRS's geographic base: " + GdalMessage());
  OSRSetAxisMappingStrategy(projected.get(), OAMS_TRADITIONAL_GIS_ORDER);
  OSRSetAxisMappingStrategy(geographic.get(), OAMS_TRADITIONAL_GIS_ORDER);
  TransformPtr transform(OCTNewCoordinateTransformation(projected.get(), geographic.get()));
  if (!transform)
    FileError(path, "cannot transform the CRS to its geographic base (" + GdalMessage() +
                        "); set DtmLoadOptions::true_scale = false to use projected metres");
  double xs[4] = {x + step, x - step, x, x};
  double ys[4] = {y, y, y + step, y - step};
  if (!OCTTransform(transform.get(), 4, xs, ys, nullptr))
    FileError(path, "cannot transform the reference point to longitude/latitude (" + GdalMessage() +
                        "); set DtmLoadOptions::true_scale = false");
  const double radius = OSRGetSemiMajor(geographic.get(), nullptr);
  auto arc = [&](int a, int b) {
    const double lat_mid = 0.5 * (ys[a] + ys[b]) * kDegToRad;
    double dlon = xs[a] - xs[b];
    if (dlon > 180.0) dlon -= 360.0;
    if (dlon < -180.0) dlon += 360.0;
    const double east = std::cos(lat_mid) * dlon * kDegToRad;
    const double north = (ys[a] - ys[b]) * kDegToRad;
    return radius * std::sqrt(east * east + north * north) / (2.0 * step);
  };
  return {arc(0, 1), arc(2, 3)};
}

// Drivers whose rasters are stored uncompressed: the file holds every claimed byte.
bool IsUncompressedFormat(const std::string& driver, GDALDatasetH ds) {
  for (const char* raw : {"PDS", "PDS4", "ISIS2", "ISIS3", "ENVI", "EHdr", "GenBin", "BT", "GS7BG"})
    if (driver == raw) return true;
  if (driver == "GTiff") {
    const char* compression = GDALGetMetadataItem(ds, "COMPRESSION", "IMAGE_STRUCTURE");
    return compression == nullptr || *compression == '\0';
  }
  return false;
}

// Refuses a raster whose claimed size cannot be in its files (see the header's resource bounds).
void CheckClaimedSize(const std::string& path, GDALDatasetH ds, const std::string& driver,
                      GDALDataType type) {
  const int cols = GDALGetRasterXSize(ds), rows = GDALGetRasterYSize(ds);
  if (cols <= 0 || rows <= 0)
    FileError(path, "claims an empty " + std::to_string(cols) + "x" + std::to_string(rows) + " px raster");
  const double claimed =
      static_cast<double>(cols) * rows * static_cast<double>(GDALGetDataTypeSizeBytes(type));
  double file_bytes = 0.0;
  char** files = GDALGetFileList(ds);
  for (char** f = files; f != nullptr && *f != nullptr; ++f) {
    VSIStatBufL st;
    if (VSIStatL(*f, &st) == 0 && VSI_ISREG(st.st_mode)) file_bytes += static_cast<double>(st.st_size);
  }
  CSLDestroy(files);
  const bool uncompressed = IsUncompressedFormat(driver, ds);
  const double capacity = uncompressed ? file_bytes : kDtmMaxCompressionRatio * file_bytes;
  if (claimed > capacity) {
    std::ostringstream os;
    os.precision(15);
    os << "claims a " << cols << "x" << rows << " px raster of " << GDALGetDataTypeName(type) << " ("
       << claimed << " bytes), but its file(s) hold " << file_bytes << " bytes"
       << (uncompressed ? "" : " (beyond any compression ratio up to kDtmMaxCompressionRatio)")
       << ": truncated or corrupt file, or a wrong label/header";
    FileError(path, os.str());
  }
}

// Indices k in [0, n) with lo <= a + b (k + 1/2) <= hi (b != 0), as [first, last].
std::pair<int, int> IndexRange(double lo, double hi, double a, double b, int n) {
  double k_lo = (lo - a) / b - 0.5, k_hi = (hi - a) / b - 0.5;
  if (k_lo > k_hi) std::swap(k_lo, k_hi);
  const double first = std::ceil(k_lo - kCropSlackPixels);
  const double last = std::floor(k_hi + kCropSlackPixels);
  return {static_cast<int>(std::clamp(first, 0.0, static_cast<double>(n))),
          static_cast<int>(std::clamp(last, -1.0, static_cast<double>(n - 1)))};
}

}  // namespace

namespace {

// LoadDtm after the checks that need no GDAL (options, a regular file at `path`).
HeightField GdalLoadDtm(const std::string& path, const DtmLoadOptions& options, DtmLoadReport* report) {
  EnsureGdalRegistered();
  ScopedQuietGdalErrors quiet;

  DatasetPtr ds(GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY | GDAL_OF_VERBOSE_ERROR,
                           nullptr, nullptr, nullptr));
  if (!ds) FileError(path, "GDAL cannot open it as a raster: " + GdalMessage());
  DtmLoadReport r;
  r.path = path;
  GDALDriverH driver = GDALGetDatasetDriver(ds.get());
  r.driver = driver != nullptr ? GDALGetDriverShortName(driver) : "?";
  r.raster_cols = GDALGetRasterXSize(ds.get());
  r.raster_rows = GDALGetRasterYSize(ds.get());
  if (options.band > GDALGetRasterCount(ds.get()))
    FileError(path, "has " + std::to_string(GDALGetRasterCount(ds.get())) +
                        " band(s); DtmLoadOptions::band = " + std::to_string(options.band));
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), options.band);
  const GDALDataType type = GDALGetRasterDataType(band);
  if (!IsSupportedBandType(type))
    FileError(path, std::string("unsupported band type ") + GDALGetDataTypeName(type) +
                        " (expected a real integer or floating-point type)");
  CheckClaimedSize(path, ds.get(), r.driver, type);

  // Geotransform and CRS.
  double gt[6];
  const bool has_geotransform = GDALGetGeoTransform(ds.get(), gt) == CE_None;
  if (!has_geotransform) {
    if (options.fallback_spacing_m == 0.0)
      FileError(path,
                "has no geotransform (georeferencing); set DtmLoadOptions::fallback_spacing_m "
                "to read it as a plain grid");
    const double s = options.fallback_spacing_m;
    const double gt_fallback[6] = {0.0, s, 0.0, 0.0, 0.0, -s};
    std::copy(gt_fallback, gt_fallback + 6, gt);
  }
  if (std::abs(gt[2]) > kRotationTolerance * std::abs(gt[1]) ||
      std::abs(gt[4]) > kRotationTolerance * std::abs(gt[5]))
    FileError(path, "rotated or sheared geotransform (terms " + std::to_string(gt[2]) + ", " +
                        std::to_string(gt[4]) + ") is not supported");
  if (gt[1] == 0.0 || gt[5] == 0.0 || !std::isfinite(gt[1]) || !std::isfinite(gt[5]))
    FileError(path, "degenerate geotransform pixel size (" + std::to_string(gt[1]) + ", " +
                        std::to_string(gt[5]) + ")");
  r.reference_crs = options.reference_crs.value_or(
      Eigen::Vector2d(gt[0] + 0.5 * gt[1] * r.raster_cols, gt[3] + 0.5 * gt[5] * r.raster_rows));

  OGRSpatialReferenceH srs = has_geotransform ? GDALGetSpatialRef(ds.get()) : nullptr;
  if (srs != nullptr && OSRIsGeographic(srs)) {
    r.crs_kind = DtmCrsKind::kGeographic;
    const double lat = r.reference_crs.y();
    if (!(std::abs(lat) < 90.0))
      FileError(path, "reference latitude " + std::to_string(lat) + " deg is not inside (-90, 90)");
    r.metres_per_unit_north = options.body_radius_m * kDegToRad;
    r.metres_per_unit_east = options.body_radius_m * std::cos(lat * kDegToRad) * kDegToRad;
  } else if (srs != nullptr && OSRIsProjected(srs)) {
    r.crs_kind = DtmCrsKind::kProjected;
    if (options.true_scale) {
      const auto [k_east, k_north] =
          ProjectedScale(path, srs, r.reference_crs.x(), r.reference_crs.y(), std::abs(gt[1]));
      r.metres_per_unit_east = k_east;
      r.metres_per_unit_north = k_north;
    } else {
      r.metres_per_unit_east = r.metres_per_unit_north = OSRGetLinearUnits(srs, nullptr);
    }
  } else if (srs != nullptr) {
    r.crs_kind = DtmCrsKind::kLocal;
    r.metres_per_unit_east = r.metres_per_unit_north = OSRGetLinearUnits(srs, nullptr);
  } else {
    r.crs_kind = DtmCrsKind::kNone;  // geotransform units taken as metres
  }
  if (srs != nullptr) r.crs_name = OSRGetName(srs) != nullptr ? OSRGetName(srs) : "";
  if (!(r.metres_per_unit_east > 0.0) || !(r.metres_per_unit_north > 0.0) ||
      !std::isfinite(r.metres_per_unit_east) || !std::isfinite(r.metres_per_unit_north))
    FileError(path, "invalid metric scale at the reference point (east " +
                        std::to_string(r.metres_per_unit_east) + ", north " +
                        std::to_string(r.metres_per_unit_north) + " m per CRS unit)");

  // P-frame coordinates of pixel centres: y(p) = ay + by (p + 1/2), x(q) = ax + bx (q + 1/2).
  const double ay = r.metres_per_unit_east * (gt[0] - r.reference_crs.x());
  const double by = r.metres_per_unit_east * gt[1];
  const double ax = r.metres_per_unit_north * (gt[3] - r.reference_crs.y());
  const double bx = r.metres_per_unit_north * gt[5];

  DtmPixelWindow& w = r.window;
  if (options.crop_pixels) {
    const DtmPixelWindow& c = *options.crop_pixels;
    w.first_col = c.first_col;
    w.first_row = c.first_row;
    w.cols = std::min(c.cols, r.raster_cols - c.first_col);
    w.rows = std::min(c.rows, r.raster_rows - c.first_row);
  } else if (options.crop_m) {
    const TerrainBounds& b = *options.crop_m;
    const auto [c0, c1] = IndexRange(b.y_min_m, b.y_max_m, ay, by, r.raster_cols);
    const auto [q0, q1] = IndexRange(b.x_min_m, b.x_max_m, ax, bx, r.raster_rows);
    w.first_col = c0;
    w.first_row = q0;
    w.cols = c1 - c0 + 1;
    w.rows = q1 - q0 + 1;
  } else {
    w.cols = r.raster_cols;
    w.rows = r.raster_rows;
  }
  if (w.cols <= 0 || w.rows <= 0)
    FileError(path, "the crop does not overlap the " + std::to_string(r.raster_cols) + "x" +
                        std::to_string(r.raster_rows) + " px raster (empty crop)");
  if (w.cols < 3 || w.rows < 3)
    FileError(path, "the crop keeps only " + std::to_string(w.cols) + "x" + std::to_string(w.rows) +
                        " px; at least 3x3 are needed");
  if (static_cast<long long>(w.cols) * w.rows > kDtmMaxWindowCells)
    FileError(path, "the window of " + std::to_string(w.cols) + "x" + std::to_string(w.rows) +
                        " px exceeds the limit of " + std::to_string(kDtmMaxWindowCells) +
                        " samples (kDtmMaxWindowCells); crop it (terrain.dtm.crop_m, or "
                        "DtmLoadOptions::crop_m / crop_pixels)");

  std::vector<double> raw(static_cast<std::size_t>(w.cols) * w.rows);
  if (GDALRasterIO(band, GF_Read, w.first_col, w.first_row, w.cols, w.rows, raw.data(), w.cols,
                   w.rows, GDT_Float64, 0, 0) != CE_None)
    FileError(path, "reading " + std::to_string(w.cols) + "x" + std::to_string(w.rows) +
                        " px at (" + std::to_string(w.first_col) + ", " +
                        std::to_string(w.first_row) +
                        ") failed (truncated or corrupt file?): " + GdalMessage());

  int has_no_data = 0;
  const double no_data = GDALGetRasterNoDataValue(band, &has_no_data);
  int has_scale = 0, has_offset = 0;
  double scale = GDALGetRasterScale(band, &has_scale);
  double offset = GDALGetRasterOffset(band, &has_offset);
  if (!has_scale) scale = 1.0;
  if (!has_offset) offset = 0.0;
  auto is_no_data_value = [&](double v) {
    if (!has_no_data) return false;
    if (type == GDT_Float32) return static_cast<float>(v) == static_cast<float>(no_data);
    return v == no_data;
  };

  // Raster (row q, col p) -> HeightField (r, c) with rows growing north and cols growing east.
  const bool flip_rows = bx < 0.0, flip_cols = by < 0.0;
  HeightGrid grid;
  GridGeometry& g = grid.geometry;
  g.rows = w.rows;
  g.cols = w.cols;
  g.spacing_x_m = std::abs(bx);
  g.spacing_y_m = std::abs(by);
  const int q_south = flip_rows ? w.first_row + w.rows - 1 : w.first_row;
  const int p_west = flip_cols ? w.first_col + w.cols - 1 : w.first_col;
  const double x_south = ax + bx * (q_south + 0.5), y_west = ay + by * (p_west + 0.5);
  if (options.origin_at_crop_centre) {
    r.origin_in_p_frame_m = {x_south + 0.5 * (g.rows - 1) * g.spacing_x_m,
                             y_west + 0.5 * (g.cols - 1) * g.spacing_y_m};
  } else {
    r.origin_in_p_frame_m.setZero();
  }
  g.origin_x_m = x_south - r.origin_in_p_frame_m.x();
  g.origin_y_m = y_west - r.origin_in_p_frame_m.y();
  grid.heights_m.resize(raw.size());
  grid.node_valid.assign(raw.size(), 1);
  for (int row = 0; row < g.rows; ++row) {
    const int q = flip_rows ? w.rows - 1 - row : row;
    for (int col = 0; col < g.cols; ++col) {
      const int p = flip_cols ? w.cols - 1 - col : col;
      const double v = raw[static_cast<std::size_t>(q) * w.cols + p];
      const std::size_t k = static_cast<std::size_t>(row) * g.cols + col;
      const double h = v * scale + offset;
      if (std::isnan(v) || is_no_data_value(v) || !(h >= options.min_valid_height_m) ||
          !(h <= options.max_valid_height_m)) {
        grid.node_valid[k] = 0;
        grid.heights_m[k] = 0.0;
        ++r.no_data_samples;
      } else {
        grid.heights_m[k] = h;
      }
    }
  }
  if (r.no_data_samples == static_cast<int>(raw.size()))
    FileError(path, "every one of the " + std::to_string(raw.size()) +
                        " samples in the window is no-data");

  const std::string name = std::filesystem::path(path).filename().string();
  std::ostringstream description;
  description << "DTM " << name << " (" << r.driver << ") px cols " << w.first_col << ".."
              << w.first_col + w.cols - 1 << " rows " << w.first_row << ".."
              << w.first_row + w.rows - 1;
  HeightField field(std::move(grid), options.height_field, description.str());
  r.filled_nodes = field.FilledNodeCount();
  if (report != nullptr) *report = std::move(r);
  return field;
}

void GdalExportGeoTiff(const HeightField& field, const std::string& path) {
  EnsureGdalRegistered();
  ScopedQuietGdalErrors quiet;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("ExportGeoTiff: '" + path + "': " + what + ": " + GdalMessage());
  };
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  if (driver == nullptr) fail("GDAL has no GTiff driver");
  const GridGeometry& g = field.Geometry();
  char** create_options = nullptr;
  create_options = CSLSetNameValue(create_options, "COMPRESS", "DEFLATE");
  DatasetPtr ds(GDALCreate(driver, path.c_str(), g.cols, g.rows, 1, GDT_Float32, create_options));
  CSLDestroy(create_options);
  if (!ds) fail("cannot create the file");
  // Raster row 0 is the northernmost HeightField row; pixel edges half a post beyond nodes.
  double gt[6] = {g.origin_y_m - 0.5 * g.spacing_y_m,          g.spacing_y_m, 0.0,
                  g.NodeX_m(g.rows - 1) + 0.5 * g.spacing_x_m, 0.0,           -g.spacing_x_m};
  if (GDALSetGeoTransform(ds.get(), gt) != CE_None) fail("cannot set the geotransform");
  if (GDALSetProjection(ds.get(), kLocalFrameWkt) != CE_None) fail("cannot set the CRS");
  GDALSetMetadataItem(ds.get(), "ROVERHM_DESCRIPTION", field.BriefReport().c_str(), nullptr);
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  if (GDALSetRasterNoDataValue(band, kGeoTiffNoDataValue) != CE_None)
    fail("cannot set the no-data value");
  std::vector<float> line(g.cols);
  for (int q = 0; q < g.rows; ++q) {
    const int row = g.rows - 1 - q;
    for (int c = 0; c < g.cols; ++c)
      line[c] = field.NodeValid(row, c) ? static_cast<float>(field.NodeHeight(row, c))
                                        : kGeoTiffNoDataValue;
    if (GDALRasterIO(band, GF_Write, 0, q, g.cols, 1, line.data(), g.cols, 1, GDT_Float32, 0, 0) !=
        CE_None)
      fail("writing row " + std::to_string(q) + " failed");
  }
  CPLErrorReset();
  ds.reset();  // GDALClose flushes and writes the file
  if (CPLGetLastErrorType() >= CE_Failure) fail("closing (flushing) the file failed");
}

const DtmGdalModule kModule{kDtmGdalModuleAbi,   sizeof(DtmLoadOptions), sizeof(DtmLoadReport),
                            sizeof(HeightField), &GdalLoadDtm,           &GdalExportGeoTiff};

}  // namespace
}  // namespace roverhm

extern "C" const roverhm::DtmGdalModule* roverhm_dtm_gdal_module() { return &roverhm::kModule; }
