#pragma once
// The known-truth chain shared by the round-trip tests: generated record → synthetic sensor
// files → `process_imu_files` → comparison with the truth.
#include <algorithm>
#include <cmath>
#include <vector>

#include "gdrag/imu/drop_record.hpp"
#include "gdrag/imu/imu_pipeline.hpp"
#include "gdrag/imu/signal.hpp"
#include "gdrag/imu/synthetic_imu.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {

struct TruthComparison {
  double largest_height_error = 0.0;  // m
  double largest_speed_error = 0.0;   // m/s
};

inline double extra_number(const io::Trajectory& t, const char* key) {
  return t.meta.extra.at(key).get<double>();
}

// Heights relative to the start (the IMU's origin is the projectile at rest), from the launch
// to `until` after the stop.
inline TruthComparison compare_with_truth(const io::Trajectory& truth,
                                          const io::Trajectory& reconstructed, double until) {
  std::vector<double> time, height, vertical_speed;
  for (const auto& s : truth.samples) {
    time.push_back(s.time);
    height.push_back(s.position.z() - truth.samples.front().position.z());
    vertical_speed.push_back(s.velocity.z());
  }
  const double begin = extra_number(truth, "launch_time");
  const double end = extra_number(truth, "stop_time") + until;
  TruthComparison c;
  for (const auto& s : reconstructed.samples) {
    if (s.time < begin || s.time > end) continue;
    c.largest_height_error = std::max(
        c.largest_height_error, std::abs(s.position.z() - imu::interpolate(time, height, s.time)));
    c.largest_speed_error =
        std::max(c.largest_speed_error,
                 std::abs(s.velocity.z() - imu::interpolate(time, vertical_speed, s.time)));
  }
  return c;
}

inline imu::ImuRun run_chain(const TempDir& dir, const io::Trajectory& truth,
                             const imu::SensorModel& sensor, imu::MetaWearLayout layout,
                             const imu::ImuRunOptions& options = {}, std::uint64_t seed = 7) {
  imu::write_synthetic_imu(dir.path(), imu::synthesize_imu(truth, sensor, seed), layout);
  return imu::process_imu_files(dir / "accelerometer.csv", dir / "gyroscope.csv", options);
}

}  // namespace gdrag::test
