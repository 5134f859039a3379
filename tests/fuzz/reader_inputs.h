// The readers under fuzzing, one input at a time, shared by the libFuzzer targets
// (tests/fuzz/*_fuzzer.cc, -DROVERHM_FUZZ=ON with clang) and the seeded mutation loop of the
// normal suite (tests/fuzz/reader_mutation_test.cc). The property: any input either loads or is
// refused with a std::exception carrying a message; no crash, no hang, no other exception type,
// no allocation driven by a claimed size (the DTM reader's resource bounds).
//
// A small deterministic mutator (bit flips, token insertion from a format dictionary, span
// deletion/duplication, splicing lines of other corpus members) for the GoogleTest loop; the
// libFuzzer targets use libFuzzer's own.
#pragma once

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/config/yaml_reader.h"
#include "mission/run_config.h"
#include "studies/montecarlo/study_spec.h"
#include "tests/fuzz/dtm_reader_input.h"

namespace roverhm {
namespace fuzz {

// `text` as a run config (ReadRunConfig on the defaults, then Validate) and as a study file
// (ParseStudySpec; `base_dir` resolves a relative `base:`). Exceptions other than std::exception
// escape (a finding).
inline std::vector<FeedOutcome> FeedYamlReaders(const std::string& text, const std::string& base_dir) {
  std::vector<FeedOutcome> out(2);
  try {
    YamlMap root = YamlMap::LoadString(text, "fuzz.yaml");
    RunConfig config;
    ReadRunConfig(root, config);
    config.Validate();
    out[0].loaded = true;
  } catch (const std::exception& e) {
    out[0].message = e.what();
  }
  try {
    const StudySpec spec = ParseStudySpec(text, "fuzz.yaml", base_dir);
    out[1].loaded = !spec.groups.empty();
  } catch (const std::exception& e) {
    out[1].message = e.what();
  }
  return out;
}

// Seeded byte-level mutator.
class Mutator {
 public:
  Mutator(uint64_t seed, std::vector<std::string> dictionary, size_t max_size = 1 << 16)
      : rng_(seed), dictionary_(std::move(dictionary)), max_size_(max_size) {}

  // One to four random edits of `input`; `corpus` supplies lines for splicing.
  std::string Mutate(std::string s, const std::vector<std::string>& corpus) {
    const int edits = 1 + static_cast<int>(Below(4));
    for (int e = 0; e < edits; ++e) {
      switch (Below(6)) {
        case 0:  // flip one bit
          if (!s.empty()) s[Below(s.size())] ^= static_cast<char>(1u << Below(8));
          break;
        case 1:  // insert a token
          s.insert(Below(s.size() + 1), dictionary_[Below(dictionary_.size())]);
          break;
        case 2:  // delete a span
          if (!s.empty()) {
            const size_t at = Below(s.size());
            s.erase(at, 1 + Below(16));
          }
          break;
        case 3:  // duplicate a span
          if (!s.empty()) {
            const size_t at = Below(s.size());
            const std::string span = s.substr(at, 1 + Below(32));
            s.insert(Below(s.size() + 1), span);
          }
          break;
        case 4:  // overwrite a span with a token
          if (!s.empty()) {
            const std::string& t = dictionary_[Below(dictionary_.size())];
            s.replace(Below(s.size()), t.size(), t);
          }
          break;
        default:  // splice a line of another corpus member at a line start
          if (!corpus.empty()) {
            const std::string& other = corpus[Below(corpus.size())];
            const std::string line = LineAt(other, Below(other.size() + 1));
            s.insert(LineStart(s, Below(s.size() + 1)), line);
          }
          break;
      }
    }
    if (s.size() > max_size_) s.resize(max_size_);
    return s;
  }

 private:
  size_t Below(size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }
  static size_t LineStart(const std::string& s, size_t at) {
    const size_t nl = at == 0 ? std::string::npos : s.rfind('\n', at - 1);
    return nl == std::string::npos ? 0 : nl + 1;
  }
  static std::string LineAt(const std::string& s, size_t at) {
    const size_t begin = LineStart(s, std::min(at, s.size()));
    const size_t end = s.find('\n', begin);
    return s.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1);
  }

  std::mt19937_64 rng_;
  std::vector<std::string> dictionary_;
  size_t max_size_;
};

// Tokens of YAML and of the run-config/study schema, numbers at the edges of every range.
inline std::vector<std::string> YamlDictionary() {
  return {":", ": ", " ", "\n", "  ", "- ", "[", "]", "{", "}", ",", "#", "\"", "'", "&a ", "*a",
          "<<: *a", "!!str ", "!!binary ", "~", "null", "true", "false", "-1", "0", "1", "2.5",
          "1e309", "-1e309", ".nan", ".inf", "-.inf", "999999999999999999999", "18446744073709551616",
          "2147483648", "1e-320", "\t", "---\n", "...\n", "? ", "|\n", ">\n", "%YAML 1.2\n",
          "runs: ", "seed: ", "groups:", "vary:", "config:", "base: ", "uniform: ", "choice: ",
          "weights: ", "normal: ", "truncated_normal: ", "mission:", "duration_s: ", "faults:",
          "onset_s: ", "type: ", "terrain:", "integrator:", "max_steps: ", "rtol: ", "waypoints: "};
}

// Tokens of PDS3 labels and values that stress the raster geometry.
inline std::vector<std::string> Pds3Dictionary() {
  return {" = ", "\r\n", "LINES = ", "LINE_SAMPLES = ", "BANDS = ", "RECORD_BYTES = ",
          "LABEL_RECORDS = ", "FILE_RECORDS = ", "^IMAGE = ", "SAMPLE_BITS = ", "SAMPLE_TYPE = ",
          "PC_REAL", "IEEE_REAL", "MSB_INTEGER", "LSB_UNSIGNED_INTEGER", "UNSIGNED_INTEGER", "8",
          "16", "32", "64", "0", "-1", "1", "3", "100000", "2147483647", "4294967296", "1e308",
          "NaN", "16#FF7FFFFB#", "<KM>", "<DEG>", "<METERS/PIXEL>", "OBJECT = ", "END_OBJECT = ",
          "END", "IMAGE", "IMAGE_MAP_PROJECTION", "\"", "(", ")", "MAP_SCALE = ",
          "CENTER_LATITUDE = ", "90", "-90", "LINE_PROJECTION_OFFSET = ", "SCALING_FACTOR = ",
          "OFFSET = ", "\"POLAR STEREOGRAPHIC\"", "\"EQUIRECTANGULAR\""};
}

}  // namespace fuzz
}  // namespace roverhm
