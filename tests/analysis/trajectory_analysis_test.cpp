// The fit on synthetic trajectories from the exact drag law: parameters, onset, window, errors.
#include "gdrag/analysis/trajectory_analysis.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "gdrag/analysis/synthetic.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::analysis {
namespace {

// IMU-like noise of a reconstructed trajectory at 1600 Hz (*assumed* magnitudes: MetaWear
// accelerometer ≈ 0.01 g rms; speed and position from its integration).
SyntheticImpact imu_like(double gravity, double v0, std::uint64_t seed) {
  SyntheticImpact spec;
  spec.gravity = gravity;
  spec.v0 = v0;
  spec.gamma = gamma_from_cgd(1.2, spec.bulk_density, spec.diameter);
  spec.kappa = gravity > 0.0 ? 3.0 : 0.0;
  spec.noise = {2e-5, 0.005, 0.1};
  spec.seed = seed;
  return spec;
}

TEST(TrajectoryAnalysis, OnsetFallsOnTheEntrySample) {
  for (bool with_acceleration : {true, false}) {
    SyntheticImpact spec = imu_like(0.0, 1.0, 11);
    spec.with_acceleration = with_acceleration;
    const io::Trajectory t = synthesize_drag_trajectory(spec);
    const TrajectoryAnalysis a = analyze_trajectory(t, {}, "synthetic");
    const double entry = t.meta.extra["synthetic"]["entry_time"].get<double>();
    EXPECT_EQ(a.onset.method, with_acceleration ? "acceleration" : "velocity");
    // From the acceleration the jump is immediate; the speed deficit needs a few samples to grow
    // beyond 5σ, and the back-walk to 2σ recovers all but about 2 of them.
    EXPECT_NEAR(a.onset.time, entry, (with_acceleration ? 0.5 : 3.5) / spec.sample_rate);
  }
}

// A simulation's contact force is exactly zero before the first touch, then as spiky as the
// grains' collisions: here spikes ±30 times a light bed's drag, which hide its onset from a test
// of 5σ of the noise. The first non-zero force is the onset.
TEST(TrajectoryAnalysis, ASimulationsOnsetIsItsFirstContact) {
  SyntheticImpact spec = imu_like(0.0, 1.5, 3);
  spec.with_force = true;
  spec.noise = {0.0, 0.0, 0.0};
  io::Trajectory t = synthesize_drag_trajectory(spec);
  const double entry = t.meta.extra["synthetic"]["entry_time"].get<double>();
  std::size_t first = 0;
  while (t.samples[first].force.z() == 0.0) ++first;
  ASSERT_NEAR(t.samples[first].time, entry, 1.0 / spec.sample_rate);
  for (std::size_t i = first; i < t.samples.size(); ++i)
    t.samples[i].force.z() *= (i % 2 == 0) ? 31.0 : -29.0;
  const TrajectoryAnalysis a = analyze_trajectory(t, {}, "spiky");
  EXPECT_EQ(a.onset.method, "contact");
  EXPECT_EQ(a.onset.time, t.samples[first].time);
}

// With gravity the engine gives the contact force as the total less m g, and in free flight that
// leaves the round-off of m g: the committed 1 g runs hold −1.58e-18 N there. No contact can give
// a force that small; the onset is still the first contact, not the first sample after launch.
TEST(TrajectoryAnalysis, AOneGImpactsOnsetIsItsFirstContactNotTheRoundOffOfGravity) {
  SyntheticImpact spec = imu_like(9.81, 0.42, 5);
  spec.with_force = true;
  spec.noise = {0.0, 0.0, 0.0};
  io::Trajectory t = synthesize_drag_trajectory(spec);
  std::size_t first = 0;
  while (t.samples[first].force.z() == 0.0) ++first;
  ASSERT_GT(first, 2u);
  for (std::size_t i = 1; i < first; ++i) t.samples[i].force.z() = -1.5833889754901513e-18;
  const TrajectoryAnalysis a = analyze_trajectory(t, {}, "1 g");
  EXPECT_EQ(a.onset.method, "contact");
  EXPECT_EQ(a.onset.index, first);
  EXPECT_EQ(a.onset.time, t.samples[first].time);
  // A force beyond the round-off of m g (16 ε m g ≈ 5e-16 N) is a contact, however small.
  t.samples[first - 1].force.z() = 1e-12;
  EXPECT_EQ(analyze_trajectory(t, {}, "1 g").onset.index, first - 1);
}

// The committed 1 g runs of the paper's campaign: the fit's window opens at the first sample with
// a contact (0.8–1.2 ms after launch at 0.42 and 0.73 m/s), not at the second sample.
TEST(TrajectoryAnalysis, TheCommittedOneGRunsAreFittedFromTheirFirstContact) {
  const std::filesystem::path runs =
      std::filesystem::path(GDRAG_SOURCE_DIR) / "docs" / "paper-campaign" / "runs";
  for (const char* run : {"P9270_g1_v0.42", "P9270_g1_v0.73", "P9230_g1_v0.42", "P9230_g1_v0.73"}) {
    const io::Trajectory t = io::read_trajectory(runs / run / "trajectory.csv");
    std::size_t first = 0;
    // Any force above a micronewton is a grain's: the first contacts there push with ≈ 0.02 N.
    while (std::abs(t.samples[first].force.z()) < 1e-6) ++first;
    ASSERT_GT(first, 1u) << run;
    const TrajectoryAnalysis a = analyze_trajectory(t, {}, run);
    EXPECT_EQ(a.onset.method, "contact") << run;
    EXPECT_EQ(a.onset.index, first) << run;
    EXPECT_GE(a.onset.time, 0.0008) << run;
    EXPECT_EQ(a.window.first, first) << run;
  }
}

TEST(TrajectoryAnalysis, WindowEndsAtRestOrAboveTheFloor) {
  SyntheticImpact stopping = imu_like(9.81, 1.0, 5);
  stopping.kappa = 6.0;  // stops near 4 cm, well above the floor
  const TrajectoryAnalysis a = analyze_trajectory(synthesize_drag_trajectory(stopping), {}, "s");
  EXPECT_EQ(a.window.end_reason, "rest");
  const TrajectoryAnalysis b =
      analyze_trajectory(synthesize_drag_trajectory(imu_like(0.0, 1.5, 5)), {}, "s");
  EXPECT_EQ(b.window.end_reason, "floor");
  // Leading point d/2 above the floor: depth ≤ 0.15 − 0.016 m.
  EXPECT_LE(b.window.depth[b.window.indices.back()], 0.15 - 0.016 + 1e-4);
}

TEST(TrajectoryAnalysis, VelocityOnlyAndPositionOnlyRecordsGiveTheSameGamma) {
  SyntheticImpact spec = imu_like(0.0, 1.2, 3);
  spec.noise = {};
  const double truth = spec.gamma;
  for (int variant = 0; variant < 2; ++variant) {
    spec.with_acceleration = false;
    spec.with_velocity = variant == 0;
    const TrajectoryAnalysis a = analyze_trajectory(synthesize_drag_trajectory(spec), {}, "s");
    // Noise-free: central differences of z(t) at 1600 Hz err by ~h²/6 v''' → 1e-4 relative.
    EXPECT_NEAR(a.fit.gamma, truth, (variant == 0 ? 1e-7 : 2e-3) * truth);
  }
}

TEST(TrajectoryAnalysis, ProfileOfAConstantDragIsFlatAndWarnsNothing) {
  const TrajectoryAnalysis a =
      analyze_trajectory(synthesize_drag_trajectory(imu_like(0.0, 1.5, 9)), {}, "s");
  ASSERT_GE(a.profile.bins.size(), 3u);
  for (const ProfileBin& bin : a.profile.bins) EXPECT_NEAR(bin.cgd, 1.2, 5 * bin.cgd_err);
  EXPECT_FALSE(a.profile.curvature_warning);
}

TEST(TrajectoryAnalysis, DepthDependentDragRaisesTheCurvatureWarning) {
  // Splice two laws: high drag at entry and near the floor, low mid-bed (as in a LIGGGHTS run).
  SyntheticImpact spec = imu_like(0.0, 2.0, 2);
  io::Trajectory t = synthesize_drag_trajectory(spec);
  const double m = spec.mass, dt = 1.0 / spec.sample_rate, entry = 0.02;
  double v = spec.v0, z = 0.0;
  for (io::TrajectorySample& s : t.samples) {
    if (s.time < entry - 1e-12) continue;
    const double cgd = z < 0.04 ? 2.3 : (z < 0.09 ? 1.2 : 3.2);
    const double a = -gamma_from_cgd(cgd, spec.bulk_density, spec.diameter) * v * v / m;
    s.position.z() = spec.surface_z + spec.diameter / 2 - z;
    s.velocity.z() = -v;
    s.acceleration.z() = -a;
    z += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
  const TrajectoryAnalysis a = analyze_trajectory(t, {}, "spliced");
  ASSERT_TRUE(a.profile.curvature_warning);
  EXPECT_GT(a.profile.bins.front().cgd, 2.0);
  EXPECT_GT(a.profile.bins.back().cgd, 2.5);
}

TEST(TrajectoryAnalysis, OverridesWinOverTheSidecar) {
  io::Trajectory t = synthesize_drag_trajectory(imu_like(0.0, 1.2, 4));
  AnalysisOptions options;
  options.overrides.bulk_density = 60.0;  // twice the sidecar's: C_gd halves
  const TrajectoryAnalysis a = analyze_trajectory(t, options, "s");
  EXPECT_NEAR(a.cgd, 0.6, 0.02);  // 0.02: a few σ of the fit's C_gd error (≈ 0.003)
}

TEST(TrajectoryAnalysis, MissingOrZeroInputsAreUserErrors) {
  io::Trajectory t = synthesize_drag_trajectory(imu_like(0.0, 1.2, 4));
  t.meta.bulk_density = 0.0;
  EXPECT_THROW(analyze_trajectory(t, {}, "s"), UserError);
  t.meta.bulk_density.reset();
  EXPECT_THROW(analyze_trajectory(t, {}, "s"), UserError);
}

// Coverage of the reported 1σ and 2σ errors of γ over `trials` seeded synthetic impacts.
std::pair<int, int> coverage(double gravity, int trials) {
  int within1 = 0, within2 = 0;
  std::mt19937_64 speeds(42);
  std::uniform_real_distribution<double> v0(0.8, 2.2);
  for (int trial = 0; trial < trials; ++trial) {
    const SyntheticImpact spec = imu_like(gravity, v0(speeds), 1000 + trial);
    const TrajectoryAnalysis a = analyze_trajectory(synthesize_drag_trajectory(spec), {}, "s");
    const double pull = std::abs(a.fit.gamma - spec.gamma) / a.fit.gamma_err;
    within1 += pull <= 1.0 ? 1 : 0;
    within2 += pull <= 2.0 ? 1 : 0;
  }
  return {within1, within2};
}

// For n = 200 independent trials the counts are binomial: 1σ: mean 136.5, sd 6.6; 2σ: mean
// 190.9, sd 3.0. The test accepts ±3 sd: [117, 156] and [182, 200]. Errors wrong by 20 % move the
// 1σ count by ≈ 20 and fail.
TEST(TrajectoryAnalysis, GammaErrorsCoverTheTruthInMicrogravity) {
  const auto [within1, within2] = coverage(0.0, 200);
  RecordProperty("within_1sigma", within1);
  RecordProperty("within_2sigma", within2);
  EXPECT_GE(within1, 117);
  EXPECT_LE(within1, 156);
  EXPECT_GE(within2, 182);
}

// The same at 1 g with κ free (n = 100: 1σ mean 68.3, sd 4.7 → [54, 82]; 2σ mean 95.4, sd 2.1
// → at least 89).
TEST(TrajectoryAnalysis, GammaErrorsCoverTheTruthAtOneG) {
  const auto [within1, within2] = coverage(9.81, 100);
  RecordProperty("within_1sigma", within1);
  RecordProperty("within_2sigma", within2);
  EXPECT_GE(within1, 54);
  EXPECT_LE(within1, 82);
  EXPECT_GE(within2, 89);
}

}  // namespace
}  // namespace gdrag::analysis
