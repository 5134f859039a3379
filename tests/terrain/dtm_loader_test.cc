// DTM loading and GeoTIFF export. Every input file is written by the test itself: PDS3 images
// byte by byte (GDAL's PDS driver reads PDS3 but cannot write it), GDAL VRT descriptions of raw
// rasters for the geographic, south-up, scaled-integer and complex cases, and GeoTIFFs written
// through GDAL by ExportGeoTiff.
#include "tests/scratch_dir.h"
#include "terrain/dtm_loader.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "terrain/synthetic_terrain.h"
#include "tests/terrain/pds3_test_file.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
using namespace testing_pds3;  // NOLINT: Bits, LinearDtm, Pds3Image, WritePds3 ...

constexpr double kMarsRadius_m = 3396190.0;
// PDS3 special constants (float32 bit patterns).
constexpr std::uint32_t kPdsMissing = 0xFF7FFFFBu;            // NULL / MISSING_CONSTANT
constexpr std::uint32_t kPdsLowReprSaturation = 0xFF7FFFFCu;  // another special value
// Heights are float32 on disk: ~1e-4 m resolution at 2500 m.
constexpr double kFloat32Height_m = 1e-3;

// A GDAL VRT over a raw little-endian raster `raw` (line 0 first).
struct VrtRaster {
  int cols = 0, rows = 0;
  std::string data_type = "Float32";  // GDAL type name
  int pixel_bytes = 4;
  std::string raw;      // rows*cols*pixel_bytes bytes
  std::string srs_wkt;  // empty = no CRS
  double geotransform[6] = {0, 1, 0, 0, 0, -1};
  std::string band_extras;  // e.g. "<Offset>..</Offset>"
};

void WriteVrt(const std::string& path, const VrtRaster& v) {
  const std::string raw_name = fs::path(path).filename().string() + ".raw";
  std::ofstream(fs::path(path).parent_path() / raw_name, std::ios::binary) << v.raw;
  std::ostringstream os;
  os.precision(17);
  os << "<VRTDataset rasterXSize=\"" << v.cols << "\" rasterYSize=\"" << v.rows << "\">\n";
  if (!v.srs_wkt.empty()) os << "  <SRS>" << v.srs_wkt << "</SRS>\n";
  os << "  <GeoTransform>";
  for (int k = 0; k < 6; ++k) os << (k ? ", " : "") << v.geotransform[k];
  os << "</GeoTransform>\n  <VRTRasterBand dataType=\"" << v.data_type
     << "\" band=\"1\" subClass=\"VRTRawRasterBand\">\n    " << v.band_extras << "\n"
     << "    <SourceFilename relativetoVRT=\"1\">" << raw_name << "</SourceFilename>\n"
     << "    <ImageOffset>0</ImageOffset><PixelOffset>" << v.pixel_bytes
     << "</PixelOffset><LineOffset>" << v.pixel_bytes * v.cols
     << "</LineOffset><ByteOrder>LSB</ByteOrder>\n  </VRTRasterBand>\n</VRTDataset>\n";
  std::ofstream(path) << os.str();
}

VrtRaster LinearFloatVrt(int cols, int rows) {
  VrtRaster v;
  v.cols = cols;
  v.rows = rows;
  for (int q = 0; q < rows; ++q)
    for (int p = 0; p < cols; ++p)
      AppendLittleEndian(v.raw, Bits(static_cast<float>(10 * q + p)), 4);
  return v;
}

// Expects `f` to throw std::invalid_argument (a bad input file: exit code 1) whose message contains every one of `parts`.
template <typename F>
void ExpectRuntimeError(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "'" << part << "' missing from: " << e.what();
  }
}

class DtmLoaderTest : public ScratchDirTest {
 protected:
  fs::path ScratchPath(const ::testing::TestInfo& info) const override {
    return fs::path(ROVERHM_BINARY_DIR) / "terrain_test_files" /
           (std::string(info.test_suite_name()) + "." + info.name());
  }
};

