// MetaBase exports as they come from the field: the two header dialects, wrong zone labels,
// packets of three samples on one stamp, no newline at the end, streams at different rates and
// lengths, dropped packets. Each file is written here in the format described, then read and
// combined as `gdrag imu` does.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/imu_record.hpp"
#include "gdrag/imu/metawear_file.hpp"
#include "gdrag/imu/units.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {
namespace {

using imu::SensorKind;
using ::testing::HasSubstr;

enum class Dialect {
  older,  // epoch (ms),time (01:00),elapsed (s),…   times like 14:49:46.995
  apple,  // epoc (ms),timestamp (-0800),elapsed (s),…   times like 2018-01-14T18.39.29.561
};

struct Export {
  Dialect dialect = Dialect::older;
  SensorKind kind = SensorKind::accelerometer;
  std::string zone = "01:00";  // the label in the header, right or wrong
  double rate = 100.0;         // Hz
  std::size_t rows = 500;
  std::size_t per_packet = 3;  // samples sharing one epoch and one elapsed value
  std::size_t drop_at = 0;     // a dropped run of samples before this row (0: none)
  std::size_t dropped = 0;
  bool final_newline = true;
  double start_ms = 1515941969995.0;  // 2018-01-14 14:59:29.995 UTC
};

// The wall-clock text of each dialect for an epoch (in UTC; the label is not applied, as in the
// files whose labels are wrong).
std::string time_text(Dialect dialect, double epoch_ms) {
  const auto seconds = static_cast<std::time_t>(std::floor(epoch_ms / 1000.0));
  const int millis = static_cast<int>(epoch_ms - 1000.0 * static_cast<double>(seconds));
  std::tm t{};
  gmtime_r(&seconds, &t);
  if (dialect == Dialect::older)
    return fmt::format("{:02}:{:02}:{:02}.{:03}", t.tm_hour, t.tm_min, t.tm_sec, millis);
  return fmt::format("{:04}-{:02}-{:02}T{:02}.{:02}.{:02}.{:03}", t.tm_year + 1900, t.tm_mon + 1,
                     t.tm_mday, t.tm_hour, t.tm_min, t.tm_sec, millis);
}

// The sensor reads 1 g on z (or a slow rotation) with a ramp on x, so that values tell samples
// apart.
std::string export_text(const Export& e) {
  const std::string unit(imu::unit_of(e.kind));
  std::string text = e.dialect == Dialect::older
                         ? fmt::format("epoch (ms),time ({}),elapsed (s)", e.zone)
                         : fmt::format("epoc (ms),timestamp ({}),elapsed (s)", e.zone);
  text += fmt::format(",x-axis ({0}),y-axis ({0}),z-axis ({0})\n", unit);
  for (std::size_t row = 0, sample = 0; row < e.rows; ++row, ++sample) {
    if (e.drop_at > 0 && row == e.drop_at) sample += e.dropped;
    const std::size_t first = sample - sample % e.per_packet;
    const double epoch = std::round(e.start_ms + 1000.0 * static_cast<double>(first) / e.rate);
    const double x = 0.001 * static_cast<double>(sample % 1000);
    const double z = e.kind == SensorKind::accelerometer ? 1.0 : 5.0;
    text += fmt::format("{:.0f},{},{:.3f},{:.3f},{:.3f},{:.3f}", epoch, time_text(e.dialect, epoch),
                        (epoch - e.start_ms) / 1000.0, x, 0.0, z);
    if (row + 1 < e.rows || e.final_newline) text += '\n';
  }
  return text;
}

imu::MetaWearRecord read_export(const TempDir& dir, const Export& e, const std::string& name) {
  write_text(dir / name, export_text(e));
  return imu::read_metawear(dir / name, e.kind);
}

TEST(MetaBaseExport, BothHeaderDialectsReadAlike) {
  TempDir dir;
  Export older;
  Export apple = older;
  apple.dialect = Dialect::apple;
  apple.zone = "-0800";
  const auto a = read_export(dir, older, "MetaWear_2018-01-14T14.59.29.995_Accelerometer.csv");
  const auto b = read_export(dir, apple, "b_Accelerometer_100.000Hz_1.4.5.csv");
  EXPECT_EQ(a.layout, imu::MetaWearLayout::metabase_android);
  EXPECT_EQ(b.layout, imu::MetaWearLayout::metabase_ios);
  ASSERT_EQ(a.values.size(), 500u);
  EXPECT_EQ(a.epoch_ms, b.epoch_ms);
  EXPECT_EQ(a.values, b.values);
  EXPECT_DOUBLE_EQ(a.values[7].x(), 0.007 * imu::kStandardGravity);
  EXPECT_DOUBLE_EQ(a.values[7].z(), imu::kStandardGravity);
}

TEST(MetaBaseExport, GyroscopesInDegreesPerSecond) {
  TempDir dir;
  Export gyro;
  gyro.kind = SensorKind::gyroscope;
  gyro.dialect = Dialect::apple;
  gyro.zone = "-0800";
  const auto r = read_export(dir, gyro, "MetaWear_Gyroscope_1.5.0.csv");
  EXPECT_DOUBLE_EQ(r.values[0].z(), 5.0 * imu::kRadiansPerDegree);
  // The accelerometer reader refuses it, naming the swap.
  EXPECT_THAT(
      [&] {
        try {
          (void)imu::read_metawear(dir / "MetaWear_Gyroscope_1.5.0.csv", SensorKind::accelerometer);
        } catch (const UserError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("swapped"));
}

TEST(MetaBaseExport, AWrongZoneLabelChangesNothing) {
  TempDir dir;
  Export right;
  Export wrong = right;
  wrong.zone = "-13:00";  // no such zone; the epoch column is the clock
  const auto a = read_export(dir, right, "a.csv");
  const auto b = read_export(dir, wrong, "b.csv");
  EXPECT_EQ(a.epoch_ms, b.epoch_ms);
  EXPECT_DOUBLE_EQ(imu::rebuild_clock(a).start_epoch, imu::rebuild_clock(b).start_epoch);
}

TEST(MetaBaseExport, NoNewlineAfterTheLastRowKeepsIt) {
  TempDir dir;
  Export e;
  e.final_newline = false;
  const auto r = read_export(dir, e, "a.csv");
  EXPECT_EQ(r.values.size(), 500u);
  EXPECT_FALSE(r.truncated_last_row_dropped);
  EXPECT_DOUBLE_EQ(r.values.back().x(), 0.499 * imu::kStandardGravity);
}

TEST(MetaBaseExport, StreamsAtDifferentRatesAndLengthsShareTheAccelerometerClock) {
  TempDir dir;
  Export acc;  // 100 Hz, 2,620 rows
  acc.rows = 2620;
  Export gyro = acc;  // 25 Hz, 2,626 rows: it covers all of the accelerometer's 26 s
  gyro.kind = SensorKind::gyroscope;
  gyro.rate = 25.0;
  gyro.rows = 2626;
  const imu::ImuRecord record =
      imu::combine_streams(read_export(dir, acc, "acc.csv"), read_export(dir, gyro, "gyro.csv"));
  EXPECT_NEAR(record.alignment.accelerometer_rate, 100.0, 0.01);
  EXPECT_NEAR(record.alignment.gyroscope_rate, 25.0, 0.01);
  EXPECT_EQ(record.alignment.accelerometer_samples_per_stamp, 3u);
  // Every accelerometer row after the gyroscope's first sample, at the accelerometer's step.
  EXPECT_GE(record.time.size(), 2600u);
  EXPECT_NEAR(record.step(), 0.01, 1e-5);
  // The gyroscope's ramp interpolated: at accelerometer time t it reads 0.001 (25 t) deg/s.
  const std::size_t i = record.time.size() / 2;
  const double gyro_sample = 25.0 * (record.time[i] - record.alignment.gyroscope_start);
  EXPECT_NEAR(record.angular_velocity[i].x() / imu::kRadiansPerDegree,
              0.001 * std::fmod(gyro_sample, 1000.0), 2e-6);
  // Both are far too slow for an impact, and say so.
  ASSERT_EQ(record.alignment.warnings.size(), 2u);
  EXPECT_THAT(record.alignment.warnings[0], HasSubstr("accelerometer records at 100.0 Hz"));
  EXPECT_THAT(record.alignment.warnings[1], HasSubstr("gyroscope records at 25.0 Hz"));
}

TEST(MetaBaseExport, ADroppedPacketIsRefusedUnlessBridged) {
  TempDir dir;
  Export acc;  // 200 Hz in packets of three; a 39 ms jump: 8 samples lost before row 1503
  acc.rate = 200.0;
  acc.rows = 3000;
  acc.drop_at = 1503;
  acc.dropped = 8;
  Export gyro = acc;
  gyro.kind = SensorKind::gyroscope;
  gyro.drop_at = 0;
  const auto a = read_export(dir, acc, "acc.csv");
  const auto g = read_export(dir, gyro, "gyro.csv");
  try {
    (void)imu::combine_streams(a, g);
    ADD_FAILURE() << "a dropped packet went through";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("acc.csv: a gap in the samples at line 1505"));
    EXPECT_THAT(e.what(), HasSubstr("about 8 samples missing"));
  }
  imu::ClockOptions options;
  options.fill_gaps = 0.05;
  const imu::ImuRecord record = imu::combine_streams(a, g, options);
  EXPECT_EQ(record.alignment.accelerometer_gaps_bridged, 1u);
  EXPECT_EQ(record.alignment.gyroscope_gaps_bridged, 0u);
  EXPECT_EQ(std::count(record.bridged.begin(), record.bridged.end(), true), 8);
  EXPECT_NEAR(record.alignment.accelerometer_rate, 200.0, 0.01);
}

}  // namespace
}  // namespace gdrag::test
