#include "gdrag/scenario/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// Compares two trajectory.csv texts of the same run by two builds of gdrag: each column to
// 1e-8 of its largest magnitude. Which products the compiler fuses into multiply-adds moves
// the last bit of contact forces whenever the code around them changes, as does the order in
// which a grain's shares are summed, and a granular flow amplifies such round-off: the flat
// pair sweep (engine.cpp) moved the layout-3 fixture's run by 1e-10 of a column at most. A
// state read wrongly moves it by far more: with the springs dropped on loading, every column
// fails.
void expect_same_trajectory(const std::string& actual, const std::string& expected) {
  std::istringstream a(actual), e(expected);
  std::string header, expected_header;
  std::getline(a, header);
  std::getline(e, expected_header);
  ASSERT_EQ(header, expected_header);
  const std::vector<std::string> columns = test::split(header, ',');
  auto rows_of = [&](std::istringstream& text, const char* which) {
    std::vector<std::vector<double>> rows;
    std::string row;
    while (std::getline(text, row)) {
      rows.emplace_back();
      for (const std::string& field : test::split(row, ','))
        rows.back().push_back(std::stod(field));
      EXPECT_EQ(rows.back().size(), columns.size()) << which << " line " << rows.size() + 1;
    }
    return rows;
  };
  const std::vector<std::vector<double>> want = rows_of(e, "expected"), got = rows_of(a, "actual");
  ASSERT_EQ(got.size(), want.size()) << "rows";
  for (std::size_t r = 0; r < want.size(); ++r)
    ASSERT_TRUE(got[r].size() == columns.size() && want[r].size() == columns.size())
        << "line " << r + 2;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    double largest = 0;
    for (const std::vector<double>& r : want) largest = std::max(largest, std::abs(r[c]));
    std::size_t worst = 0;
    for (std::size_t r = 0; r < want.size(); ++r)
      if (std::abs(got[r][c] - want[r][c]) > std::abs(got[worst][c] - want[worst][c])) worst = r;
    EXPECT_NEAR(got[worst][c], want[worst][c], 1e-8 * largest)
        << columns[c] << ", line " << worst + 2 << " (the farthest)";
  }
}

// A bed checkpoint from before engine state layout 4 (which saves the cell grid's axis order)
// still serves: today's gdrag continues it as the gdrag that wrote it did, to round-off (see
// above). The fixture's column is tallest along z, so both engines put z slowest at every
// rebuild. (The launch rebuilds the lists, so this does not check the order read from the
// file.) How the fixture was made: tests/scenario/data/layout3/impact.toml.
TEST(CheckpointTest, ALayoutThreeCheckpointContinuesAsTheGdragThatWroteIt) {
  const std::filesystem::path data =
      std::filesystem::path(GDRAG_SOURCE_DIR) / "tests" / "scenario" / "data" / "layout3";
  test::TempDir here;
  ImpactRunOptions options;
  options.out_dir = here.path();
  options.threads = 2;
  options.from_checkpoint = data / "relaxed.gdck";
  const ImpactRunResult result =
      run_impact(test::impact_spec_from(test::read_text(data / "impact.toml")), options);
  ASSERT_EQ(result.stages.size(), 1u);  // the impact only
  // summary.json names the checkpoint from its own folder, not by an absolute path.
  const std::filesystem::path from = result.summary["from_checkpoint"].get<std::string>();
  EXPECT_FALSE(from.is_absolute()) << from;
  EXPECT_TRUE(std::filesystem::equivalent(here.path() / from, data / "relaxed.gdck"));
  expect_same_trajectory(test::read_text(here / "trajectory.csv"),
                         test::read_text(data / "trajectory.csv"));
}

TEST(CheckpointTest, PreparationTakesItsOwnStepAndCheckpointsCarryTheImpacts) {
  test::TempDir here;
  SmallImpact config;
  config.grains = 150;
  config.relax_duration = 0.004;
  config.duration = 0.001;
  std::string toml = test::small_impact_toml(config);
  toml.replace(toml.find("dt = \"auto\""), 11, "dt = 8e-6\npreparation_dt = 1.6e-5");
  ImpactRunOptions options;
  options.out_dir = here.path();
  options.threads = 1;
  const ImpactRunResult result = run_impact(test::impact_spec_from(toml), options);
  ASSERT_EQ(result.stages.size(), 3u);
  EXPECT_EQ(result.stages[0].details["dt"], 1.6e-5);  // settle
  EXPECT_EQ(result.stages[1].details["dt"], 1.6e-5);  // relax
  // The time each stage simulated is its steps times its own step (to round-off).
  EXPECT_NEAR(result.stages[1].simulated_time, result.stages[1].steps * 1.6e-5, 1e-12);
  EXPECT_NEAR(result.stages[2].simulated_time, result.stages[2].steps * 8e-6, 1e-12);
  EXPECT_EQ(read_checkpoint(here / "prepared.gdck").engine.settings().dt, 8e-6);
  EXPECT_EQ(read_checkpoint(here / "relaxed.gdck").engine.settings().dt, 8e-6);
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
