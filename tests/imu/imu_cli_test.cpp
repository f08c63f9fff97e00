// The commands end to end, as a user runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/io/json_file.hpp"
#include "gdrag/io/trajectory.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {
namespace {

using ::testing::HasSubstr;

TEST(ImuCommands, SynthImuThenImuThenAlign) {
  TempDir dir;
  const std::string d = dir.path().string();
  auto r = run_gdrag("synth-imu --drop-record --out " + d + "/raw --layout sdk --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_gdrag("imu --acc " + d + "/raw/accelerometer.csv --gyro " + d +
                "/raw/gyroscope.csv --out " + d + "/imu --mass 0.01572 --diameter 0.032");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("drop-tower run"));
  const io::Json phases = io::read_json(dir / "imu/phases.json");
  for (const char* key : {"release", "launch", "impact", "landing"}) {
    EXPECT_TRUE(phases.at(key).is_number()) << key;
    EXPECT_TRUE(phases.at(std::string(key) + "_uncertainty").is_number()) << key;
  }
  const io::Trajectory t = io::read_trajectory(dir / "imu/trajectory.csv");
  EXPECT_EQ(*t.meta.mass, 0.01572);
  EXPECT_EQ(*t.meta.gravity, 0.0);
  // The reconstruction plays the camera's part: it lies inside the (longer) truth.
  r = run_gdrag("align " + d + "/raw/truth.csv " + d + "/imu/trajectory.csv --out " + d +
                "/align.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Same clock: the offset is within a sample (the IMU clock is rebuilt from its stamps).
  EXPECT_NEAR(io::read_json(dir / "align.json").at("time_offset").get<double>(), 0.0, 6.25e-4);
}

TEST(ImuCommands, SwappedFilesFailClearly) {
  TempDir dir;
  const std::string d = dir.path().string();
  ASSERT_EQ(run_gdrag("synth-imu --drop-record --lab --out " + d).exit_code, 0);
  const auto r = run_gdrag("imu --acc " + d + "/gyroscope.csv --gyro " + d +
                           "/accelerometer.csv --out " + d + "/imu");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("gdrag: error:"));
  EXPECT_THAT(r.output, HasSubstr("swapped"));
}

TEST(ImuCommands, StreamsFromDifferentRunsFailClearly) {
  TempDir dir;
  const std::string d = dir.path().string();
  ASSERT_EQ(run_gdrag("synth-imu --drop-record --out " + d + "/a").exit_code, 0);
  // Same shape, but a day later: the epochs do not overlap.
  std::string gyro = read_text(dir / "a/gyroscope.csv");
  for (std::size_t at = 0; (at = gyro.find("\n17000", at)) != std::string::npos; at += 6)
    gyro.replace(at, 6, "\n17001");
  write_text(dir / "late.csv", gyro);
  const auto r = run_gdrag("imu --acc " + d + "/a/accelerometer.csv --gyro " + d +
                           "/late.csv --out " + d + "/imu");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("overlap"));
}

}  // namespace
}  // namespace gdrag::test
