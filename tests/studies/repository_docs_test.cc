// The repository stands alone. Two checks over every file of the source tree (build trees,
// i.e. directories holding a CMakeCache.txt, and version-control data excluded):
//   1. no file outside docs/ cites the out-of-tree notes that docs/model.md and docs/numerics.md
//      replaced (the upper-case MODEL and NUMERICS notes, or the shared directory beside the
//      checkout);
//   2. every section citation "<doc>.md §N" (also "§N, §M") of docs/model.md or docs/numerics.md,
//      anywhere in the tree, names a numbered heading ("## N." or "### N.M") of that document.
// The strings searched for are assembled at run time, so this file does not match itself.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/read_text.h"

namespace roverhm {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = ROVERHM_SOURCE_DIR;
const std::string kSection = "\xC2\xA7";  // "§" in UTF-8

// The documents whose sections may be cited, and the out-of-tree citations that are forbidden.
const std::vector<std::string>& CitableDocuments() {
  static const std::vector<std::string> docs = {std::string("model") + ".md",
                                                std::string("numerics") + ".md"};
  return docs;
}
const std::vector<std::string>& ForbiddenCitations() {
  static const std::vector<std::string> forbidden = {
      std::string("MODEL") + ".md", std::string("NUMERICS") + ".md",
      std::string("..") + "/shared", std::string("/work") + "/shared"};
  return forbidden;
}

int LineOf(const std::string& text, size_t pos) {
  int line = 1;
  for (size_t i = 0; i < pos && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

// Every regular file below the source directory, relative to it.
std::vector<fs::path> TreeFiles() {
  std::vector<fs::path> files;
  const fs::recursive_directory_iterator end;
  for (fs::recursive_directory_iterator it(kSourceDir); it != end; ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory()) {
      if (name == ".git" || fs::exists(it->path() / "CMakeCache.txt"))
        it.disable_recursion_pending();
      continue;
    }
    if (name == ".git" || !it->is_regular_file()) continue;
    files.push_back(fs::relative(it->path(), kSourceDir));
  }
  return files;
}

bool UnderDocs(const fs::path& relative) { return *relative.begin() == "docs"; }

// "line: citation" for every forbidden citation in text.
std::vector<std::string> FindForbiddenCitations(const std::string& text) {
  std::vector<std::string> hits;
  for (const std::string& f : ForbiddenCitations())
    for (size_t pos = text.find(f); pos != std::string::npos; pos = text.find(f, pos + 1))
      hits.push_back(std::to_string(LineOf(text, pos)) + ": " + f);
  return hits;
}

struct SectionCitation {
  std::string document;  // "model.md" or "numerics.md"
  std::string section;   // "5", "6.3"
  int line = 0;
};

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Parses "§N[.M...]" at pos; returns the number and advances pos, or "" if there is none.
std::string ParseSection(const std::string& text, size_t& pos) {
  if (text.compare(pos, kSection.size(), kSection) != 0) return "";
  size_t i = pos + kSection.size();
  if (i >= text.size() || !IsDigit(text[i])) return "";
  std::string number;
  while (i < text.size()) {
    if (IsDigit(text[i])) {
      number += text[i++];
    } else if (text[i] == '.' && i + 1 < text.size() && IsDigit(text[i + 1])) {
      number += text[i++];
    } else {
      break;
    }
  }
  pos = i;
  return number;
}

// Every "<doc>.md §N" and the "§M" of a following ", §M" list, for the citable documents. The
// name must not continue a longer word ("mymodel.md" is not "model.md").
std::vector<SectionCitation> FindSectionCitations(const std::string& text) {
  std::vector<SectionCitation> out;
  for (const std::string& doc : CitableDocuments()) {
    for (size_t at = text.find(doc); at != std::string::npos; at = text.find(doc, at + 1)) {
      if (at > 0) {
        const char before = text[at - 1];
        if (std::isalnum(static_cast<unsigned char>(before)) || before == '_') continue;
      }
      size_t pos = at + doc.size();
      while (pos < text.size() && text[pos] == ' ') ++pos;
      for (std::string s = ParseSection(text, pos); !s.empty(); s = ParseSection(text, pos)) {
        out.push_back({doc, s, LineOf(text, at)});
        if (pos >= text.size() || text[pos] != ',') break;
        ++pos;
        while (pos < text.size() && text[pos] == ' ') ++pos;
      }
    }
  }
  return out;
}

// Numbers of the numbered markdown headings: "## 5. Title" → "5", "### 6.3 Title" → "6.3".
std::set<std::string> NumberedHeadings(const std::string& markdown) {
  std::set<std::string> headings;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) {
    size_t i = 0;
    while (i < line.size() && line[i] == '#') ++i;
    if (i == 0 || i >= line.size() || line[i] != ' ') continue;
    ++i;
    std::string number;
    while (i < line.size() && (IsDigit(line[i]) || (line[i] == '.' && i + 1 < line.size() &&
                                                    IsDigit(line[i + 1]))))
      number += line[i++];
    if (!number.empty()) headings.insert(number);
  }
  return headings;
}

TEST(RepositoryDocs, ScannersFindWhatTheyLookFor) {
  const std::string text = "a\n// see " + ForbiddenCitations()[0] + " and " +
                           ForbiddenCitations()[2] + "/x\n" + "docs/" + CitableDocuments()[0] +
                           " " + kSection + "6.3, " + kSection + "7. Also " +
                           CitableDocuments()[1] + " " + kSection + "2; not mine" +
                           CitableDocuments()[0] + " " + kSection + "9.";
  const std::vector<std::string> forbidden = FindForbiddenCitations(text);
  ASSERT_EQ(forbidden.size(), 2u);
  EXPECT_EQ(forbidden[0], "2: " + ForbiddenCitations()[0]);
  const std::vector<SectionCitation> cited = FindSectionCitations(text);
  ASSERT_EQ(cited.size(), 3u);
  EXPECT_EQ(cited[0].document, CitableDocuments()[0]);
  EXPECT_EQ(cited[0].section, "6.3");
  EXPECT_EQ(cited[0].line, 3);
  EXPECT_EQ(cited[1].section, "7");  // the sentence's full stop is not part of the number
  EXPECT_EQ(cited[2].document, CitableDocuments()[1]);
  EXPECT_EQ(cited[2].section, "2");

  const std::set<std::string> headings =
      NumberedHeadings("# Title\n## 1. One\n### 1.2 Sub\n#### 10.3. Deep\n##No\n## Plain\n");
  EXPECT_EQ(headings, (std::set<std::string>{"1", "1.2", "10.3"}));
}

TEST(RepositoryDocs, TheDocumentsExistAndTheReadmePointsToThem) {
  const std::string readme = ReadText(kSourceDir / "README.md");
  for (const std::string& doc : CitableDocuments()) {
    const fs::path p = kSourceDir / "docs" / doc;
    ASSERT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_FALSE(NumberedHeadings(ReadText(p)).empty()) << p << " has no numbered sections";
    EXPECT_NE(readme.find("docs/" + doc), std::string::npos)
        << "README.md does not mention docs/" << doc;
  }
}

TEST(RepositoryDocs, NoFileOutsideDocsCitesOutOfTreeNotes) {
  std::vector<std::string> hits;
  int scanned = 0;
  for (const fs::path& f : TreeFiles()) {
    if (UnderDocs(f)) continue;
    ++scanned;
    for (const std::string& h : FindForbiddenCitations(ReadText(kSourceDir / f)))
      hits.push_back(f.generic_string() + ":" + h);
  }
  EXPECT_GT(scanned, 100) << "the source tree was not found at " << kSourceDir;
  std::string list;
  for (const std::string& h : hits) list += "\n  " + h;
  EXPECT_TRUE(hits.empty()) << "cite docs/model.md or docs/numerics.md instead:" << list;
}

TEST(RepositoryDocs, EveryCitedSectionIsAHeadingOfItsDocument) {
  std::map<std::string, std::set<std::string>> headings;
  for (const std::string& doc : CitableDocuments())
    headings[doc] = NumberedHeadings(ReadText(kSourceDir / "docs" / doc));
  std::vector<std::string> missing;
  int citations = 0;
  for (const fs::path& f : TreeFiles()) {
    for (const SectionCitation& c : FindSectionCitations(ReadText(kSourceDir / f))) {
      ++citations;
      if (!headings[c.document].count(c.section))
        missing.push_back(f.generic_string() + ":" + std::to_string(c.line) + ": docs/" +
                          c.document + " " + kSection + c.section);
    }
  }
  EXPECT_GT(citations, 10) << "expected the code to cite docs/ sections";
  std::string list;
  for (const std::string& m : missing) list += "\n  " + m;
  EXPECT_TRUE(missing.empty()) << "cited sections that are not headings:" << list;
}

}  // namespace
}  // namespace roverhm
