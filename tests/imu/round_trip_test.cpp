// Round trips with known truth: a tumbling, decelerating projectile through a whole drop-tower
// record (and a lab run), through the synthetic sensor and back.
#include <gtest/gtest.h>

#include "round_trip_support.hpp"

namespace gdrag::test {
namespace {

// The requirement for the depth; the speed bound is what 1 mm over the ≈ 0.3 s of
// motion allows (1 mm / 0.3 s ≈ 3 mm/s).
constexpr double kDepthTolerance = 1e-3;  // m
constexpr double kSpeedTolerance = 3e-3;  // m/s
// Phase times: their own stated uncertainty plus one sample (the truth's event falls anywhere
// within a sample of the grid).
constexpr double kSample = 1.0 / 1600.0;

void expect_phase(const std::optional<imu::PhaseTime>& phase, double truth) {
  ASSERT_TRUE(phase.has_value());
  EXPECT_NEAR(phase->time, truth, phase->uncertainty + kSample);
  EXPECT_LT(phase->uncertainty, 0.005);  // a few samples, not a guess
}

TEST(ImuRoundTrip, DropTowerRecordWithinOneMillimetreInDepth) {
  TempDir dir;
  const imu::DropRecordParameters parameters;
  const io::Trajectory truth = imu::synthesize_drop_record(parameters);
  const imu::ImuRun run =
      run_chain(dir, truth, imu::SensorModel{}, imu::MetaWearLayout::metabase_ios);

  const TruthComparison c = compare_with_truth(truth, run.reconstruction.trajectory, 0.1);
  EXPECT_LT(c.largest_height_error, kDepthTolerance);
  EXPECT_LT(c.largest_speed_error, kSpeedTolerance);

  const imu::Phases& phases = run.phases;
  EXPECT_TRUE(phases.microgravity);
  expect_phase(phases.release, parameters.still_duration);
  expect_phase(phases.launch, extra_number(truth, "launch_time"));
  expect_phase(phases.impact, extra_number(truth, "impact_time"));
  const double landing = truth.meta.extra.at("capsule").at("landing").get<double>();
  expect_phase(phases.landing, landing);
  EXPECT_TRUE(run.reconstruction.diagnostics.rest_correction);
  EXPECT_EQ(run.reconstruction.trajectory.meta.gravity, 0.0);
  EXPECT_NEAR(*run.reconstruction.trajectory.meta.v0, *truth.meta.v0, kSpeedTolerance);
  // The trajectory ends where the capsule starts to brake.
  EXPECT_LT(run.reconstruction.trajectory.samples.back().time, landing);
}

TEST(ImuRoundTrip, LabRunHasNoReleaseOrLanding) {
  TempDir dir;
  imu::DropRecordParameters parameters;
  parameters.microgravity = false;
  const io::Trajectory truth = imu::synthesize_drop_record(parameters);
  const imu::ImuRun run =
      run_chain(dir, truth, imu::SensorModel{}, imu::MetaWearLayout::metabase_android);
  EXPECT_FALSE(run.phases.microgravity);
  EXPECT_FALSE(run.phases.release.has_value());
  EXPECT_FALSE(run.phases.landing.has_value());
  expect_phase(run.phases.launch, extra_number(truth, "launch_time"));
  expect_phase(run.phases.impact, extra_number(truth, "impact_time"));
  const TruthComparison c = compare_with_truth(truth, run.reconstruction.trajectory, 0.1);
  EXPECT_LT(c.largest_height_error, kDepthTolerance);
  EXPECT_LT(c.largest_speed_error, kSpeedTolerance);
  EXPECT_EQ(run.reconstruction.trajectory.meta.gravity, 9.81);
}

TEST(ImuRoundTrip, LeverArmIsCorrected) {
  TempDir dir;
  imu::DropRecordParameters parameters;
  // Up to ≈ 31 rad/s in the body (1.7 × the spin rate): just inside the gyroscope's
  // 2000 °/s, where the centripetal part ω² r ≈ 1 g.
  parameters.spin_rate = 18.0;
  const io::Trajectory truth = imu::synthesize_drop_record(parameters);
  imu::SensorModel sensor;
  sensor.lever_arm = Vec3(0.006, -0.004, 0.008);
  imu::ImuRunOptions options;
  options.strapdown.lever_arm = sensor.lever_arm;
  const imu::ImuRun corrected = run_chain(dir, truth, sensor, imu::MetaWearLayout::sdk, options);
  EXPECT_LT(
      compare_with_truth(truth, corrected.reconstruction.trajectory, 0.1).largest_height_error,
      kDepthTolerance);
}

TEST(ImuRoundTrip, StreamedStampsAndFastImpact) {
  TempDir dir;
  imu::DropRecordParameters parameters;
  parameters.launch_speed = 2.0;
  const io::Trajectory truth = imu::synthesize_drop_record(parameters);
  imu::SensorModel sensor;
  sensor.stamps = imu::StampBehaviour::streamed;
  const imu::ImuRun run = run_chain(dir, truth, sensor, imu::MetaWearLayout::metabase_ios);
  const TruthComparison c = compare_with_truth(truth, run.reconstruction.trajectory, 0.1);
  EXPECT_LT(c.largest_height_error, kDepthTolerance);
  // At 2 m/s the drag starts as a step of γ v0² / m ≈ 17 m/s², which 1600 Hz samples place
  // only to within a sample: ½ · 17 m/s² · 0.625 ms ≈ 5 mm/s on top of the 3 mm/s.
  EXPECT_LT(c.largest_speed_error, kSpeedTolerance + 5.5e-3);
}

TEST(ImuRoundTrip, GyroscopePlacementRefinedByCorrelation) {
  TempDir dir;
  const io::Trajectory truth = imu::synthesize_drop_record({});
  const imu::SensorModel sensor;
  const imu::ImuRun run = run_chain(dir, truth, sensor, imu::MetaWearLayout::metabase_ios);
  const imu::StreamAlignment& a = run.record.alignment;
  EXPECT_TRUE(a.refined_by_correlation);
  // Both streams start on logger ticks; the correlation must land within a fifth of a sample.
  EXPECT_NEAR(a.gyroscope_start, sensor.gyroscope_delay, 0.2 * kSample);
  EXPECT_GT(a.accelerometer_rows_outside_gyroscope, 0u);  // the gyroscope stops earlier
}

}  // namespace
}  // namespace gdrag::test
