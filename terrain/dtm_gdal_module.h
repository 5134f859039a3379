// The GDAL half of the DTM loader (terrain/dtm_loader.h) as a module loaded on first use.
//
// GDAL links about 110 shared libraries. Linked into the executable, the dynamic loader maps
// and relocates all of them at every start (docs/numerics.md §7.3 has the cost), while most
// commands never read a DTM. So the GDAL code is built as its own module,
// libroverhm_gdal.so (terrain/dtm_gdal_module.cc, terrain/CMakeLists.txt), and LoadDtm and
// ExportGeoTiff dlopen it the first time they are called. The module is looked for in the
// build tree, next to an installed binary (<prefix>/<libdir>/roverhm/) and under the
// configured install prefix; one built from other sources (abi or a struct size differs) is
// refused, and when none loads the call throws std::runtime_error listing what was tried.
#pragma once

#include <cstddef>
#include <string>

#include "terrain/dtm_loader.h"

namespace roverhm {

// Bumped whenever DtmGdalModule or the types it passes change in a way sizeof cannot see.
inline constexpr int kDtmGdalModuleAbi = 1;

struct DtmGdalModule {
  int abi;  // kDtmGdalModuleAbi of the module's build
  std::size_t options_size, report_size, field_size;  // sizeof DtmLoadOptions, DtmLoadReport, HeightField
  // LoadDtm after its GDAL-free checks (options valid, `path` a regular file).
  HeightField (*load)(const std::string& path, const DtmLoadOptions& options, DtmLoadReport* report);
  void (*export_geotiff)(const HeightField& field, const std::string& path);
};

}  // namespace roverhm

// The module's one exported entry point.
extern "C" const roverhm::DtmGdalModule* roverhm_dtm_gdal_module();