TEST_F(DtmLoaderTest, LoadsProjectedPds3NorthUpWithTrueScale) {
  // PROJ's inverse gives longitudes ~77 deg to ~1e-15 relative; differenced over +-2 m (~7e-5
  // deg) that is ~1e-9 relative in k_east. 1e-7 also covers a half-pixel difference in GDAL's
  // PDS origin convention, which moves phi_P by 1 m / R = 3e-7 rad.
  constexpr double kScaleTolerance = 1e-6;
  const Pds3Image image = LinearPds3();
  const std::string path = Path("DTEEC_TEST.IMG");
  WritePds3(path, image);
  DtmLoadReport report;
  const HeightField field = LoadDtm(path, {}, &report);

  EXPECT_EQ(report.driver, "PDS");
  EXPECT_EQ(report.crs_kind, DtmCrsKind::kProjected);
  EXPECT_EQ(report.raster_cols, 10);
  EXPECT_EQ(report.raster_rows, 12);
  const GridGeometry& g = field.Geometry();
  ASSERT_EQ(g.rows, 12);  // lines -> x
  ASSERT_EQ(g.cols, 10);  // samples -> y
  // Equirectangular on a sphere: northing = R phi, so phi_P = Y_P / R, and the true east scale
  // is cos(phi_P) / cos(phi_1). P is the raster centre, within a pixel of the label's value.
  const double label_centre_northing =
      (image.line_projection_offset - 0.5 * image.lines) * image.map_scale_m;
  EXPECT_NEAR(report.reference_crs.y(), label_centre_northing, image.map_scale_m);
  const double phi_p = report.reference_crs.y() / kMarsRadius_m;
  const double k_east = std::cos(phi_p) / std::cos(image.center_latitude_deg * M_PI / 180.0);
  EXPECT_NEAR(report.metres_per_unit_north, 1.0, kScaleTolerance);
  EXPECT_NEAR(report.metres_per_unit_east / k_east, 1.0, kScaleTolerance);
  EXPECT_NEAR(g.spacing_x_m, 2.0, 2.0 * kScaleTolerance);
  EXPECT_NEAR(g.spacing_y_m / (2.0 * k_east), 1.0, kScaleTolerance);
  // Local origin at the crop centre.
  EXPECT_NEAR(g.origin_x_m, -5.5 * g.spacing_x_m, 1e-9);
  EXPECT_NEAR(g.origin_y_m, -4.5 * g.spacing_y_m, 1e-9);

  // Row 0 of the field is the southernmost line (q = 11); column 0 the westernmost sample.
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 10; ++c)
      EXPECT_EQ(field.NodeHeight(r, c), LinearDtm(11 - r, c)) << r << "," << c;
  // The surface rises 0.25 m per post northward and 0.5 m per post eastward.
  const TerrainSample s = field.Sample(0.3, -1.1);
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.gradient.x(), 0.25 / g.spacing_x_m, 1e-9);
  EXPECT_NEAR(s.gradient.y(), 0.5 / g.spacing_y_m, 1e-9);

  // LocalToCrs inverts the georeferencing: the south-west node is the centre of pixel
  // (0, 11) in GDAL's geotransform, whose origin is half a pixel beyond it.
  const Eigen::Vector2d sw = report.LocalToCrs(g.origin_x_m, g.origin_y_m);
  const Eigen::Vector2d centre = report.LocalToCrs(0.0, 0.0);
  EXPECT_NEAR(centre.x(), report.reference_crs.x(), 1e-6);
  EXPECT_NEAR(centre.y(), report.reference_crs.y(), 1e-6);
  EXPECT_NEAR(centre.x() - sw.x(), 4.5 * image.map_scale_m, 1e-6);  // CRS metres, not true
  EXPECT_NEAR(centre.y() - sw.y(), 5.5 * image.map_scale_m, 1e-6);
  EXPECT_NE(field.BriefReport().find("DTEEC_TEST.IMG"), std::string::npos) << field.BriefReport();
}

