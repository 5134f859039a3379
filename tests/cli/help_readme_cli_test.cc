// The README and the executable agree:
//  * every option of `roverhm SUB --help` appears in the README's option bullet for SUB
//    ("* `SUB ...`:" in "## The command line"), and every `--flag` the README attributes to SUB
//    — in that bullet, in SUB's row of the command table, or on a `build/roverhm SUB ...` line
//    of a ```sh block anywhere in the README — exists in `roverhm SUB --help`;
//  * the examples of "## Using roverhm from another CMake project" are, byte for byte, the
//    consumer project that tests/consumer/check.sh compiles and runs (run_results.cc, main.cc
//    and CMakeLists.txt).
// A failure lists every missing flag with the subcommand and the README place.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/roverhm_path.h"

namespace roverhm {
namespace {

using cli_test::kRoverhm;
const std::string kReadme = std::string(ROVERHM_SOURCE_DIR) + "/README.md";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  const int status = ::pclose(pipe);
  EXPECT_EQ(status, 0) << command << " failed";
  return out;
}

std::vector<std::string> TextLines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  return lines;
}

// Subcommand names listed under "Subcommands:" of `roverhm --help`.
std::vector<std::string> Subcommands() {
  std::vector<std::string> names;
  bool in_list = false;
  static const std::regex kEntry(R"(^  ([a-z][a-z0-9-]*)\s)");
  for (const std::string& line : TextLines(Capture(kRoverhm + " --help"))) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    std::smatch m;
    if (in_list && std::regex_search(line, m, kEntry)) names.push_back(m[1]);
  }
  return names;
}

// The long options of `roverhm sub --help` (without --help): the first column of lines that
// start with an option ("  -h,--help", "  --out TEXT=...").
std::set<std::string> HelpFlags(const std::string& sub) {
  std::set<std::string> flags;
  static const std::regex kOption(R"(^\s+(-[^\s]+))");
  static const std::regex kLong(R"(--[a-z][a-z0-9-]*)");
  for (const std::string& line : TextLines(Capture(kRoverhm + " " + sub + " --help"))) {
    std::smatch m;
    if (!std::regex_search(line, m, kOption)) continue;
    const std::string column = m[1];
    for (auto it = std::sregex_iterator(column.begin(), column.end(), kLong); it != std::sregex_iterator(); ++it)
      if (it->str() != "--help") flags.insert(it->str());
  }
  return flags;
}

// `--flags` in a piece of README text (not preceded by a word character or a dash).
std::set<std::string> TextFlags(const std::string& text) {
  std::set<std::string> flags;
  static const std::regex kFlag(R"((^|[^A-Za-z0-9_-])(--[a-z][a-z0-9-]*))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kFlag); it != std::sregex_iterator(); ++it)
    flags.insert((*it)[2]);
  return flags;
}

struct Attribution {
  std::string sub, where;
  std::set<std::string> flags;
};

// Everything the README attributes to subcommands (see the top comment); `bullets` receives
// the option-bullet text of each subcommand.
std::vector<Attribution> ReadmeAttributions(const std::vector<std::string>& lines,
                                            const std::set<std::string>& known,
                                            std::map<std::string, std::string>& bullets,
                                            std::vector<std::string>& problems) {
  std::vector<Attribution> out;
  bool in_section = false, in_sh = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const std::string at = "README.md:" + std::to_string(i + 1);
    if (line.rfind("## ", 0) == 0) in_section = line == "## The command line";
    if (line.rfind("```", 0) == 0) {
      in_sh = !in_sh && line == "```sh";
      continue;
    }
    if (in_sh) {
      static const std::regex kCall(R"(build/roverhm ([a-z][a-z0-9-]*))");
      std::smatch m;
      if (!std::regex_search(line, m, kCall) || !known.count(m[1])) continue;
      std::string text;
      for (size_t j = i; j < lines.size(); ++j) {
        std::string l = lines[j];
        const size_t comment = l.find(" #");
        if (comment != std::string::npos) l.resize(comment);
        text += l + "\n";
        if (l.empty() || l.back() != '\\') break;
      }
      out.push_back({m[1], at + " (command line)", TextFlags(text)});
      continue;
    }
    if (!in_section) continue;
    if (line.rfind("| `", 0) == 0) {  // command table: the first cell names the subcommand
      const std::string cell = line.substr(3, line.find(" | ") - 3);
      const std::string sub = cell.substr(0, cell.find_first_of(" `"));
      if (known.count(sub)) out.push_back({sub, at + " (command table)", TextFlags(cell)});
      continue;
    }
    if (line.rfind("* `", 0) == 0) {  // option bullet: "* `a ...`, `b ...`: flags"
      std::string text = line;
      for (size_t j = i + 1; j < lines.size() && lines[j].rfind("  ", 0) == 0; ++j) text += "\n" + lines[j];
      std::vector<std::string> subs;
      size_t pos = 2;
      while (pos < text.size() && text[pos] == '`') {
        const size_t end = text.find('`', pos + 1);
        if (end == std::string::npos) break;
        const std::string token = text.substr(pos + 1, end - pos - 1);
        subs.push_back(token.substr(0, token.find(' ')));
        pos = end + 1;
        if (text.compare(pos, 2, ", ") != 0) break;
        pos += 2;
      }
      for (const std::string& sub : subs) {
        if (!known.count(sub)) {
          problems.push_back(at + ": option bullet names `" + sub + "`, which is not a subcommand");
          continue;
        }
        bullets[sub] += text;
        out.push_back({sub, at + " (option bullet)", TextFlags(text)});
      }
    }
  }
  return out;
}

