// End to end through the `gdrag` binary: synthetic frames with known truth, then the tracker.
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "gdrag/io/csv.hpp"
#include "gdrag/io/trajectory.hpp"
#include "support/test_support.hpp"

using namespace gdrag;
using ::testing::HasSubstr;

namespace {

constexpr double kScale = 2000;    // px/m: the 16 mm radius is 32 px
constexpr double kRadius = 0.016;  // m
constexpr double kFps = 1000;
constexpr double kOriginX = 100, kOriginY = 140;  // px; the bed surface z = 0 is row 140

// A sphere falling at 1.5 m/s onto the bed surface at z = 0, then slowed by a quadratic drag.
void write_impact(const std::filesystem::path& csv, double duration) {
  io::Trajectory trajectory;
  trajectory.fields = {false, false, false, false, false};
  double z = 0.05, v = -1.5, x = -0.005;
  constexpr double dt = 1e-4;
  for (int i = 0; i * dt <= duration + 1e-12; ++i) {
    io::TrajectorySample sample;
    sample.time = i * dt;
    sample.position = Vec3(x, 0, z);
    trajectory.samples.push_back(sample);
    v += (-9.81 + (z < 0 ? 60 * v * v : 0.0)) * dt;
    z += v * dt;
    x += 0.2 * dt;
  }
  trajectory.meta.diameter = 2 * kRadius;
  trajectory.meta.surface_z = 0.0;
  io::write_trajectory(csv, trajectory);
}

std::string synth_args(const test::TempDir& dir) {
  return fmt::format("synth-frames {} --out {} --fps {} --scale {} --size 200,260 --origin {},{}",
                     (dir / "traj.csv").string(), (dir / "frames").string(), kFps, kScale, kOriginX,
                     kOriginY);
}

std::string track_args(const std::filesystem::path& frames, const test::TempDir& dir) {
  return fmt::format(
      "track {} --out {} --fps {} --scale {} --radius {} --origin {},{} --surface-y {}",
      frames.string(), (dir / "track").string(), kFps, kScale, kRadius, kOriginX, kOriginY,
      kOriginY);
}

// traj.csv and its frames in DIR/frames.
void synthesise(const test::TempDir& dir, double duration) {
  write_impact(dir / "traj.csv", duration);
  const auto synth = test::run_gdrag(synth_args(dir));
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
}

struct Errors {
  double in_flight_rms = 0;
  double buried_max = 0;  // centre below the surface
  int in_flight = 0;
  int buried = 0;
};

// The tracked centres against truth.csv, in flight (whole sphere above the surface) and buried.
Errors compare(const std::filesystem::path& truth_csv, const std::filesystem::path& positions_csv) {
  const io::CsvTable truth = io::CsvTable::read(truth_csv);
  std::map<long, cv::Point2d> true_centre;
  for (std::size_t r = 0; r < truth.rows(); ++r) {
    true_centre[std::lround(truth.number(r, 0))] = {truth.number(r, 2), truth.number(r, 3)};
  }
  const io::CsvTable positions = io::CsvTable::read(positions_csv);
  Errors errors;
  for (std::size_t r = 0; r < positions.rows(); ++r) {
    const cv::Point2d truth_px = true_centre.at(std::lround(positions.number(r, 0)));
    const double error =
        cv::norm(cv::Point2d(positions.number(r, 2), positions.number(r, 3)) - truth_px);
    if (truth_px.y + kRadius * kScale < kOriginY) {
      errors.in_flight_rms += error * error;
      ++errors.in_flight;
    } else if (truth_px.y > kOriginY) {
      errors.buried_max = std::max(errors.buried_max, error);
      ++errors.buried;
    }
  }
  errors.in_flight_rms = std::sqrt(errors.in_flight_rms / errors.in_flight);
  return errors;
}

}  // namespace