TEST_F(DtmLoaderTest, WithoutTrueScaleUsesProjectedMetresAndChosenOrigin) {
  const Pds3Image image = LinearPds3();
  const std::string path = Path("flat_scale.IMG");
  WritePds3(path, image);
  DtmLoadOptions options;
  options.true_scale = false;
  DtmLoadReport report;
  const HeightField centred = LoadDtm(path, options, &report);
  EXPECT_EQ(centred.Geometry().spacing_y_m, 2.0);
  EXPECT_EQ(report.metres_per_unit_east, 1.0);
  // P one pixel-centre north-east of the raster centre, origin kept at P.
  options.reference_crs = report.reference_crs + Eigen::Vector2d(1.0, 1.0);
  options.origin_at_crop_centre = false;
  const HeightField at_p = LoadDtm(path, options);
  EXPECT_NEAR(at_p.Geometry().origin_x_m, centred.Geometry().origin_x_m - 1.0, 1e-9);
  EXPECT_NEAR(at_p.Geometry().origin_y_m, centred.Geometry().origin_y_m - 1.0, 1e-9);
  EXPECT_NEAR(at_p.Sample(-1.0, -1.0).height_m, centred.Sample(0.0, 0.0).height_m, 1e-9);
}

TEST_F(DtmLoaderTest, Pds3WithoutMapProjectionNeedsFallbackSpacing) {
  Pds3Image image = LinearPds3();
  image.map_projection = false;
  const std::string path = Path("no_projection.IMG");
  WritePds3(path, image);
  ExpectRuntimeError([&] { LoadDtm(path); }, {path, "no geotransform", "fallback_spacing_m"});
  DtmLoadOptions options;
  options.fallback_spacing_m = 1.5;
  DtmLoadReport report;
  const HeightField field = LoadDtm(path, options, &report);
  EXPECT_EQ(report.crs_kind, DtmCrsKind::kNone);
  EXPECT_EQ(field.Geometry().spacing_x_m, 1.5);
  EXPECT_EQ(field.Geometry().spacing_y_m, 1.5);
  EXPECT_EQ(field.NodeHeight(0, 0), LinearDtm(11, 0));  // still north-up
}

TEST_F(DtmLoaderTest, MissingConstantAndOtherSpecialValuesAreNoData) {
  Pds3Image image = LinearPds3();
  image.bits[3 * image.samples + 4] = kPdsMissing;            // line 3, sample 4
  image.bits[8 * image.samples + 1] = kPdsLowReprSaturation;  // line 8, sample 1
  const std::string path = Path("holes.IMG");
  WritePds3(path, image);

  DtmLoadReport report;
  const HeightField field = LoadDtm(path, {}, &report);
  EXPECT_EQ(report.no_data_samples, 2);
  EXPECT_EQ(field.NoDataNodeCount(), 2);
  EXPECT_FALSE(field.NodeValid(11 - 3, 4));
  EXPECT_FALSE(field.NodeValid(11 - 8, 1));
  const GridGeometry& g = field.Geometry();
  const TerrainSample near_hole = field.Sample(g.NodeX_m(8) + 0.1, g.NodeY_m(4) + 0.1);
  EXPECT_FALSE(near_hole.valid);
  EXPECT_TRUE(std::isfinite(near_hole.height_m));
  EXPECT_TRUE(field.Sample(g.NodeX_m(1) + 0.1, g.NodeY_m(8) + 0.1).valid);  // far from both

  // With an unbounded valid range only the band's declared no-data value (MISSING_CONSTANT)
  // remains no-data: the match is by value, not by range.
  DtmLoadOptions unbounded;
  unbounded.min_valid_height_m = -std::numeric_limits<double>::infinity();
  unbounded.max_valid_height_m = std::numeric_limits<double>::infinity();
  const HeightField by_value = LoadDtm(path, unbounded);
  EXPECT_FALSE(by_value.NodeValid(11 - 3, 4));
  EXPECT_TRUE(by_value.NodeValid(11 - 8, 1));
}

