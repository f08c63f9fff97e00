// `gdrag calibrate` end to end on the engine: an impact into a small bed at a known friction
// coefficient is fitted (`gdrag fit`), and the calibration, told only that fit, finds the
// coefficient again.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calibration_files.hpp"

namespace gdrag::calibration {
namespace {

using ::testing::HasSubstr;

// 4,000 grains in a 35 mm cylinder, each set's bed deposited and settled at its own μ. Measured
// on this bed (each μ its own bed, 2026-12-24): C_gd = 2.47, 2.84, 2.95, 3.32, 3.35, 3.40, 3.23,
// 3.73 at μ = 0.1, 0.15, 0.2, 0.22, 0.25, 0.28, 0.3, 0.35, a slope of 4.5 per unit μ with a
// scatter of 0.15 about it: the beds' random structure, ten times the fits' errors. Above
// μ = 0.4 the scatter outgrows the trend (3.95–5.15 for μ in 0.47–0.68). So the truth is
// μ = 0.28, away from the initial design's 0.35, 0.2 and 0.5; the target's error is that scatter
// (0.15); and the calibration must find μ within 0.07: twice the 0.033 the scatter allows
// through the slope.
constexpr int kRecoveryGrains = 4000;
constexpr double kRecoveryRadius = 0.035;
constexpr double kTruth = 0.28;
constexpr double kRecoveryTolerance = 0.07;

TEST(FrictionRecovery, ACalibrationFindsTheFrictionThatMadeItsTarget) {
#ifdef GDRAG_SANITIZED
  GTEST_SKIP() << "eight beds and impacts: ten minutes under the sanitizers; the release suite "
                  "runs it";
#endif
  test::TempDir dir;
  test::write_text(dir / "impact.toml",
                   test_support::small_impact(kRecoveryGrains, kRecoveryRadius));
  const std::string gdrag = GDRAG_BINARY;
  const test::CommandResult truth = test::run_shell(
      gdrag + " run " + (dir / "impact.toml").string() + " --out " + (dir / "truth").string() +
      " --threads 1 --set materials[0].friction=" + std::to_string(kTruth));
  ASSERT_EQ(truth.exit_code, 0) << truth.output;
  const test::CommandResult fit = test::run_shell("cd " + (dir / "truth").string() + " && " +
                                                  gdrag + " fit trajectory.csv --out FIT.json");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  test::write_text(dir / "calibration.toml", R"(
base = "impact.toml"
runs = 7
threads = 1
initial_sets = 3
[[parameter]]
key = "materials[0].friction"
range = [0.05, 0.65]
[[target]]
quantity = "cgd"
fit = "truth/FIT.json"
error = 0.15  # the scatter between beds of this size (above)
v0 = 1.5  # the truth's launch speed (the fit's v0 is the speed it fits at the onset)
)");
  const test::CommandResult run =
      test::run_shell(gdrag + " calibrate " + (dir / "calibration.toml").string() + " --out " +
                      (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const io::Json j = io::read_json(dir / "out" / "calibration.json");
  const double best = j["best"]["materials[0].friction"].get<double>();
  EXPECT_NEAR(best, kTruth, kRecoveryTolerance) << run.output;
  ASSERT_TRUE(j["region"].is_object()) << run.output;
  ASSERT_GT(j["region"]["points"].get<int>(), 0) << run.output;
  // The region reaches the truth within the tolerance: one run's scatter (1.6 σ at μ = 0.2804)
  // can pull the surrogate's mean beside the truth itself.
  EXPECT_LE(j["region"]["low"]["materials[0].friction"].get<double>(), kTruth + kRecoveryTolerance)
      << run.output;
  EXPECT_GE(j["region"]["high"]["materials[0].friction"].get<double>(), kTruth - kRecoveryTolerance)
      << run.output;
  EXPECT_THAT(run.output, HasSubstr("best: set"));
}

}  // namespace
}  // namespace gdrag::calibration