TEST(HelpReadme, EveryHelpOptionIsInTheReadmeAndEveryReadmeFlagInTheHelp) {
  const std::vector<std::string> subs = Subcommands();
  ASSERT_GE(subs.size(), 9u) << "`roverhm --help` lists too few subcommands";
  const std::set<std::string> known(subs.begin(), subs.end());
  std::map<std::string, std::set<std::string>> help;
  for (const std::string& sub : subs) help[sub] = HelpFlags(sub);
  std::map<std::string, std::string> bullets;
  std::vector<std::string> problems;
  const auto attributions = ReadmeAttributions(TextLines(ReadFile(kReadme)), known, bullets, problems);
  for (const std::string& sub : subs) {
    if (!bullets.count(sub)) {
      problems.push_back("README.md \"## The command line\" has no option bullet \"* `" + sub +
                         " ...`:\" listing the options of `roverhm " + sub + "`");
      continue;
    }
    const std::set<std::string> listed = TextFlags(bullets[sub]);
    for (const std::string& flag : help[sub])
      if (!listed.count(flag))
        problems.push_back("`roverhm " + sub + " --help` has " + flag +
                           ", missing from the README option bullet of `" + sub + "`");
  }
  for (const Attribution& a : attributions)
    for (const std::string& flag : a.flags)
      if (!help[a.sub].count(flag))
        problems.push_back(a.where + " attributes " + flag + " to `" + a.sub + "`, but `roverhm " +
                           a.sub + " --help` has no " + flag);
  std::string report;
  for (const std::string& p : problems) report += "\n  " + p;
  EXPECT_TRUE(problems.empty()) << problems.size() << " disagreement(s) between README.md and --help:"
                                << report;
}

// The first fenced block of `language` in the README section `heading` ("## ..." or "### ..."),
// which ends at the next heading of the same or a higher level.
std::string ReadmeBlock(const std::string& heading, const std::string& language) {
  const std::string readme = ReadFile(kReadme);
  const size_t section = readme.find("\n" + heading + "\n");
  if (section == std::string::npos) return "<no section " + heading + ">";
  const std::string level = heading.substr(0, heading.find(' '));  // "##" or "###"
  size_t next = readme.find("\n## ", section + 1);
  if (level == "###") next = std::min(next, readme.find("\n### ", section + 1));
  const std::string fence = "\n```" + language + "\n";
  const size_t open = readme.find(fence, section);
  if (open == std::string::npos || open > next) return "<no ```" + language + " block>";
  const size_t begin = open + fence.size();
  const size_t close = readme.find("\n```\n", begin - 1);
  if (close == std::string::npos) return "<unterminated ```" + language + " block>";
  return readme.substr(begin, close + 1 - begin);
}

TEST(ConsumerReadme, ExampleBlocksAreTheCompiledConsumerFiles) {
  const std::string dir = std::string(ROVERHM_SOURCE_DIR) + "/tests/consumer/";
  const struct {
    std::string heading, language, file;
  } blocks[] = {{"### Every result of a run", "cpp", "run_results.cc"},
                {"### The smallest program", "cpp", "main.cc"},
                {"### The smallest program", "cmake", "CMakeLists.txt"}};
  for (const auto& b : blocks)
    EXPECT_EQ(ReadmeBlock(b.heading, b.language), ReadFile(dir + b.file))
        << "the ```" << b.language << " block of README \"" << b.heading << "\" must be tests/consumer/"
        << b.file << " verbatim";
}

}  // namespace
}  // namespace roverhm