TEST_F(DtmLoaderTest, NoDataIsFilledOnRequest) {
  constexpr double kPlanarFill_m = 1e-6;  // harmonic fill of planar float32 data: exact + rounding
  Pds3Image image = LinearPds3();
  image.bits[3 * image.samples + 4] = kPdsMissing;
  image.bits[3 * image.samples + 5] = kPdsMissing;
  const std::string path = Path("fill.IMG");
  WritePds3(path, image);
  DtmLoadOptions options;
  options.height_field.fill = NoDataFill::kLaplace;
  DtmLoadReport report;
  const HeightField field = LoadDtm(path, options, &report);
  EXPECT_EQ(report.no_data_samples, 2);
  EXPECT_EQ(report.filled_nodes, 2);
  EXPECT_EQ(field.NoDataNodeCount(), 0);
  EXPECT_TRUE(field.NodeFilled(11 - 3, 4));
  EXPECT_NEAR(field.NodeHeight(11 - 3, 4), LinearDtm(3, 4), kPlanarFill_m);
  EXPECT_NEAR(field.NodeHeight(11 - 3, 5), LinearDtm(3, 5), kPlanarFill_m);
  EXPECT_TRUE(field.Sample(field.Geometry().NodeX_m(8), field.Geometry().NodeY_m(4)).valid);
}

TEST_F(DtmLoaderTest, TruncatedPds3GivesClearError) {
  Pds3Image image = LinearPds3();
  image.data_bytes_to_write = 4 * image.samples * 5 + 7;  // 5 lines and a bit of a sixth
  const std::string path = Path("truncated.IMG");
  WritePds3(path, image);
  ExpectRuntimeError([&] { LoadDtm(path); }, {path, "truncated or corrupt"});
}

TEST_F(DtmLoaderTest, ClaimedSizeBeyondTheFileIsRefusedBeforeAllocation) {
  // The label claims 100000 x 100000 float32 samples (40 GB); the file holds 10 bytes of data.
  Pds3Image image;
  image.lines = image.samples = 100000;
  image.bits = {Bits(1.0f), Bits(2.0f), Bits(3.0f)};
  image.data_bytes_to_write = 10;
  const std::string path = Path("huge_claim.IMG");
  WritePds3(path, image);
  ExpectRuntimeError([&] { LoadDtm(path); },
                     {path, "claims a 100000x100000 px raster of Float32", "truncated or corrupt"});
}

TEST_F(DtmLoaderTest, WindowAboveTheCellLimitIsRefused) {
  // A VRT (a virtual format: bounded by kDtmMaxCompressionRatio, not by its bytes) mosaicking a
  // 100 x 100 PDS3 image into a raster one line larger than kDtmMaxWindowCells allows.
  Pds3Image image;
  image.lines = image.samples = 100;
  image.map_projection = false;
  for (int k = 0; k < 100 * 100; ++k) image.bits.push_back(Bits(static_cast<float>(k % 7)));
  WritePds3(Path("source.IMG"), image);
  const std::string path = Path("mosaic.vrt");
  std::ofstream(path) << "<VRTDataset rasterXSize=\"8192\" rasterYSize=\"8193\">\n"
                      << "  <GeoTransform>0, 1, 0, 0, 0, -1</GeoTransform>\n"
                      << "  <VRTRasterBand dataType=\"Float32\" band=\"1\"><SimpleSource>\n"
                      << "    <SourceFilename relativeToVRT=\"1\">source.IMG</SourceFilename><SourceBand>1</SourceBand>\n"
                      << "    <SrcRect xOff=\"0\" yOff=\"0\" xSize=\"100\" ySize=\"100\"/>"
                      << "<DstRect xOff=\"0\" yOff=\"0\" xSize=\"100\" ySize=\"100\"/>\n"
                      << "  </SimpleSource></VRTRasterBand>\n</VRTDataset>\n";
  ASSERT_GT(4.0 * 100 * 100, 4.0 * 8192 * 8193 / kDtmMaxCompressionRatio);  // passes the size bound
  ExpectRuntimeError([&] { LoadDtm(path); }, {path, "8192x8193 px exceeds the limit", "crop"});
  // A crop within the limit loads.
  DtmLoadOptions o;
  o.crop_pixels = DtmPixelWindow{0, 0, 8, 8};
  const HeightField f = LoadDtm(path, o);
  EXPECT_EQ(f.Geometry().rows, 8);
  EXPECT_EQ(f.Geometry().cols, 8);
}

