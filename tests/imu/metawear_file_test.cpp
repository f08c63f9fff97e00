// MetaWear files: every layout reads back what was written; damaged and odd files get a clear
// error or the stated handling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/metawear_file.hpp"
#include "gdrag/imu/units.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {
namespace {

using imu::SensorKind;
using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& body) {
  try {
    body();
  } catch (const UserError& e) {
    return e.what();
  }
  return "no error";
}

const char* kIosAccelerometer =
    "epoc (ms),timestamp (-0700),elapsed (s),x-axis (g),y-axis (g),z-axis (g)\n"
    "1700000000000,2023-11-14T15:13:20.000,0.000,0.010,-0.020,1.001\n"
    "1700000000001,2023-11-14T15:13:20.001,0.001,0.011,-0.021,0.999\n"
    "1700000000001,2023-11-14T15:13:20.001,0.001,0.012,-0.019,1.000\n";

class MetaWearLayouts : public ::testing::TestWithParam<imu::MetaWearLayout> {};

TEST_P(MetaWearLayouts, WriteThenReadKeepsThreeDecimals) {
  TempDir dir;
  const std::vector<double> epochs = {1.7e12, 1.7e12 + 1, 1.7e12 + 1, 1.7e12 + 3};
  const std::vector<Vec3> rates = {Vec3(0.1, -0.2, 0.3), Vec3(1.0, 2.0, -3.0), Vec3(0.0, 0.0, 0.0),
                                   Vec3(-0.5, 0.25, 0.125)};
  imu::write_metawear(dir / "g.csv", SensorKind::gyroscope, GetParam(), epochs, rates);
  const imu::MetaWearRecord read = imu::read_metawear(dir / "g.csv", SensorKind::gyroscope);
  EXPECT_EQ(read.layout, GetParam());
  ASSERT_EQ(read.values.size(), rates.size());
  for (std::size_t i = 0; i < rates.size(); ++i) {
    EXPECT_EQ(read.epoch_ms[i], epochs[i]);
    // 3 decimals in deg/s: half of 0.001 deg/s, in rad/s.
    EXPECT_LT((read.values[i] - rates[i]).cwiseAbs().maxCoeff(),
              0.0005 * imu::kRadiansPerDegree + 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(AllLayouts, MetaWearLayouts,
                         ::testing::Values(imu::MetaWearLayout::metabase_ios,
                                           imu::MetaWearLayout::metabase_android,
                                           imu::MetaWearLayout::sdk));

TEST(MetaWearFile, ReadsGInSi) {
  TempDir dir;
  write_text(dir / "a.csv", kIosAccelerometer);
  const auto r = imu::read_metawear(dir / "a.csv", SensorKind::accelerometer);
  ASSERT_EQ(r.values.size(), 3u);
  EXPECT_DOUBLE_EQ(r.values[0].z(), 1.001 * imu::kStandardGravity);
  EXPECT_EQ(r.lines[2], 4u);
  EXPECT_FALSE(r.truncated_last_row_dropped);
}

TEST(MetaWearFile, TruncatedLastRowIsDroppedAndFlagged) {
  TempDir dir;
  write_text(dir / "a.csv", std::string(kIosAccelerometer) + "1700000000002,2023-11-14T1");
  const auto r = imu::read_metawear(dir / "a.csv", SensorKind::accelerometer);
  EXPECT_EQ(r.values.size(), 3u);
  EXPECT_TRUE(r.truncated_last_row_dropped);
}

TEST(MetaWearFile, TruncatedRowInsideIsAnErrorNamingTheLine) {
  TempDir dir;
  std::string text = kIosAccelerometer;
  text.insert(text.find("1700000000001"), "1700000000000,2023,0.000,0.01\n");
  write_text(dir / "a.csv", text);
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::accelerometer); }),
              HasSubstr("line 3"));
}

TEST(MetaWearFile, SwappedFilesAreNamed) {
  TempDir dir;
  write_text(dir / "a.csv", kIosAccelerometer);
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::gyroscope); }),
              HasSubstr("swapped"));
}

TEST(MetaWearFile, ForeignUnitIsAnError) {
  TempDir dir;
  std::string text = kIosAccelerometer;
  for (std::size_t at; (at = text.find("(g)")) != std::string::npos;)
    text.replace(at, 3, "(m/s^2)");
  write_text(dir / "a.csv", text);
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::accelerometer); }),
              HasSubstr("must be in g"));
}

TEST(MetaWearFile, HeaderlessValuesInMetresPerSecondSquaredExceedTheRange) {
  TempDir dir;
  write_text(dir / "a.csv", "1700000000000,0,0.1,0.2,9.81\n1700000000001,1,0.1,0.2,180.5\n");
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::accelerometer); }),
              HasSubstr("m/s²"));
}

TEST(MetaWearFile, HeaderlessNeedsFiveColumns) {
  TempDir dir;
  write_text(dir / "a.csv", "1700000000000,0.1,0.2,1.0\n1700000000001,0.1,0.2,1.0\n");
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::accelerometer); }),
              HasSubstr("5"));
}

TEST(MetaWearFile, MissingColumnIsNamed) {
  TempDir dir;
  write_text(dir / "a.csv", "epoc (ms),x-axis (g),y-axis (g)\n1,0,0\n2,0,0\n");
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::accelerometer); }),
              HasSubstr("z-axis"));
}

TEST(MetaWearFile, EmptyAndMissingFiles) {
  TempDir dir;
  write_text(dir / "a.csv", "");
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "a.csv", SensorKind::accelerometer); }),
              HasSubstr("empty"));
  EXPECT_THAT(error_of([&] { imu::read_metawear(dir / "b.csv", SensorKind::accelerometer); }),
              HasSubstr("cannot open"));
}

}  // namespace
}  // namespace gdrag::test
