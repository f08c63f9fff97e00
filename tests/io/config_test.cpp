#include "gdrag/io/config.hpp"

#include <functional>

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

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, InfinityAndNanAreRefusedWhereverANumberIsRead) {
  const auto doc = ConfigDocument::parse(
      "[[particles]]\nradius = inf\nvelocity = [0, 0, -inf]\nmass = nan\n", "c.toml");
  const auto& p = *doc.root().tables("particles")[0];
  EXPECT_THAT(error_of([&] { (void)p.number("radius"); }),
              HasSubstr("'particles[0].radius': expected a finite number, found inf"));
  EXPECT_THAT(error_of([&] { (void)p.vec3("velocity"); }),
              HasSubstr("'particles[0].velocity[2]': expected a finite number, found -inf"));
  EXPECT_THAT(error_of([&] { (void)p.optional_number("mass"); }),
              HasSubstr("'particles[0].mass': expected a finite number, found nan"));
}

TEST(Config, SyntaxErrorGivesLine) {
  try {
    (void)ConfigDocument::parse("a = \n", "c.toml");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.toml:1"));
  }
}
