// DTM files: load a digital terrain model (HiRISE PDS3 .IMG, GeoTIFF or anything else GDAL
// reads as a raster) into a HeightField in local metres, and export a HeightField as GeoTIFF.
//
// Georeferencing. GDAL gives an affine geotransform gt: the centre of pixel (column p, row q)
// has CRS coordinates
//     X = gt[0] + (p + 1/2) gt[1],     Y = gt[3] + (q + 1/2) gt[5]
// (rotated/sheared transforms are rejected). Raster rows usually grow southward (gt[5] < 0);
// the loader maps rows to x (north) and columns to y (east) whatever the signs. A reference
// point P = (X_P, Y_P) in CRS units (default: the raster centre) defines the P frame
//     x = k_north (Y - Y_P),    y = k_east (X - X_P)     (metres, x grid-north, y grid-east)
// with k the true metres per CRS unit at P:
//   * projected CRS (HiRISE DTMs: equirectangular in metres): k = the CRS linear unit; with
//     true_scale (default) additionally the projection's local scale factors at P, measured by
//     transforming +-1 pixel offsets to the CRS's own geographic base (PROJ) and measuring the
//     arc on its semi-major-axis sphere. For equirectangular with standard parallel phi_1 this is
//     k_east = cos(phi_P) / cos(phi_1), k_north = 1: HiRISE labels often put phi_1 several
//     degrees from the scene, and without it east-west slopes would be off by that ratio.
//   * geographic CRS (degrees): k_north = R pi/180, k_east = R cos(phi_P) pi/180 with
//     R = body_radius_m (Mars by default): a local equirectangular frame true at P.
//   * local/engineering CRS or no CRS (e.g. a file written by ExportGeoTiff): its linear unit,
//     metres if unknown.
//   * no geotransform at all (e.g. a PDS label without IMAGE_MAP_PROJECTION): pixels of
//     fallback_spacing_m, row 0 north, P at the raster centre; an error if that option is 0.
// The returned HeightField's local frame is the P frame shifted so that the crop's centre is
// the origin (origin_at_crop_centre, default) or the P frame itself. The affine map back to the
// CRS is DtmLoadReport::LocalToCrs. Over a few km the frame is a tangent-plane approximation:
// x is grid north, and distances are true at P to first order.
//
// Region of interest: at most one of crop_m (a rectangle in the P frame, metres; the pixels
// whose centres fall inside it are read) or crop_pixels (a window of the raster). Only the
// window is read from disk, so a crop of a large HiRISE DTM is cheap.
//
// No-data: a sample is no-data if it equals the band's no-data value (compared in the band's
// own type, so a float32 MISSING_CONSTANT such as 16#FF7FFFFB# matches exactly), is NaN, or,
// after the band's scale/offset, lies outside [min_valid_height_m, max_valid_height_m] (which
// also catches the other PDS special constants, all near -3.4e38). The HeightField then fills
// or keeps them per height_field.fill (see terrain/height_field.h).
//
// Resource bounds, checked before anything is allocated or read: the raster's claimed size
// (RasterXSize x RasterYSize x bytes per sample) must fit the bytes of its file(s) (all of
// GDALGetFileList): an uncompressed format (PDS3, ISIS, ENVI/EHdr, an uncompressed GeoTIFF) must
// hold at least that many bytes, any other at least 1/kDtmMaxCompressionRatio of them, so a short
// file whose label claims 100000 x 100000 floats is refused as truncated instead of allocating
// 80 GB; and the window read may hold at most kDtmMaxWindowCells samples (crop a larger raster).
//
// GDAL is loaded with the first call: the GDAL code is the module libroverhm_gdal.so
// (terrain/dtm_gdal_module.h), so that commands which read no DTM do not pay GDAL's start-up.
// If the module cannot be loaded, LoadDtm and ExportGeoTiff throw std::runtime_error saying so.
//
// Errors: bad options -> std::invalid_argument naming the field; anything about the file
// (missing, unreadable, truncated, corrupt, claimed size beyond the file or the cell limit,
// unsupported band type, crop outside the raster, fewer than 3x3 pixels, every sample no-data)
// -> std::invalid_argument (bad input: exit code 1 of roverhm) with the path and what went
// wrong (including GDAL's own message).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "terrain/height_field.h"

