// libFuzzer target: the run-config and study-file YAML readers (tests/fuzz/reader_inputs.h).
// Built with -DROVERHM_FUZZ=ON under clang (README "Fuzzing"); seed it with the shipped YAML:
//   build-fuzz/roverhm_yaml_reader_fuzzer -max_total_time=600 corpus/ studies/montecarlo studies/calibrate
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/fuzz/reader_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string base_dir = std::filesystem::temp_directory_path().string();
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const roverhm::fuzz::FeedOutcome& o : roverhm::fuzz::FeedYamlReaders(text, base_dir))
    if (!o.loaded && o.message.empty()) {
      std::fprintf(stderr, "refused without a message\n");
      std::abort();
    }
  return 0;
}
