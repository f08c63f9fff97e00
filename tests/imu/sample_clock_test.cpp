// The clock rebuilt from the sample count, and the damage it must refuse.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/sample_clock.hpp"

namespace gdrag::test {
namespace {

using ::testing::HasSubstr;

// Logger-style stamps: integer ms of a 1.465 ms tick, for samples at `rate`.
imu::MetaWearRecord logged(double rate, std::size_t count, std::size_t skip_at = 0,
                           std::size_t skipped = 0) {
  imu::MetaWearRecord r;
  r.source = "acc.csv";
  for (std::size_t i = 0, sample = 0; i < count; ++i, ++sample) {
    if (skip_at > 0 && i == skip_at) sample += skipped;
    const double t = static_cast<double>(sample) / rate;
    r.epoch_ms.push_back(std::round(1.7e12 + 1.465 * std::floor(t / 1.465e-3)));
    r.values.push_back(Vec3::Zero());
    r.lines.push_back(i + 2);
  }
  return r;
}

std::string error_of(const imu::MetaWearRecord& r) {
  try {
    imu::rebuild_clock(r);
  } catch (const UserError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SampleClock, RateFromCoarseStampsIsPrecise) {
  const double rate = 1600.0 * 1.0003;
  const imu::SampleClock clock = imu::rebuild_clock(logged(rate, 3200));
  // 2 s of stamps quantised to ≈ 1.5 ms: the least-squares slope is good to a few ppm, the
  // two-point rate only to ≈ 1e-3.
  EXPECT_NEAR(clock.rate / rate - 1.0, 0.0, 1e-5);
  EXPECT_LT(clock.largest_stamp_offset, 2e-3);
}

TEST(SampleClock, GapInTheSamplesIsAnErrorWithItsLineAndSize) {
  // Sample 1500 (file line 1502) comes 8 samples late.
  const std::string error = error_of(logged(1600.0, 3200, 1500, 8));
  EXPECT_THAT(error, HasSubstr("gap in the samples at line 1502"));
  EXPECT_THAT(error, HasSubstr("about 8 samples missing"));
  EXPECT_THAT(error, HasSubstr("--fill-gaps"));
}

// Streamed stamps: every `per_packet` samples share the host's stamp of their packet, which
// jitters by up to 1 ms; `skipped` samples are lost before sample `skip_at`.
imu::MetaWearRecord streamed(double rate, std::size_t count, std::size_t per_packet,
                             std::size_t skip_at = 0, std::size_t skipped = 0) {
  imu::MetaWearRecord r;
  r.source = "acc.csv";
  for (std::size_t i = 0, sample = 0; i < count; ++i, ++sample) {
    if (skip_at > 0 && i == skip_at) sample += skipped;
    const std::size_t first = sample - sample % per_packet;
    const double jitter = 0.5 * std::sin(0.37 * static_cast<double>(first));  // ms
    r.epoch_ms.push_back(std::round(1.5e12 + 1000.0 * static_cast<double>(first) / rate + jitter));
    r.values.push_back(Vec3(static_cast<double>(sample), 0.0, 0.0));  // a ramp, to interpolate
    r.lines.push_back(i + 2);
  }
  return r;
}

TEST(SampleClock, PacketsOfThreeSharingAStampWidenTheTolerance) {
  // At 100 Hz a packet's third sample sits 20 ms after its stamp: beyond the 10 ms tolerance
  // unless the run of equal stamps widens it.
  const imu::SampleClock clock = imu::rebuild_clock(streamed(100.0, 2620, 3));
  EXPECT_EQ(clock.samples_per_stamp, 3u);
  EXPECT_NEAR(clock.rate, 100.0, 0.01);
  // At 12.5 Hz too (the slowest MetaBase rate), where a packet spans 160 ms.
  EXPECT_NEAR(imu::rebuild_clock(streamed(12.5, 2620, 3)).rate, 12.5, 1e-3);
}

TEST(SampleClock, DroppedPacketsAreRefusedOrBridged) {
  // A 39 ms jump in a 200 Hz stream of three-sample packets: about 8 samples lost.
  imu::MetaWearRecord r = streamed(200.0, 3000, 3, 1503, 8);
  EXPECT_THAT(error_of(r), HasSubstr("gap in the samples at line 1505"));
  imu::ClockOptions options;
  options.fill_gaps = 0.005;  // shorter than the gap
  imu::MetaWearRecord refused = r;
  try {
    imu::bridge_gaps(refused, options);
    ADD_FAILURE() << "a 39 ms gap bridged with --fill-gaps 0.005";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("longer than --fill-gaps allows (5.0 ms)"));
  }
  options.fill_gaps = 0.05;
  EXPECT_EQ(imu::bridge_gaps(r, options), 1u);
  ASSERT_EQ(r.values.size(), 3008u);
  EXPECT_EQ(std::count(r.bridged.begin(), r.bridged.end(), true), 8);
  // The ramp's missing samples come back as they were: the values are the sample numbers.
  for (std::size_t i = 0; i < r.values.size(); ++i)
    ASSERT_NEAR(r.values[i].x(), static_cast<double>(i), 1e-9) << "sample " << i;
  EXPECT_NEAR(imu::rebuild_clock(r).rate, 200.0, 0.01);

  // Logger stamps (one per sample, on a 1.465 ms tick) at 1600 Hz: 8 samples lost.
  imu::MetaWearRecord logger = logged(1600.0, 3200, 1500, 8);
  options.fill_gaps = 0.01;
  EXPECT_EQ(imu::bridge_gaps(logger, options), 1u);
  EXPECT_EQ(logger.values.size(), 3208u);
  EXPECT_NEAR(imu::rebuild_clock(logger).rate, 1600.0, 0.05);
}

TEST(SampleClock, StampsGoingBackAreAnError) {
  imu::MetaWearRecord r = logged(1600.0, 100);
  r.epoch_ms[50] -= 10.0;
  EXPECT_THAT(error_of(r), HasSubstr("line 52"));
}

TEST(SampleClock, ConstantStampsAreAnError) {
  imu::MetaWearRecord r = logged(1600.0, 100);
  for (double& e : r.epoch_ms) e = 1.7e12;
  EXPECT_THAT(error_of(r), HasSubstr("same time stamp"));
}

}  // namespace
}  // namespace gdrag::test
