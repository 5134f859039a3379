// The DTM reader under fuzzing, one input at a time (see tests/fuzz/reader_inputs.h); apart so
// that the DTM libFuzzer target needs only the terrain layer.
#pragma once

#include <fstream>
#include <string>

#include "terrain/dtm_loader.h"

namespace roverhm {
namespace fuzz {

// What one reader made of one input.
struct FeedOutcome {
  bool loaded = false;
  std::string message;  // the exception's message when refused
};

// `bytes` written to `scratch_path` (the loader reads files through GDAL, as the CLI does) and
// loaded with LoadDtm (fallback_spacing_m = 1 so that files without georeferencing are read too).
inline FeedOutcome FeedDtmReader(const std::string& bytes, const std::string& scratch_path) {
  FeedOutcome out;
  { std::ofstream(scratch_path, std::ios::binary | std::ios::trunc) << bytes; }
  try {
    DtmLoadOptions o;
    o.fallback_spacing_m = 1.0;
    const HeightField field = LoadDtm(scratch_path, o);
    out.loaded = field.Geometry().rows >= 3;
  } catch (const std::exception& e) {
    out.message = e.what();
  }
  return out;
}

}  // namespace fuzz
}  // namespace roverhm
