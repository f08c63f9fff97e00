// The commands end to end, as a user runs them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "gdrag/io/gnuplot.hpp"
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
  EXPECT_THAT(read_text(dir / "imu/samples.csv"),
              ::testing::StartsWith("time,ax,ay,az,wx,wy,wz,bridged\n"));
  if (io::gnuplot_available()) {
    EXPECT_TRUE(std::filesystem::exists(dir / "imu/samples.png"));
  }
  const io::Trajectory t = io::read_trajectory(dir / "imu/trajectory.csv");
  EXPECT_EQ(*t.meta.mass, 0.01572);
  EXPECT_EQ(t.meta.extra["accelerometer_file"], "../raw/accelerometer.csv");  // from DIR
  // The sidecar carries the impact the phases found, and the fit starts there.
  EXPECT_EQ(t.meta.extra["impact_time"], phases.at("impact"));
  const auto fit =
      run_gdrag("fit " + d + "/imu/trajectory.csv --depth-range 0 0.12 --bulk-density 70");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_THAT(fit.output, HasSubstr("(sidecar impact_time)"));
  EXPECT_EQ(*t.meta.gravity, 0.0);
  // The reconstruction plays the camera's part: it lies inside the (longer) truth.
  r = run_gdrag("align " + d + "/raw/truth.csv " + d + "/imu/trajectory.csv --out " + d +
                "/align.json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Same clock: the offset is within a sample (the IMU clock is rebuilt from its stamps).
  EXPECT_NEAR(io::read_json(dir / "align.json").at("time_offset").get<double>(), 0.0, 6.25e-4);
}

// A MetaBase export of a sensor lying still at 1 g for 2 s at 1600 Hz (logger stamps).
std::string still_export(const char* unit, double z) {
  std::string text = fmt::format(
      "epoch (ms),time (01:00),elapsed (s),x-axis ({0}),y-axis ({0}),z-axis ({0})\n", unit);
  for (int i = 0; i < 3200; ++i) {
    const double epoch = std::round(1.7e12 + 1.465 * std::floor(i / 1600.0 / 1.465e-3));
    text += fmt::format("{:.0f},12:00:00.000,{:.3f},0.000,0.000,{:.3f}\n", epoch,
                        (epoch - 1.7e12) / 1000.0, z);
  }
  return text;
}

TEST(ImuCommands, ARecordWithoutADropStillGivesItsSamples) {
  TempDir dir;
  const std::string d = dir.path().string();
  write_text(dir / "acc.csv", still_export("g", 1.0));
  write_text(dir / "gyro.csv", still_export("deg/s", 0.0));
  const auto r =
      run_gdrag("imu --acc " + d + "/acc.csv --gyro " + d + "/gyro.csv --out " + d + "/imu");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("shows no event: |a| stays at 1.000 g"));
  EXPECT_THAT(r.output, HasSubstr("samples.csv"));
  const std::string samples = read_text(dir / "imu/samples.csv");
  EXPECT_EQ(std::count(samples.begin(), samples.end(), '\n'), 3201);  // header and every sample
  EXPECT_THAT(samples, HasSubstr("\n0,0,0,9.80665,0,0,0,0\n"));
  EXPECT_FALSE(std::filesystem::exists(dir / "imu/trajectory.csv"));
  if (io::gnuplot_available()) {
    EXPECT_TRUE(std::filesystem::exists(dir / "imu/samples.png"));
  }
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
