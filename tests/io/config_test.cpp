#include "gdrag/io/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"

using gdrag::UserError;
using gdrag::io::ConfigDocument;
using ::testing::HasSubstr;

TEST(Config, ReadsValuesAndRejectsUnknownKeysWithPath) {
  const auto doc = ConfigDocument::parse("[simulation]\ndt = 1e-6\ndtt = 2\n", "c.toml");
  const auto& sim = doc.root().table("simulation");
  EXPECT_DOUBLE_EQ(sim.number("dt"), 1e-6);
  try {
    doc.root().reject_unknown_keys();
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("simulation.dtt"));
    EXPECT_THAT(e.what(), HasSubstr("c.toml"));
  }
}

TEST(Config, MissingAndMistypedValuesAreNamed) {
  const auto doc = ConfigDocument::parse("[[particles]]\nradius = \"big\"\n", "c.toml");
  const auto particles = doc.root().tables("particles");
  ASSERT_EQ(particles.size(), 1u);
  try {
    (void)particles[0]->number("radius");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("particles[0].radius"));
  }
  EXPECT_THROW((void)particles[0]->vec3("position"), UserError);
}

TEST(Config, SyntaxErrorGivesLine) {
  try {
    (void)ConfigDocument::parse("a = \n", "c.toml");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.toml:1"));
  }
}
