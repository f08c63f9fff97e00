#include "gdrag/io/config_override.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"
#include "gdrag/io/config.hpp"

using gdrag::UserError;
using gdrag::io::apply_override;
using gdrag::io::ConfigDocument;
using gdrag::io::parse_override;
using ::testing::HasSubstr;

namespace {

constexpr const char* kBase = R"(
[projectile]
v0 = 1.0
diameter = 0.032

[gravity]
vector = [0, 0, -9.81]

[[materials]]
name = "grain"
preset = "epp-p9230"

[[materials]]
name = "wall"
)";

std::string error_of(const std::string& assignment, const std::string& config = kBase) {
  try {
    toml::table table = toml::parse(config);
    apply_override(table, parse_override(assignment), "base.toml");
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ConfigOverride, ReplacesAddsAndIndexes) {
  const auto doc = ConfigDocument::parse(
      kBase, "base.toml",
      {parse_override("projectile.v0=1.5"), parse_override(" impact.gravity = 0 "),
       parse_override("materials[0].preset=\"epp-p9270\""),
       parse_override("gravity.vector[2]=-1.62"), parse_override("\"odd key\".x=[1, 2]")});
  const auto& root = doc.root();
  EXPECT_EQ(root.table("projectile").number("v0"), 1.5);
  EXPECT_EQ(root.table("projectile").number("diameter"), 0.032);  // neighbors untouched
  EXPECT_EQ(root.table("impact").number("gravity"), 0.0);         // created with its table
  EXPECT_EQ(root.tables("materials")[0]->string("preset"), "epp-p9270");
  EXPECT_EQ(root.tables("materials")[1]->string("name"), "wall");
  EXPECT_EQ(root.table("gravity").vec3("vector"), gdrag::Vec3(0, 0, -1.62));
  EXPECT_EQ(root.table("odd key").numbers("x"), (std::vector<double>{1, 2}));
}

TEST(ConfigOverride, ChangesTheConfigTextSoThatHashesDiffer) {
  const auto plain = ConfigDocument::parse(kBase, "base.toml");
  const auto changed =
      ConfigDocument::parse(kBase, "base.toml", {parse_override("projectile.v0=2")});
  EXPECT_NE(plain.text(), changed.text());
  EXPECT_THAT(changed.text(), HasSubstr("# --set projectile.v0=2"));
}

TEST(ConfigOverride, UnknownKeysStillFailInTheReader) {
  const auto doc = ConfigDocument::parse(kBase, "base.toml", {parse_override("projectile.vo=2")});
  const auto& projectile = doc.root().table("projectile");
  (void)projectile.number("v0");
  (void)projectile.number("diameter");
  (void)doc.root().table("gravity").vec3("vector");
  for (const auto* m : doc.root().tables("materials")) {
    (void)m->string("name");
    (void)m->optional_string("preset");
  }
  try {
    doc.root().reject_unknown_keys();
    FAIL() << "a misspelt override key must be reported";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("projectile.vo"));
  }
}

TEST(ConfigOverride, BadAssignmentsAreNamed) {
  EXPECT_THAT(error_of("projectile.v0"), HasSubstr("expected KEY=VALUE"));
  EXPECT_THAT(error_of("=1"), HasSubstr("it is empty"));
  EXPECT_THAT(error_of("projectile..v0=1"), HasSubstr("not a config key"));
  EXPECT_THAT(error_of("projectile.v0 x=1"), HasSubstr("not a config key"));
  EXPECT_THAT(error_of("materials[a].preset=1"), HasSubstr("[N]"));
  EXPECT_THAT(error_of("\"open.x=1"), HasSubstr("quote is not closed"));
  // Values must be TOML: a bare word is not a string.
  EXPECT_THAT(error_of("materials[0].preset=epp-p9270"), HasSubstr("strings in quotes"));
  EXPECT_THAT(error_of("projectile.v0="), HasSubstr("not one TOML value"));
  EXPECT_THAT(error_of("projectile.v0=1\nx = 2"), HasSubstr("more than a value"));
}

TEST(ConfigOverride, BadPathsAreNamedWithTheConfig) {
  EXPECT_THAT(error_of("projectile.v0.x=1"), HasSubstr("'projectile.v0' is a number, not a table"));
  EXPECT_THAT(error_of("projectile=1"), HasSubstr("'projectile' is a table and cannot become"));
  EXPECT_THAT(error_of("materials=1"), HasSubstr("an array of tables"));
  EXPECT_THAT(error_of("materials[5].preset=\"x\""), HasSubstr("has 2 elements, so [5]"));
  EXPECT_THAT(error_of("projectile[0]=1"), HasSubstr("'projectile' is a table, not an array"));
  EXPECT_THAT(error_of("beds[0].x=1"), HasSubstr("'beds' does not exist"));
  EXPECT_THAT(error_of("materials[0]=1"), HasSubstr("base.toml"));
}