TEST(Track, SyntheticImpactIsTrackedInFlightAndHalfBuried) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(synthesise(dir, 0.045));
  const auto track = test::run_gdrag(track_args(dir / "frames", dir));
  ASSERT_EQ(track.exit_code, 0) << track.output;

  const io::CsvTable positions = io::CsvTable::read(dir / "track/positions.csv");
  EXPECT_EQ(positions.header(),
            (std::vector<std::string>{"frame", "time", "x_px", "y_px", "radius_px", "score"}));
  const Errors errors = compare(dir / "frames/truth.csv", dir / "track/positions.csv");
  EXPECT_GE(errors.in_flight, 20);
  EXPECT_LT(errors.in_flight_rms, 0.2);  // the requirement; measured 0.07 px
  // Down to 0.75 R below the surface (score ≥ 0.2); measured ≤ 0.13 px (docs/vision.md).
  EXPECT_GE(errors.buried, 8);
  EXPECT_LT(errors.buried_max, 0.2);

  // The trajectory: metres, z up, origin at --origin, the surface row as surface_z.
  const io::Trajectory trajectory = io::read_trajectory(dir / "track/trajectory.csv");
  ASSERT_EQ(trajectory.samples.size(), positions.rows());
  EXPECT_DOUBLE_EQ(trajectory.samples[3].time, positions.number(3, 1));
  EXPECT_DOUBLE_EQ(trajectory.samples[3].time, positions.number(3, 0) / kFps);
  EXPECT_NEAR(trajectory.samples[3].position.z(), (kOriginY - positions.number(3, 3)) / kScale,
              1e-12);
  // Frame 3 against the simulated trajectory at t = 3 ms: within 0.2 px, as above.
  ASSERT_EQ(positions.number(3, 0), 3);
  const Vec3 simulated = io::read_trajectory(dir / "traj.csv").samples[30].position;
  EXPECT_NEAR(trajectory.samples[3].position.x(), simulated.x(), 0.2 / kScale);
  EXPECT_NEAR(trajectory.samples[3].position.z(), simulated.z(), 0.2 / kScale);
  EXPECT_DOUBLE_EQ(*trajectory.meta.surface_z, 0.0);
  EXPECT_DOUBLE_EQ(*trajectory.meta.diameter, 2 * kRadius);
  EXPECT_EQ(trajectory.meta.extra["source"], "camera track");
  EXPECT_TRUE(std::filesystem::exists(dir / "track/overlay.png"));
}

TEST(Track, MissingFrameIsLeftOutAndListed) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(synthesise(dir, 0.012));
  std::filesystem::remove(dir / "frames/frame_000005.png");
  const auto track = test::run_gdrag(track_args(dir / "frames", dir));
  ASSERT_EQ(track.exit_code, 0) << track.output;
  EXPECT_THAT(track.output, HasSubstr("missing from the numbering (left out): 5"));
  const io::Trajectory trajectory = io::read_trajectory(dir / "track/trajectory.csv");
  EXPECT_EQ(trajectory.samples.size(), 12u);
  EXPECT_EQ(trajectory.meta.extra["missing_frames"], io::Json::array({5}));
  EXPECT_DOUBLE_EQ(trajectory.samples[5].time, 6 / kFps);  // times follow the frame numbers
}

TEST(Track, DamagedImageIsAClearError) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(synthesise(dir, 0.005));
  test::write_text(dir / "frames/frame_000003.png", "garbage");
  const auto track = test::run_gdrag(track_args(dir / "frames", dir));
  EXPECT_EQ(track.exit_code, 1);
  EXPECT_THAT(track.output, HasSubstr("frame_000003.png' (frame 3): damaged or not an image"));
}

TEST(Track, NoSphereInAnyFrameIsAClearError) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(synthesise(dir, 0.005));
  // A nominal radius of 20 mm (40 px) is outside Hough's ±10 % of the 32 px disk.
  const auto track =
      test::run_gdrag(fmt::format("track {} --out {} --fps 1000 --scale {} --radius 0.02",
                                  (dir / "frames").string(), (dir / "track").string(), kScale));
  EXPECT_EQ(track.exit_code, 1);
  EXPECT_THAT(track.output, HasSubstr("no sphere of radius 40.0 px (±10 %) found in any of the 6"));
}

TEST(Track, BadOptionsAreNamed) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(synthesise(dir, 0.002));
  const std::string frames = (dir / "frames").string();
  const auto zero_fps = test::run_gdrag(
      fmt::format("track {} --out {} --fps 0 --scale 2000 --radius 0.016", frames, frames));
  EXPECT_EQ(zero_fps.exit_code, 1);
  EXPECT_THAT(zero_fps.output, HasSubstr("--fps must be positive"));
  const auto tiny = test::run_gdrag(
      fmt::format("track {} --out {} --fps 1000 --scale 2 --radius 0.016", frames, frames));
  EXPECT_EQ(tiny.exit_code, 1);
  EXPECT_THAT(tiny.output, HasSubstr("only 0.03 px in radius"));
  // synth-frames needs the radius from the sidecar or --radius.
  std::filesystem::remove(dir / "traj.json");
  const auto no_radius = test::run_gdrag(synth_args(dir));
  EXPECT_EQ(no_radius.exit_code, 1);
  EXPECT_THAT(no_radius.output, HasSubstr("give the sphere's --radius"));
}

TEST(Track, VideoFileIsTracked) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(synthesise(dir, 0.012));
  const std::string video = (dir / "impact.avi").string();
  {
    cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps, {200, 260},
                           false);
    if (!writer.isOpened()) GTEST_SKIP() << "this OpenCV cannot write MJPG video";
    for (int k = 0; k <= 12; ++k) {
      writer.write(cv::imread((dir / fmt::format("frames/frame_{:06d}.png", k)).string(),
                              cv::IMREAD_GRAYSCALE));
    }
  }
  const auto track = test::run_gdrag(track_args(video, dir));
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const Errors errors = compare(dir / "frames/truth.csv", dir / "track/positions.csv");
  EXPECT_EQ(errors.in_flight, 13);
  EXPECT_LT(errors.in_flight_rms, 0.2);  // Motion-JPEG on top of the noise: measured 0.05 px
}
