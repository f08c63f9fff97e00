// `align`: a camera track cut from the truth, shifted in time and height, with tracking noise.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/drop_record.hpp"
#include "gdrag/imu/trajectory_alignment.hpp"

namespace gdrag::test {
namespace {

io::Trajectory camera_track(const io::Trajectory& truth, double shift, double height,
                            double noise) {
  std::mt19937_64 engine(3);
  std::normal_distribution<double> normal(0.0, noise);
  io::Trajectory camera;
  // 1000 frames/s from the launch to 0.3 s later, on the camera's own clock.
  const double launch = truth.meta.extra.at("launch_time").get<double>();
  for (const auto& s : truth.samples) {
    if (s.time < launch || s.time > launch + 0.3 || std::fmod(s.time + 1e-9, 1e-3) > 2e-9) continue;
    io::TrajectorySample c;
    c.time = s.time - shift;
    c.position = s.position + Vec3(0.0, 0.0, height + normal(engine));
    camera.samples.push_back(c);
  }
  return camera;
}

TEST(TrajectoryAlignment, FindsTheOffsetAndTheDisagreement) {
  const io::Trajectory truth = imu::synthesize_drop_record({});
  const double noise = 2e-4;  // 0.2 mm: about 0.1 px at the camera's scale
  const imu::TrajectoryAlignment a =
      imu::align_trajectories(truth, camera_track(truth, 0.8123, 0.25, noise));
  ASSERT_GT(a.compared_samples, 250u);
  // The track moves at ≈ 1 m/s: 0.2 mm noise over ≈ 300 frames gives σ ≈ 0.2 mm / (1 m/s ·
  // √300) ≈ 12 µs; 4 σ.
  EXPECT_NEAR(a.time_offset, 0.8123, 5e-5);
  EXPECT_NEAR(a.height_offset, 0.25, 1e-4);
  EXPECT_NEAR(a.rms_disagreement, noise, 0.2 * noise);
}

TEST(TrajectoryAlignment, StillCameraTrackIsAnError) {
  const io::Trajectory truth = imu::synthesize_drop_record({});
  io::Trajectory still;
  for (int i = 0; i < 10; ++i) {
    io::TrajectorySample s;
    s.time = 0.01 * i;
    still.samples.push_back(s);
  }
  EXPECT_THROW(imu::align_trajectories(truth, still), UserError);
}

}  // namespace
}  // namespace gdrag::test