namespace roverhm {

// Most samples LoadDtm reads at once: 2^26 (8192 x 8192), about 2.5 GB with the HeightField's
// working arrays (~40 bytes per node); HiRISE DTMs above it are loaded through a crop.
inline constexpr long long kDtmMaxWindowCells = 1LL << 26;
// Largest claimed-to-file size ratio accepted for compressed or virtual formats (DEFLATE peaks
// near 1000:1 on constant data; real DTMs compress 2-4:1).
inline constexpr double kDtmMaxCompressionRatio = 1.0e4;

// A window of raster pixels: columns (samples) from the west edge, rows (lines) from the top.
struct DtmPixelWindow {
  int first_col = 0;  // >= 0
  int first_row = 0;  // >= 0
  int cols = 0;       // >= 3
  int rows = 0;       // >= 3
};

enum class DtmCrsKind { kProjected, kGeographic, kLocal, kNone };
const char* ToString(DtmCrsKind kind);

struct DtmLoadOptions {
  int band = 1;                                  // 1-based raster band, >= 1
  std::optional<Eigen::Vector2d> reference_crs;  // P as (X, Y) in CRS units: (easting, northing)
                                                 // or (lon, lat) degrees; unset = raster centre
  std::optional<TerrainBounds> crop_m;           // ROI in the P frame, metres (x north, y east)
  std::optional<DtmPixelWindow> crop_pixels;     // ROI in raster pixels; not with crop_m
  bool origin_at_crop_centre = true;             // local origin at the crop centre, else at P
  bool true_scale = true;                        // projected CRS: apply local scale factors at P
  double body_radius_m = 3396190.0;              // geographic CRS: sphere radius, > 0 (Mars)
  double fallback_spacing_m = 0.0;               // raster without geotransform: post spacing,
                                                 // >= 0, 0 = refuse such files
  double min_valid_height_m = -1.0e5;            // samples outside [min, max] are no-data
  double max_valid_height_m = 1.0e5;             // > min_valid_height_m
  HeightFieldOptions height_field;               // interpolation and no-data fill
  // Throws std::invalid_argument naming the offending field and its value.
  void Validate() const;
};

// What LoadDtm read and how it placed it.
struct DtmLoadReport {
  std::string path;
  std::string driver;  // GDAL short name: "PDS", "GTiff", ...
  int raster_cols = 0, raster_rows = 0;
  DtmPixelWindow window;  // pixels actually read
  DtmCrsKind crs_kind = DtmCrsKind::kNone;
  std::string crs_name;
  Eigen::Vector2d reference_crs = Eigen::Vector2d::Zero();        // P in CRS units
  double metres_per_unit_north = 1.0;                             // k_north
  double metres_per_unit_east = 1.0;                              // k_east
  Eigen::Vector2d origin_in_p_frame_m = Eigen::Vector2d::Zero();  // local origin, P frame
  int no_data_samples = 0;                                        // in the window, before filling
  int filled_nodes = 0;

  // CRS coordinates (X, Y) of the local point (x_m north, y_m east); exact inverse of the
  // loader's affine georeferencing.
  Eigen::Vector2d LocalToCrs(double x_m, double y_m) const;
  std::string BriefReport() const;
};

// Loads band options.band of `path` (see the file comment). `report`, if given, is filled.
HeightField LoadDtm(const std::string& path, const DtmLoadOptions& options = {},
                    DtmLoadReport* report = nullptr);

// No-data value written by ExportGeoTiff: the HiRISE/PDS float32 NULL, 16#FF7FFFFB#.
inline constexpr float kGeoTiffNoDataValue = -3.4028226550889045e+38f;

// Writes `field` as a single-band float32 GeoTIFF (DEFLATE) at `path`, north up: raster row 0
// is the field's northernmost row; geotransform in the field's local metres (X = y east,
// Y = x north) under a local engineering CRS "roverhm local frame"; no-data nodes as
// kGeoTiffNoDataValue, declared as the band's no-data value; BriefReport() as metadata item
// ROVERHM_DESCRIPTION. LoadDtm(path, {reference_crs = (0, 0), origin_at_crop_centre = false})
// reads it back on the same grid. Throws std::runtime_error with the path on failure.
void ExportGeoTiff(const HeightField& field, const std::string& path);

}  // namespace roverhm
