// A calibration end to end with a runner of known response (calibration_files.hpp): it finds
// the parameter, reuses beds, resumes to the same result, and refuses to mix runs.
#include "gdrag/calibration/calibration_run.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "calibration_files.hpp"

namespace gdrag::calibration {
namespace {

using ::testing::HasSubstr;

CalibrationOptions options_for(const std::filesystem::path& out) {
  CalibrationOptions o;
  o.out_dir = out;
  o.threads = 1;
  return o;
}

// C_gd = 0.9 + 0.6 μ: the target 1.272 ± 0.01 is μ = 0.62 ± 0.017, where no point of the
// initial design lies (μ = 0.55, 0.375, 0.725).
TEST(Calibration, FindsTheParameterOfAKnownResponse) {
  test::TempDir dir;
  const CalibrationSpec spec = test_support::write_calibration(dir);
  test_support::KnownResponseRunner runner;
  std::ostringstream log;
  const CalibrationResult result = run_calibration(spec, options_for(dir / "out"), runner, log);
  ASSERT_TRUE(result.best) << log.str();
  const ParameterSet& best = result.sets[*result.best];
  EXPECT_TRUE(best.meets_targets) << log.str();
  EXPECT_NEAR(best.values[0], 0.62, 0.017);
  EXPECT_THAT(result.stopped_because, HasSubstr("meets every target"));
  EXPECT_LT(result.sets.size(), 12U);   // before the budget
  EXPECT_EQ(runner.beds, runner.runs);  // μ shapes the bed: one bed per set
  const io::Json j = io::read_json(dir / "out" / "calibration.json");
  EXPECT_NEAR(j["best"]["materials[0].friction"].get<double>(), 0.62, 0.017);
  ASSERT_TRUE(j["region"].is_object());
  EXPECT_LE(j["region"]["low"]["materials[0].friction"].get<double>(), 0.62);
  EXPECT_GE(j["region"]["high"]["materials[0].friction"].get<double>(), 0.62);
  EXPECT_EQ(j["runs"].size(), result.sets.size());
  EXPECT_EQ(j["runs"][0]["runs"][0]["folder"], "runs/s000_g0_v1.50");
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "misfit.md"));
  const std::string calibrated = test::read_text(dir / "out" / "calibrated.toml");
  EXPECT_THAT(calibrated, HasSubstr("materials[0].friction="));
  EXPECT_THAT(calibrated, HasSubstr("[projectile]"));
}

// A run cut short stops the calibration; --resume continues it, and the result is the one an
// uninterrupted calibration gives, byte for byte.
TEST(Calibration, ResumesAStoppedCalibrationToTheSameResult) {
  test::TempDir dir;
  const CalibrationSpec spec = test_support::write_calibration(dir);
  std::ostringstream log;
  test_support::KnownResponseRunner whole;
  (void)run_calibration(spec, options_for(dir / "whole"), whole, log);

  test_support::KnownResponseRunner stopped;
  stopped.fail_run = "s003_g0_v1.50";
  EXPECT_THROW((void)run_calibration(spec, options_for(dir / "part"), stopped, log), UserError);
  const int before = stopped.runs;
  // Started again without --resume, it refuses to mix with what is there.
  EXPECT_THROW((void)run_calibration(spec, options_for(dir / "part"), stopped, log), UserError);
  CalibrationOptions resume = options_for(dir / "part");
  resume.resume = true;
  (void)run_calibration(spec, resume, stopped, log);
  EXPECT_EQ(stopped.runs, whole.runs);  // the finished runs were kept, not run again
  EXPECT_GT(before, 0);
  for (const char* file : {"calibration.json", "misfit.csv", "misfit.md", "calibrated.toml"})
    EXPECT_EQ(test::read_text(dir / "part" / file), test::read_text(dir / "whole" / file)) << file;

  // A report runs nothing and writes the same.
  CalibrationOptions report = options_for(dir / "report");
  report.report_only = true;
  report.archived = {dir / "whole" / "runs"};
  test_support::KnownResponseRunner idle;
  (void)run_calibration(spec, report, idle, log);
  EXPECT_EQ(idle.runs, 0);
  EXPECT_EQ(test::read_text(dir / "report" / "misfit.md"),
            test::read_text(dir / "whole" / "misfit.md"));
}

// An impact-only parameter (the launch speed here) reuses one bed for every set.
TEST(Calibration, ReusesTheBedWhenOnlyTheImpactChanges) {
  test::TempDir dir;
  const CalibrationSpec spec = test_support::write_calibration(dir, R"(
base = "impact.toml"
runs = 4
[[parameter]]
key = "projectile.mass"
range = [0.001, 0.004]
[[target]]
quantity = "cgd"
value = 5
error = 0.01
)");
  test_support::KnownResponseRunner runner;
  std::ostringstream log;
  const CalibrationResult result = run_calibration(spec, options_for(dir / "out"), runner, log);
  EXPECT_EQ(result.sets.size(), 4U);
  EXPECT_THAT(result.stopped_because, HasSubstr("budget"));
  EXPECT_EQ(runner.beds, 1);
  EXPECT_EQ(runner.runs, 4);
  EXPECT_FALSE(result.sets[*result.best].meets_targets);  // 5 is out of the response's reach
}

}  // namespace
}  // namespace gdrag::calibration
