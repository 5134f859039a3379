// Seeded mutation loop over the YAML readers (run config, study file) and the DTM reader (a tiny
// PDS3 file through GDAL): a few thousand mutated inputs, each of which must either load or be
// refused with a std::exception that has a message. Built in the sanitizer preset too, so that
// ASan/UBSan see every one of them (tests/fuzz/reader_inputs.h; libFuzzer targets for longer
// campaigns: README "Fuzzing").
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/fuzz/reader_inputs.h"
#include "tests/read_text.h"
#include "tests/terrain/pds3_test_file.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

// Fixed seeds: the loop is the same inputs on every run (a failure reproduces), and the counts
// keep it to a few seconds in Release and well under 20 s under ASan.
constexpr uint64_t kYamlSeed = 20241216;
constexpr int kYamlMutations = 3000;
constexpr uint64_t kDtmSeed = 77;
constexpr int kDtmMutations = 1000;

struct Seed {
  std::string text;
  std::string dir;  // base_dir of the file it came from
};

// Every shipped study and run-config YAML, plus inline run configs touching each section.
std::vector<Seed> YamlCorpus() {
  std::vector<Seed> out;
  for (const char* dir : {"studies/montecarlo", "studies/calibrate"})
    for (const auto& e : fs::directory_iterator(fs::path(ROVERHM_SOURCE_DIR) / dir))
      if (e.path().extension() == ".yaml") out.push_back({ReadText(e.path()), e.path().parent_path().string()});
  const std::string here = fs::temp_directory_path().string();
  out.push_back({"mission: {kind: waypoints, waypoints: [[5, 0], [5, 5]], duration_s: 20}\n"
                 "faults:\n  - {type: motor-degradation, onset_s: 12, magnitude: 0.4, wheel: middle-left}\n"
                 "monitor:\n  velocity_threshold: {c: 0.015}\n  health: {mode: monotone}\n", here});
  out.push_back({"integrator: {max_steps: 1000, rtol: 1e-6}\nmission: {start: {x_m: 1, y_m: 2, heading_deg: 30}}\n"
                 "sensors: {speed_noise_m_s: 0.01}\nobserver: {mode: open_loop}\n", here});
  return out;
}

TEST(ReaderMutation, YamlReadersLoadOrRefuseWithAMessage) {
  const std::vector<Seed> corpus = YamlCorpus();
  ASSERT_GE(corpus.size(), 4u);
  std::vector<std::string> texts;
  for (const Seed& s : corpus) texts.push_back(s.text);
  // The unmutated corpus loads, as a run config or as a study: the loop starts from valid inputs.
  for (const Seed& s : corpus) {
    const auto outcomes = fuzz::FeedYamlReaders(s.text, s.dir);
    EXPECT_TRUE(outcomes[0].loaded || outcomes[1].loaded)
        << outcomes[0].message << " / " << outcomes[1].message << "\n" << s.text;
  }
  fuzz::Mutator mutator(kYamlSeed, fuzz::YamlDictionary());
  long loaded = 0, refused = 0;
  for (int i = 0; i < kYamlMutations; ++i) {
    const Seed& s = corpus[static_cast<size_t>(i) % corpus.size()];
    const std::string input = mutator.Mutate(s.text, texts);
    std::vector<fuzz::FeedOutcome> outcomes;
    try {
      outcomes = fuzz::FeedYamlReaders(input, s.dir);
    } catch (...) {
      FAIL() << "mutation " << i << ": an exception that is not a std::exception escaped:\n" << input;
    }
    for (const fuzz::FeedOutcome& o : outcomes) {
      if (o.loaded) {
        ++loaded;
      } else {
        ++refused;
        EXPECT_FALSE(o.message.empty()) << "mutation " << i << " refused without a message:\n" << input;
      }
    }
  }
  // Both outcomes occur: mutations neither all harmless nor all fatal to the parse.
  EXPECT_GT(loaded, kYamlMutations / 20);
  EXPECT_GT(refused, kYamlMutations / 20);
}

TEST(ReaderMutation, DtmReaderLoadsOrRefusesWithAMessage) {
  const fs::path dir = fs::path(ROVERHM_BINARY_DIR) / "fuzz_test_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  using namespace testing_pds3;  // NOLINT
  Pds3Image projected = LinearPds3();
  projected.lines = projected.samples = 4;
  projected.bits.resize(16);
  Pds3Image plain = projected;
  plain.map_projection = false;
  const std::vector<std::string> corpus = {Pds3Bytes(projected), Pds3Bytes(plain)};
  const std::string scratch = (dir / "mutated.IMG").string();
  for (const std::string& c : corpus) {
    const fuzz::FeedOutcome o = fuzz::FeedDtmReader(c, scratch);
    EXPECT_TRUE(o.loaded) << o.message;
  }
  fuzz::Mutator mutator(kDtmSeed, fuzz::Pds3Dictionary());
  long loaded = 0, refused = 0;
  for (int i = 0; i < kDtmMutations; ++i) {
    const std::string input = mutator.Mutate(corpus[static_cast<size_t>(i) % corpus.size()], corpus);
    fuzz::FeedOutcome o;
    try {
      o = fuzz::FeedDtmReader(input, scratch);
    } catch (...) {
      FAIL() << "mutation " << i << ": an exception that is not a std::exception escaped";
    }
    if (o.loaded) {
      ++loaded;
    } else {
      ++refused;
      EXPECT_FALSE(o.message.empty()) << "mutation " << i << " refused without a message";
    }
  }
  EXPECT_GT(loaded, kDtmMutations / 20);
  EXPECT_GT(refused, kDtmMutations / 20);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace roverhm
