// libFuzzer target: the DTM reader. Each input is written to a scratch file and loaded through
// GDAL by LoadDtm, as the CLI does (tests/fuzz/dtm_reader_input.h). Built with -DROVERHM_FUZZ=ON
// under clang (README "Fuzzing"); seed it with a few small .IMG/.tif files.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/fuzz/dtm_reader_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string scratch =
      (std::filesystem::temp_directory_path() / ("roverhm_dtm_fuzz_" + std::to_string(::getpid()) + ".IMG"))
          .string();
  const roverhm::fuzz::FeedOutcome o =
      roverhm::fuzz::FeedDtmReader(std::string(reinterpret_cast<const char*>(data), size), scratch);
  if (!o.loaded && o.message.empty()) {
    std::fprintf(stderr, "refused without a message\n");
    std::abort();
  }
  return 0;
}