TEST_F(DtmLoaderTest, CorruptOrMissingFileGivesClearError) {
  const std::string garbage = Path("garbage.IMG");
  std::ofstream(garbage) << "this is not a PDS label\r\nnor anything GDAL reads\r\n";
  ExpectRuntimeError([&] { LoadDtm(garbage); }, {garbage, "GDAL cannot open", "not recognized"});
  const std::string missing = Path("missing.IMG");
  ExpectRuntimeError([&] { LoadDtm(missing); }, {missing, "not found"});
}

TEST_F(DtmLoaderTest, AllNoDataGivesClearError) {
  Pds3Image image = LinearPds3();
  for (auto& b : image.bits) b = kPdsMissing;
  const std::string path = Path("empty.IMG");
  WritePds3(path, image);
  ExpectRuntimeError([&] { LoadDtm(path); }, {path, "no-data"});
}

TEST_F(DtmLoaderTest, CropsInPixelsAndInMetres) {
  const std::string path = Path("crop.IMG");
  WritePds3(path, LinearPds3());
  DtmLoadOptions pixels;
  pixels.crop_pixels = DtmPixelWindow{2, 3, 5, 4};  // samples 2..6, lines 3..6
  DtmLoadReport report;
  const HeightField by_pixels = LoadDtm(path, pixels, &report);
  ASSERT_EQ(by_pixels.Geometry().rows, 4);
  ASSERT_EQ(by_pixels.Geometry().cols, 5);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) EXPECT_EQ(by_pixels.NodeHeight(r, c), LinearDtm(6 - r, 2 + c));
  EXPECT_EQ(report.window.first_row, 3);

  // Without true scale pixel centres sit at odd metres from the raster centre P: x = +-1, +-3,
  // ... (12 lines) and y = +-1, ... (10 samples). Keep x in [-3.5, 5.5], y in [-4, 2].
  DtmLoadOptions metres;
  metres.true_scale = false;
  metres.crop_m = TerrainBounds{-3.5, 5.5, -4.0, 2.0};
  const HeightField by_metres = LoadDtm(path, metres, &report);
  ASSERT_EQ(by_metres.Geometry().rows, 5);  // x = -3, -1, 1, 3, 5 -> lines 7..3
  ASSERT_EQ(by_metres.Geometry().cols, 3);  // y = -3, -1, 1 -> samples 3..5
  EXPECT_EQ(report.window.first_row, 3);
  EXPECT_EQ(report.window.first_col, 3);
  EXPECT_EQ(by_metres.NodeHeight(0, 0), LinearDtm(7, 3));
  EXPECT_EQ(by_metres.NodeHeight(4, 2), LinearDtm(3, 5));
  EXPECT_NEAR(by_metres.Geometry().origin_x_m, -4.0, 1e-9);  // re-centred on the crop
}

TEST_F(DtmLoaderTest, EmptyOrTooSmallCropGivesClearError) {
  const std::string path = Path("small.IMG");
  WritePds3(path, LinearPds3());
  DtmLoadOptions far_away;
  far_away.crop_m = TerrainBounds{500.0, 600.0, 0.0, 10.0};
  ExpectRuntimeError([&] { LoadDtm(path, far_away); }, {path, "empty crop"});
  DtmLoadOptions sliver;
  sliver.true_scale = false;
  sliver.crop_m = TerrainBounds{-2.0, 2.0, -10.0, 10.0};  // two lines
  ExpectRuntimeError([&] { LoadDtm(path, sliver); }, {path, "at least 3x3"});
  DtmLoadOptions both;
  both.crop_m = far_away.crop_m;
  both.crop_pixels = DtmPixelWindow{0, 0, 3, 3};
  EXPECT_THROW(LoadDtm(path, both), std::invalid_argument);
}

