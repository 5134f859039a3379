// docs/study_files.md documents the study-file formats key by key. The parsers read their keys
// imperatively (YamlMap::Read/Has/Raw/Child, unknown keys rejected), with no key table to
// generate the document from, so the document is written by hand and held to the parsers here:
//   1. every key and value word the parser spells (each single-word string literal
//      "[a-z][a-z0-9_]*" of its source files) appears in a code span or block of the parser's
//      section — a key added to a parser without documenting it fails;
//   2. each section's complete ```yaml example is accepted by the real parser (with its `base`
//      resolved from docs/), and every key in the first column of the section's "| key |" tables
//      appears in that example as "key:" — a documented key the parser does not accept fails.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "studies/detectability/detectability_spec.h"
#include "studies/montecarlo/study_spec.h"
#include "tests/read_text.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = ROVERHM_SOURCE_DIR;

// The text of the "## heading" section of docs/study_files.md, up to the next "## ".
std::string Section(const std::string& heading) {
  const std::string doc = ReadText(kSource / "docs/study_files.md");
  const size_t at = doc.find("\n## " + heading + "\n");
  if (at == std::string::npos) return "";
  const size_t end = doc.find("\n## ", at + 1);
  return doc.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

// Identifier words inside code spans (`...`) and fenced blocks of markdown text.
std::set<std::string> CodeWords(const std::string& md) {
  std::string code;
  bool fenced = false;
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (fenced) {
      code += line + "\n";
      continue;
    }
    for (size_t open = line.find('`'); open != std::string::npos;) {
      const size_t close = line.find('`', open + 1);
      if (close == std::string::npos) break;
      code += line.substr(open + 1, close - open - 1) + "\n";
      open = line.find('`', close + 1);
    }
  }
  std::set<std::string> words;
  const std::regex word("[A-Za-z0-9_]+");
  for (auto it = std::sregex_iterator(code.begin(), code.end(), word); it != std::sregex_iterator(); ++it)
    words.insert(it->str());
  return words;
}

// Single-word string literals of the parser sources.
std::set<std::string> ParserWords(const std::vector<std::string>& files) {
  std::set<std::string> words;
  const std::regex literal("\"([a-z][a-z0-9_]*)\"");
  for (const std::string& f : files) {
    const std::string text = ReadText(kSource / f);
    EXPECT_FALSE(text.empty()) << f;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), literal); it != std::sregex_iterator(); ++it)
      words.insert((*it)[1].str());
  }
  return words;
}

std::string YamlExample(const std::string& section) {
  const size_t open = section.find("\n```yaml\n");
  if (open == std::string::npos) return "";
  const size_t begin = open + 9;
  return section.substr(begin, section.find("\n```\n", begin) + 1 - begin);
}

// The keys of the first column of every table whose header starts "| key |".
std::vector<std::string> TableKeys(const std::string& section) {
  std::vector<std::string> keys;
  bool in_key_table = false;
  std::istringstream in(section);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| key |", 0) == 0) {
      in_key_table = true;
      continue;
    }
    if (line.rfind("|", 0) != 0) {
      in_key_table = false;
      continue;
    }
    if (!in_key_table || line.rfind("|---", 0) == 0) continue;
    const std::string cell = line.substr(1, line.find('|', 1) - 1);
    const std::regex span("`([a-z_0-9]+)`");
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), span); it != std::sregex_iterator(); ++it)
      keys.push_back((*it)[1].str());
  }
  return keys;
}

struct Format {
  std::string heading;
  std::vector<std::string> parser_files;
};

const std::vector<Format>& Formats() {
  static const std::vector<Format> formats = {
      {"Monte Carlo study files", {"studies/montecarlo/study_spec.cc", "studies/montecarlo/study_targets.cc"}},
      {"Detectability study files", {"studies/detectability/detectability_spec.cc"}}};
  return formats;
}

TEST(StudyFilesDoc, EveryWordTheParsersSpellIsDocumentedInTheirSection) {
  for (const Format& f : Formats()) {
    const std::string section = Section(f.heading);
    ASSERT_FALSE(section.empty()) << "docs/study_files.md has no section \"## " << f.heading << "\"";
    const std::set<std::string> documented = CodeWords(section);
    const std::set<std::string> spelled = ParserWords(f.parser_files);
    EXPECT_GT(spelled.size(), 10u) << "the scan must find the parser's keys";
    for (const std::string& w : spelled)
      EXPECT_TRUE(documented.count(w)) << "`" << w << "` (spelled by the parser of \"" << f.heading
                                       << "\") is not in a code span of that section of docs/study_files.md";
  }
}

TEST(StudyFilesDoc, CompleteExamplesParseAndHoldEveryTableKey) {
  const std::string docs_dir = (kSource / "docs").string();
  for (const Format& f : Formats()) {
    const std::string section = Section(f.heading);
    const std::string yaml = YamlExample(section);
    ASSERT_FALSE(yaml.empty()) << f.heading << ": no ```yaml example";
    const std::vector<std::string> keys = TableKeys(section);
    EXPECT_GT(keys.size(), 10u) << f.heading << ": the key tables must be found";
    for (const std::string& k : keys)
      EXPECT_TRUE(std::regex_search(yaml, std::regex("(^|[\\s{,])" + k + ":")))
          << f.heading << ": table key `" << k << "` is missing from the complete example";
    if (f.heading == "Monte Carlo study files") {
      const StudySpec spec = ParseStudySpec(yaml, "docs/study_files.md", docs_dir);
      EXPECT_EQ(spec.groups.size(), 3u);
      EXPECT_EQ(spec.targets.size(), 5u);
      EXPECT_FALSE(spec.base_path.empty());
    } else {
      const DetectabilitySpec spec = ParseDetectabilitySpec(yaml, "docs/study_files.md", docs_dir);
      EXPECT_EQ(spec.faults.size(), 5u);
      EXPECT_EQ(spec.settings.size(), 8u);  // 2 onsets x 2 missions x 2 roughness values
    }
  }
}

TEST(StudyFilesDoc, TheScannersFindWhatTheyLookFor) {
  EXPECT_EQ(CodeWords("a `b.c` d\n```yaml\ne: 1\n```\n"), (std::set<std::string>{"b", "c", "e", "1"}));
  EXPECT_EQ(TableKeys("| key | x |\n|---|---|\n| `a`, `b_c` | y |\n\n| DIST | z |\n| `q` | w |\n"),
            (std::vector<std::string>{"a", "b_c"}));
}

}  // namespace
}  // namespace roverhm
