#include "gdrag/scenario/checkpoint.hpp"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"

#include "gdrag/scenario/impact_run.hpp"
#include "scenario/impact_test_support.hpp"
#include "support/test_support.hpp"

namespace gdrag::scenario {
namespace {

using test::SmallImpact;
using ::testing::HasSubstr;

std::filesystem::path whole(const std::string& name) {
  return test::shared_bed().path(name);
}

TEST(CheckpointTest, ARunResumedFromEitherCheckpointContinuesBitIdentically) {
  test::TempDir here;
  const SmallImpact config = test::shared_bed_config();
  const ImpactRunResult relaxed = test::run_from(config, "relaxed.gdck", here / "relaxed");
  EXPECT_EQ(relaxed.stages.size(), 1u);  // the impact only
  EXPECT_EQ(test::read_text(here / "relaxed" / "trajectory.csv"),
            test::read_text(whole("trajectory.csv")));
  const ImpactRunResult prepared = test::run_from(config, "prepared.gdck", here / "prepared");
  EXPECT_EQ(prepared.stages.size(), 2u);  // relaxation and impact
  EXPECT_EQ(test::read_text(here / "prepared" / "trajectory.csv"),
            test::read_text(whole("trajectory.csv")));
}

TEST(CheckpointTest, RefusesADamagedCheckpoint) {
  test::TempDir here;
  std::string bytes = test::read_text(whole("relaxed.gdck"));
  bytes[bytes.size() / 2] ^= 0x10;
  test::write_text(here / "damaged.gdck", bytes);
  try {
    read_checkpoint(here / "damaged.gdck");
    FAIL() << "accepted a damaged checkpoint";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("damaged.gdck: the checkpoint is damaged (checksum"));
  }
}

TEST(CheckpointTest, RefusesATruncatedCheckpoint) {
  test::TempDir here;
  const std::string bytes = test::read_text(whole("relaxed.gdck"));
  test::write_text(here / "short.gdck", bytes.substr(0, bytes.size() - 100));
  EXPECT_THROW(
      {
        try {
          read_checkpoint(here / "short.gdck");
        } catch (const UserError& e) {
          EXPECT_THAT(e.what(), HasSubstr("truncated"));
          throw;
        }
      },
      UserError);
}

TEST(CheckpointTest, RefusesForeignFilesAndOtherVersions) {
  test::TempDir here;
  test::write_text(here / "notes.gdck", "x,y,z,radius\n0,0,0,1\n");
  try {
    read_checkpoint(here / "notes.gdck");
    FAIL() << "accepted a CSV file";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a gdrag checkpoint"));
  }
  std::string bytes = test::read_text(whole("relaxed.gdck"));
  bytes[8] = 99;  // the format version follows the 8-byte magic
  test::write_text(here / "future.gdck", bytes);
  try {
    read_checkpoint(here / "future.gdck");
    FAIL() << "accepted another format version";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("format version 99; this gdrag reads version 1"));
  }
  EXPECT_THROW(read_checkpoint(here / "missing.gdck"), UserError);
}

TEST(CheckpointTest, RefusesARelaxedBedForAnotherGravity) {
  test::TempDir here;
  SmallImpact s;
  s.impact_gravity = 9.81;
  try {
    test::run_from(s, "relaxed.gdck", here.path());
    FAIL() << "accepted a bed relaxed at g = 0 for an impact at 1 g";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("start from the bed's prepared.gdck"));
  }
}

}  // namespace
}  // namespace gdrag::scenario