TEST_F(DtmLoaderTest, UnsupportedBandTypeGivesClearError) {
  VrtRaster v;
  v.cols = v.rows = 4;
  v.data_type = "CFloat32";
  v.pixel_bytes = 8;
  v.raw.assign(4 * 4 * 8, '\0');
  const std::string path = Path("complex.vrt");
  WriteVrt(path, v);
  ExpectRuntimeError([&] { LoadDtm(path); }, {path, "unsupported band type CFloat32"});
}

TEST_F(DtmLoaderTest, GeographicCrsUsesBodyRadius) {
  constexpr double kTolerance_m = 1e-9;  // closed-form scale, double rounding only
  VrtRaster v = LinearFloatVrt(8, 6);
  v.srs_wkt =
      "GEOGCS[\"Mars 2000\",DATUM[\"D_Mars_2000\",SPHEROID[\"Mars_2000_IAU_IAG\",3396190.0,0.0]],"
      "PRIMEM[\"Reference_Meridian\",0],UNIT[\"degree\",0.0174532925199433]]";
  const double gt[6] = {77.4, 1e-4, 0.0, 18.45, 0.0, -1e-4};
  std::copy(gt, gt + 6, v.geotransform);
  const std::string path = Path("geographic.vrt");
  WriteVrt(path, v);
  const double lat_p = 18.45 - 3e-4;  // raster centre
  DtmLoadReport report;
  const HeightField mars = LoadDtm(path, {}, &report);
  EXPECT_EQ(report.crs_kind, DtmCrsKind::kGeographic);
  EXPECT_NEAR(report.reference_crs.y(), lat_p, 1e-12);
  EXPECT_NEAR(mars.Geometry().spacing_x_m, kMarsRadius_m * 1e-4 * M_PI / 180.0, kTolerance_m);
  EXPECT_NEAR(mars.Geometry().spacing_y_m,
              kMarsRadius_m * std::cos(lat_p * M_PI / 180.0) * 1e-4 * M_PI / 180.0, kTolerance_m);
  EXPECT_EQ(mars.NodeHeight(0, 0), 50.0f);  // southern line q = 5, sample 0
  DtmLoadOptions moon;
  moon.body_radius_m = 1737400.0;
  const HeightField lunar = LoadDtm(path, moon);
  EXPECT_NEAR(lunar.Geometry().spacing_x_m / mars.Geometry().spacing_x_m, 1737400.0 / kMarsRadius_m,
              1e-12);
}

TEST_F(DtmLoaderTest, BandScaleAndOffsetAreApplied) {
  VrtRaster v;
  v.cols = 4;
  v.rows = 3;
  v.data_type = "Int16";
  v.pixel_bytes = 2;
  for (int k = 0; k < 12; ++k)
    AppendLittleEndian(v.raw, static_cast<std::uint16_t>(-300 + 7 * k), 2);
  v.band_extras = "<Offset>-2000</Offset><Scale>0.01</Scale>";
  const std::string path = Path("scaled.vrt");
  WriteVrt(path, v);
  const HeightField field = LoadDtm(path);
  // Node (r, c) is raster line 2 - r, sample c: raw -300 + 7 (4 (2 - r) + c).
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(field.NodeHeight(r, c), -2000.0 + 0.01 * (-300 + 7 * (4 * (2 - r) + c)), 1e-9);
}

