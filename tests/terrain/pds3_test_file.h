// Test helper: HiRISE-style PDS3 DTM files written byte by byte (GDAL's PDS driver reads PDS3
// but cannot write it), shared by the DTM loader tests and the reader mutation loop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace roverhm {
namespace testing_pds3 {

inline std::uint32_t Bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

inline void AppendLittleEndian(std::string& out, std::uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}

// Height of the test DTMs at raster line q (0 = north) and sample p (0 = west): rises 0.25 m
// per line northward and 0.5 m per sample eastward.
inline float LinearDtm(int q, int p) { return static_cast<float>(-2500.0 - 0.25 * q + 0.5 * p); }

struct Pds3Image {
  int lines = 12;
  int samples = 10;
  std::vector<std::uint32_t> bits;  // lines*samples float32 patterns, line 0 first
  bool map_projection = true;
  double map_scale_m = 2.0;
  double center_latitude_deg = 15.0;             // standard parallel of the equirectangular map
  double line_projection_offset = 545000.5;      // puts the image near 18.4 N (Jezero)
  double sample_projection_offset = -2213000.5;  // ... and 77.3 E
  std::size_t data_bytes_to_write = std::numeric_limits<std::size_t>::max();  // < all: truncated
};

inline Pds3Image LinearPds3() {
  Pds3Image image;
  for (int q = 0; q < image.lines; ++q)
    for (int p = 0; p < image.samples; ++p) image.bits.push_back(Bits(LinearDtm(q, p)));
  return image;
}

// A HiRISE-style PDS3 DTM: attached ASCII label (CRLF), FIXED_LENGTH records of one image
// line each, label padded to whole records, then PC_REAL (little-endian float32) lines.
inline std::string Pds3Bytes(const Pds3Image& image) {
  const int record_bytes = 4 * image.samples;
  auto label = [&](int label_records) {
    std::ostringstream os;
    os.precision(12);
    const char* nl = "\r\n";
    os << "PDS_VERSION_ID = PDS3" << nl << "RECORD_TYPE = FIXED_LENGTH" << nl
       << "RECORD_BYTES = " << record_bytes << nl
       << "FILE_RECORDS = " << label_records + image.lines << nl
       << "LABEL_RECORDS = " << label_records << nl << "^IMAGE = " << label_records + 1 << nl
       << "TARGET_NAME = MARS" << nl << "OBJECT = IMAGE" << nl << "  LINES = " << image.lines << nl
       << "  LINE_SAMPLES = " << image.samples << nl << "  BANDS = 1" << nl
       << "  SAMPLE_TYPE = PC_REAL" << nl << "  SAMPLE_BITS = 32" << nl << "  UNIT = METER" << nl
       << "  MISSING_CONSTANT = 16#FF7FFFFB#" << nl << "END_OBJECT = IMAGE" << nl;
    if (image.map_projection) {
      os << "OBJECT = IMAGE_MAP_PROJECTION" << nl << "  MAP_PROJECTION_TYPE = \"EQUIRECTANGULAR\""
         << nl << "  A_AXIS_RADIUS = 3396.19 <KM>" << nl << "  B_AXIS_RADIUS = 3396.19 <KM>" << nl
         << "  C_AXIS_RADIUS = 3396.19 <KM>" << nl << "  COORDINATE_SYSTEM_NAME = PLANETOCENTRIC"
         << nl << "  POSITIVE_LONGITUDE_DIRECTION = EAST" << nl
         << "  CENTER_LATITUDE = " << image.center_latitude_deg << " <DEG>" << nl
         << "  CENTER_LONGITUDE = 0.0 <DEG>" << nl << "  MAP_SCALE = " << image.map_scale_m
         << " <METERS/PIXEL>" << nl << "  LINE_PROJECTION_OFFSET = " << image.line_projection_offset
         << " <PIXEL>" << nl << "  SAMPLE_PROJECTION_OFFSET = " << image.sample_projection_offset
         << " <PIXEL>" << nl << "END_OBJECT = IMAGE_MAP_PROJECTION" << nl;
    }
    os << "END" << nl;
    return os.str();
  };
  int label_records = 1;
  while (static_cast<int>(label(label_records).size()) > label_records * record_bytes)
    ++label_records;
  std::string bytes = label(label_records);
  bytes.resize(static_cast<std::size_t>(label_records) * record_bytes, ' ');
  std::string data;
  for (std::uint32_t b : image.bits) AppendLittleEndian(data, b, 4);
  if (image.data_bytes_to_write < data.size()) data.resize(image.data_bytes_to_write);
  return bytes + data;
}

inline void WritePds3(const std::string& path, const Pds3Image& image) {
  std::ofstream(path, std::ios::binary) << Pds3Bytes(image);
}

}  // namespace testing_pds3
}  // namespace roverhm
