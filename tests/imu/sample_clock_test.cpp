// The clock rebuilt from the sample count, and the damage it must refuse.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

TEST(SampleClock, GapInTheSamplesIsAnError) {
  EXPECT_THAT(error_of(logged(1600.0, 3200, 1500, 8)), HasSubstr("gap in the samples near line"));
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
