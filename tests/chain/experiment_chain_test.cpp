// The experiment chain end to end, as a user runs it: sensor files → `gdrag imu` → `gdrag fit`,
// with γ known. (a) the generated drop-tower / lab record; (b) a simulation-like impact (it
// starts moving above the bed and ends at the floor) wrapped by `synth-imu --wrap-still` in the
// experiment's still, launch and free-flight periods.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "gdrag/analysis/synthetic.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/io/trajectory.hpp"
#include "support/test_support.hpp"

namespace gdrag::test {
namespace {

// IMU files in DIR/raw → DIR/imu → DIR/fit.json; returns the fitted γ. The onset is the IMU's
// detected impact (phases.json): the fit's own detection would find the launch push first.
// The depth range keeps clear of the stop at the floor (at ≥ 0.134 m), which is no drag.
double reconstruct_and_fit(const TempDir& dir, double bulk_density, const std::string& extra) {
  const std::string d = dir.path().string();
  auto r = run_gdrag(
      fmt::format("imu --acc {0}/raw/accelerometer.csv --gyro {0}/raw/gyroscope.csv --out {0}/imu "
                  "--mass 0.01572 --diameter 0.032 --bulk-density {1} {2}",
                  d, bulk_density, extra));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const double impact = io::read_json(dir / "imu/phases.json").at("impact").get<double>();
  r =
      run_gdrag(fmt::format("fit {0}/imu/trajectory.csv --onset {1} --depth-range 0 0.12 "
                            "--out {0}/fit.json",
                            d, impact));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return io::read_json(dir / "fit.json").at("gamma").get<double>();
}

TEST(ExperimentChain, DropRecordToFitRecoversGamma) {
  for (const char* lab : {"", "--lab"}) {
    TempDir dir;
    const auto r = run_gdrag(
        fmt::format("synth-imu --drop-record {} --v0 1.5 --bulk-density 70 --seed 4 --out {}/raw",
                    lab, dir.path().string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const io::Trajectory truth = io::read_trajectory(dir / "raw/truth.csv");
    const double gamma = truth.meta.extra.at("drag").get<double>();
    // 1 %: the bound for the whole chain.
    EXPECT_NEAR(reconstruct_and_fit(dir, 70, ""), gamma, 0.01 * gamma) << (*lab ? lab : "drop");
  }
}

// Like the engine's trajectory.csv: 20 ms of flight above the bed, the drag law with C_gd as in
// the paper, tumbling about a tilted axis, until it touches the floor (still moving) or rests.
io::Trajectory simulated_impact(double gravity, double v0) {
  analysis::SyntheticImpact spec;
  spec.gravity = gravity;
  spec.v0 = v0;
  spec.bulk_density = 70.0;
  spec.gamma = analysis::gamma_from_cgd(gravity > 0 ? 2.1 / v0 + 1.3 : 1.2, spec.bulk_density,
                                        spec.diameter);
  spec.sample_rate = 10000.0;
  spec.with_force = true;
  spec.with_rotation = true;
  spec.spin.per_metre = 20.0;
  spec.spin.axis = Vec3(1.0, 0.5, 0.2);
  spec.spin.initial = Quat(Eigen::AngleAxisd(0.7, Vec3(0.3, 1.0, 0.0).normalized()));
  return analysis::synthesize_drag_trajectory(spec);
}

TEST(ExperimentChain, SimulatedImpactWrappedInALaunchToFitRecoversGamma) {
  for (const double gravity : {0.0, 9.81}) {
    TempDir dir;
    const io::Trajectory simulated = simulated_impact(gravity, 1.5);
    std::filesystem::create_directories(dir / "sim");
    io::write_trajectory(dir / "sim/trajectory.csv", simulated);
    const auto r = run_gdrag(
        fmt::format("synth-imu {0}/sim/trajectory.csv --wrap-still 0.3 --seed 2 --out {0}/raw",
                    dir.path().string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double gamma = simulated.meta.extra.at("synthetic").at("gamma").get<double>();
    const std::string lab = gravity > 0 ? fmt::format("--lab-gravity {}", gravity) : "";
    // 1 %: the bound for the whole chain.
    EXPECT_NEAR(reconstruct_and_fit(dir, 70, lab), gamma, 0.01 * gamma) << "g = " << gravity;
  }
}

TEST(ExperimentChain, WrapRefusesWhatItCannotWrap) {
  TempDir dir;
  io::Trajectory still = simulated_impact(0.0, 1.5);
  still.fields.acceleration = false;
  still.fields.velocity = false;
  io::write_trajectory(dir / "bare.csv", still);
  auto r = run_gdrag(
      fmt::format("synth-imu {0}/bare.csv --wrap-still 0.3 --out {0}/raw", dir.path().string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, ::testing::HasSubstr("needs velocity"));
  r = run_gdrag(
      fmt::format("synth-imu --drop-record --wrap-still 0.3 --out {}/raw", dir.path().string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, ::testing::HasSubstr("--wrap-still wraps a trajectory file"));
}

}  // namespace
}  // namespace gdrag::test