TEST_F(DtmLoaderTest, RowOrderFollowsTheGeotransformSign) {
  VrtRaster v = LinearFloatVrt(5, 4);  // value 10 q + p
  const std::string north_up = Path("north_up.vrt");
  WriteVrt(north_up, v);
  v.geotransform[5] = 1.0;  // rows grow northward
  const std::string south_up = Path("south_up.vrt");
  WriteVrt(south_up, v);
  const HeightField a = LoadDtm(north_up), b = LoadDtm(south_up);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 5; ++c) {
      EXPECT_EQ(a.NodeHeight(r, c), 10.0 * (3 - r) + c);
      EXPECT_EQ(b.NodeHeight(r, c), 10.0 * r + c);
    }
  EXPECT_LT(a.Sample(0.2, 0.1).gradient.x(), 0.0);  // q grows southward: lower to the north
  EXPECT_GT(b.Sample(0.2, 0.1).gradient.x(), 0.0);
}

TEST_F(DtmLoaderTest, GeoTiffExportRoundTrip) {
  SyntheticTerrainOptions synthetic;
  synthetic.size_x_m = 10.0;
  synthetic.size_y_m = 12.0;
  synthetic.spacing_m = 0.5;
  synthetic.rock_min_diameter_m = 1.0;
  synthetic.rock_max_diameter_m = 2.0;
  const HeightField source = MakeSyntheticTerrain(synthetic);
  HeightGrid grid{source.Geometry(), source.Heights(), {}};
  grid.node_valid.assign(grid.heights_m.size(), 1);
  grid.node_valid[5 * grid.geometry.cols + 7] = 0;  // a no-data node must survive the trip
  const HeightField original(grid, {}, "export test");
  const std::string path = Path("terrain.tif");
  ExportGeoTiff(original, path);

  DtmLoadOptions same_frame;
  same_frame.reference_crs = Eigen::Vector2d::Zero();
  same_frame.origin_at_crop_centre = false;
  DtmLoadReport report;
  const HeightField loaded = LoadDtm(path, same_frame, &report);
  EXPECT_EQ(report.driver, "GTiff");
  EXPECT_EQ(report.crs_kind, DtmCrsKind::kLocal);
  const GridGeometry& a = original.Geometry();
  const GridGeometry& b = loaded.Geometry();
  ASSERT_EQ(b.rows, a.rows);
  ASSERT_EQ(b.cols, a.cols);
  EXPECT_NEAR(b.origin_x_m, a.origin_x_m, 1e-9);
  EXPECT_NEAR(b.origin_y_m, a.origin_y_m, 1e-9);
  EXPECT_NEAR(b.spacing_x_m, a.spacing_x_m, 1e-12);
  EXPECT_NEAR(b.spacing_y_m, a.spacing_y_m, 1e-12);
  for (int r = 0; r < a.rows; ++r) {
    for (int c = 0; c < a.cols; ++c) {
      ASSERT_EQ(loaded.NodeValid(r, c), original.NodeValid(r, c)) << r << "," << c;
      if (original.NodeValid(r, c)) {
        EXPECT_EQ(loaded.NodeHeight(r, c), static_cast<float>(original.NodeHeight(r, c)));
      }
    }
  }
  EXPECT_NEAR(loaded.Sample(1.3, -2.1).height_m, original.Sample(1.3, -2.1).height_m,
              kFloat32Height_m);
  // The synthetic patch is centred, so the default (crop-centred) frame is the same frame.
  const HeightField centred = LoadDtm(path);
  EXPECT_NEAR(centred.Geometry().origin_x_m, a.origin_x_m, 1e-9);
}

TEST_F(DtmLoaderTest, ExportToMissingDirectoryGivesClearError) {
  const std::string path = Path("no/such/dir/terrain.tif");
  try {
    ExportGeoTiff(MakeSyntheticTerrain(), path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(DtmLoadOptionsTest, ValidateNamesOffendingField) {
  DtmLoadOptions options;
  options.body_radius_m = -1.0;
  try {
    options.Validate();
    FAIL() << "negative radius accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("body_radius_m = -1"), std::string::npos) << e.what();
  }
  options = {};
  options.crop_pixels = DtmPixelWindow{0, 0, 2, 10};
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
