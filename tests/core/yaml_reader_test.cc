// Strict YAML reading: errors carry file:line:col and the dotted key; unknown keys are
// rejected with the valid list.
#include "core/config/yaml_reader.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/config/number_text.h"
#include "tests/config_error_of.h"

namespace roverhm {
namespace {

TEST(YamlMap, ReadsValuesAndChecksRanges) {
  YamlMap m = YamlMap::LoadString("a: 1.5\nsub:\n  n: 3\n  name: x\n", "cfg.yaml");
  double a = 0;
  m.Read("a", a, 0, 10);
  EXPECT_EQ(a, 1.5);
  YamlMap sub = m.Child("sub");
  int n = 0;
  std::string name;
  sub.Read("n", n, 1, 5);
  sub.Read("name", name, {"x", "y"});
  EXPECT_EQ(n, 3);
  EXPECT_EQ(name, "x");
  sub.Finish();
  m.Finish();
  const std::string e = ConfigErrorOf([&] {
    YamlMap q = YamlMap::LoadString("a: 1.5\nsub:\n  n: 9\n", "cfg.yaml");
    int v = 0;
    q.Child("sub").Read("n", v, 1, 5);
  });
  EXPECT_NE(e.find("cfg.yaml:3:6"), std::string::npos) << e;
  EXPECT_NE(e.find("sub.n"), std::string::npos) << e;
  EXPECT_NE(e.find("1 .. 5"), std::string::npos) << e;
}

TEST(YamlMap, UnknownKeyListsValidOnes) {
  const std::string e = ConfigErrorOf([] {
    YamlMap m = YamlMap::LoadString("alpha: 1\nbetta: 2\n", "s.yaml");
    double a = 0, b = 0;
    m.Read("alpha", a);
    m.Read("beta", b);
    m.Finish();
  });
  EXPECT_NE(e.find("s.yaml:2:1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'betta'"), std::string::npos) << e;
  EXPECT_NE(e.find("alpha, beta"), std::string::npos) << e;
}

TEST(YamlMap, SyntaxErrorHasLineAndColumn) {
  const std::string e = ConfigErrorOf([] { YamlMap::LoadString("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
}

TEST(YamlMap, TypeErrorsNameTheKey) {
  const std::string e = ConfigErrorOf([] {
    YamlMap m = YamlMap::LoadString("rtol: fast\n", "c.yaml");
    double r = 0;
    m.Read("rtol", r, 0, 1, true);
  });
  EXPECT_NE(e.find("c.yaml:1:7: rtol: expected a number, got 'fast'"), std::string::npos) << e;
}

TEST(ParseUint64, AcceptsExactlyTheDecimalIntegersOfTheType) {
  EXPECT_EQ(ParseUint64("0"), 0u);
  EXPECT_EQ(ParseUint64("18446744073709551615"), std::numeric_limits<uint64_t>::max());
  for (const char* bad : {"", "-1", "+1", "18446744073709551616", "1.0", "1e3", " 1", "0x10", "1 "})
    EXPECT_FALSE(ParseUint64(bad).has_value()) << "'" << bad << "'";
}

TEST(YamlMap, Uint64ReaderAndKeyLocations) {
  YamlMap m = YamlMap::LoadString("seed: 18446744073709551615\nbad: -4\nlist:\n  - {x: 1}\n  - {x: 2, y: 3}\n", "u.yaml");
  uint64_t v = 0;
  m.Read("seed", v);
  EXPECT_EQ(v, std::numeric_limits<uint64_t>::max());
  EXPECT_EQ(ConfigErrorOf([&] { m.Read("bad", v); }),
            "u.yaml:2:6: bad: expected an integer in 0 .. 18446744073709551615, got '-4'");
  EXPECT_EQ(m.WhereKey("list[1].y"), "u.yaml:5:15");
  EXPECT_EQ(m.WhereKey("list[1].z"), "u.yaml:5:5");  // deepest present prefix
  EXPECT_EQ(m.WhereKey("nothing"), "u.yaml:1:1");
}

TEST(YamlMap, DuplicateKeysAndSecondDocumentsAreErrors) {
  // yaml-cpp keeps both pairs and reads the first: the second value would be dropped.
  EXPECT_EQ(ConfigErrorOf([] { YamlMap::LoadString("a: 1\nsub:\n  n: 2\n  n: 3\n", "d.yaml"); }),
            "d.yaml:4:3: sub.n: duplicate key (first at line 3); a key may appear once in a mapping");
  EXPECT_EQ(ConfigErrorOf([] { YamlMap::LoadString("sub: {n: 1}\nx: 2\nsub: {m: 1}\n", "s.yaml"); }),
            "s.yaml:3:1: sub: duplicate key (first at line 1); a key may appear once in a mapping");
  EXPECT_NE(ConfigErrorOf([] { YamlMap::LoadString("l:\n  - {x: 1, x: 2}\n", "l.yaml"); }).find("l[0].x: duplicate key"),
            std::string::npos);
  EXPECT_NE(ConfigErrorOf([] { YamlMap::LoadString("# c\na: 1\n---\nb: 2\n", "t.yaml"); }).find("t.yaml:3:1: a second YAML document"),
            std::string::npos);
  EXPECT_NE(ConfigErrorOf([] { YamlMap::LoadString("---\na: 1\n---\nb: 2\n", "e.yaml"); }).find("e.yaml:3:1: a second YAML document"),
            std::string::npos);
  // One explicit document, and equal values under different parents, are fine.
  EXPECT_EQ(ConfigErrorOf([] { YamlMap::LoadString("---\na: {n: 1}\nb: {n: 1}\n", "ok.yaml"); }), "");
  // ConfigError is an input error (exit code 1, studies/io/exit_codes.h).
  EXPECT_THROW(YamlMap::LoadString("a: 1\na: 2\n", "x.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace roverhm
