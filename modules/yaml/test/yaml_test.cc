// The YAML reader on its own: what it refuses, and where it places each mistake.
#include "rtlplan/yaml/yaml.h"

#include <gtest/gtest.h>

#include <string>

namespace rtlplan::yaml {
namespace {

std::string Rendered(YamlReader& y) { return Render(y.diagnostics(), y.text()); }

TEST(YamlReader, RefusesAKeyGivenTwiceAndASecondDocumentWithTheirPlace) {
  {
    YamlReader y("a: 1\nb: 2\na: 3\n", "twice.yaml");
    EXPECT_FALSE(y.Load());
    EXPECT_NE(Rendered(y).find("twice.yaml:3:1: error:"), std::string::npos) << Rendered(y);
  }
  {
    YamlReader y("a: 1\n---\nb: 2\n", "two.yaml");
    EXPECT_FALSE(y.Load());
    EXPECT_NE(Rendered(y).find("two.yaml:"), std::string::npos) << Rendered(y);
  }
}

TEST(YamlReader, TypedReadsCheckWhatTheyReadAtTheValuesPlace) {
  YamlReader y("n: 1e400\ni: 2.5\nv: [1, 2]\nok: 0.25\n", "typed.yaml");
  const auto doc = y.Load();
  ASSERT_TRUE(doc);
  EXPECT_FALSE(y.Number((*doc)["n"], "n", -1e9, 1e9));
  EXPECT_FALSE(y.Integer((*doc)["i"], "i", 0, 10));
  EXPECT_FALSE(y.Numbers((*doc)["v"], "v", 3, -1, 1));
  const auto ok = y.Number((*doc)["ok"], "ok", 0, 1);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 0.25);
  const std::string r = Rendered(y);
  EXPECT_NE(r.find("typed.yaml:1:4: error:"), std::string::npos) << r;
  EXPECT_NE(r.find("typed.yaml:2:4: error:"), std::string::npos) << r;
  EXPECT_NE(r.find("typed.yaml:3:4: error:"), std::string::npos) << r;
}

TEST(YamlReader, AnOverrideReadsAsIfTheFileSaidItAndItsMistakesArePlacedInIt) {
  std::vector<Diagnostic> d;
  const auto o = ParseOverride("scene:table.height=abc", d);
  ASSERT_TRUE(o) << Render(d, "");
  EXPECT_EQ(o->file, YamlOverride::File::kScene);
  ASSERT_EQ(o->path.size(), 2u);
  YamlReader y("table: {height: 0.7}\n", "scene.yaml");
  y.SetOverrides({*o}, YamlOverride::File::kScene);
  const auto doc = y.Load();
  ASSERT_TRUE(doc);
  EXPECT_FALSE(y.Number((*doc)["table"]["height"], "height", 0, 2));
  // Placed in the override as the command line shows it ("--set " and its text).
  EXPECT_NE(Rendered(y).find("--set scene:table.height=abc:1:26: error:"), std::string::npos)
      << Rendered(y);
  EXPECT_FALSE(ParseOverride("no-equals-sign", d));
}

}  // namespace
}  // namespace rtlplan::yaml
