// End to end through the `gdrag` binary: fit, predict, summarize, and their bad inputs.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/analysis/synthetic.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/io/trajectory.hpp"
#include "support/test_support.hpp"

namespace gdrag::analysis {
namespace {

using ::testing::HasSubstr;

std::filesystem::path write_impact(const test::TempDir& dir, double v0 = 1.2) {
  SyntheticImpact spec;
  spec.v0 = v0;
  spec.gamma = gamma_from_cgd(1.2, spec.bulk_density, spec.diameter);
  spec.noise = {1e-5, 0.003, 0.05};
  const auto csv = dir / "traj.csv";
  io::write_trajectory(csv, synthesize_drag_trajectory(spec));
  return csv;
}

TEST(FitCommand, WritesTheRequiredKeys) {
  test::TempDir dir;
  const auto csv = write_impact(dir);
  const auto result = test::run_gdrag(
      fmt::format("fit {} --out {} --bootstrap 50", csv.string(), (dir / "fit.json").string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("C_gd = 1.2"));
  const io::Json json = io::read_json(dir / "fit.json");
  for (const char* key :
       {"gamma", "gamma_err", "kappa", "kappa_err", "cgd", "cgd_err", "v0", "onset_time"})
    EXPECT_TRUE(json.contains(key) && json[key].is_number()) << key;
  EXPECT_NEAR(json["cgd"].get<double>(), 1.2, 4 * json["cgd_err"].get<double>());
  EXPECT_TRUE(json["bootstrap"].is_object());
  EXPECT_EQ(json["source"], "traj.csv");  // as seen from FIT.json's folder, not absolute
}

TEST(FitCommand, CommandLineWinsOverTheSidecar) {
  test::TempDir dir;
  const auto csv = write_impact(dir);
  const auto result = test::run_gdrag(
      fmt::format("fit {} --bulk-density 60 --out {}", csv.string(), (dir / "fit.json").string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NEAR(io::read_json(dir / "fit.json")["cgd"].get<double>(), 0.6, 0.02);
}

// --kappa holds κ at any gravity (here at g = 0, where it would be held at 0) and says so.
TEST(FitCommand, HoldsAGivenKappaAndSaysSo) {
  test::TempDir dir;
  const auto csv = write_impact(dir);
  const auto result = test::run_gdrag(
      fmt::format("fit {} --kappa 0.05 --out {}", csv.string(), (dir / "fit.json").string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("kappa = 0.05 ± 0 N/m (held: --kappa)"));
  const io::Json json = io::read_json(dir / "fit.json");
  EXPECT_EQ(json["kappa"], 0.05);
  EXPECT_EQ(json["kappa_held"], true);
  EXPECT_EQ(json["kappa_fitted"], false);
  // The synthetic impact has no depth term: holding one takes drag from γ.
  EXPECT_LT(json["cgd"].get<double>(), 1.2 - 4 * json["cgd_err"].get<double>());
  const auto both = test::run_gdrag(fmt::format("fit {} --kappa 0.05 --free-kappa", csv.string()));
  EXPECT_NE(both.exit_code, 0);
  EXPECT_THAT(both.output, HasSubstr("excludes"));
}

struct BadInput {
  const char* name;
  std::string csv;        // empty: a valid synthetic trajectory
  std::string arguments;  // after the file
  const char* message;
};

TEST(FitCommand, BadInputGetsAClearMessageAndExitCodeOne) {
  const std::vector<BadInput> cases = {
      {"missing columns", "time,x,y\n0,0,0\n0.1,0,0\n",
       "--mass 0.016 --diameter 0.032 "
       "--bulk-density 30 --gravity 0",
       "the columns x,y,z go together"},
      {"NaN", "time,x,y,z\n0,0,0,1\n0.1,0,0,nan\n", "", "not finite"},
      {"too few points", "", "--depth-range 0.0 0.001", "too few points in the analysis window"},
      {"never reaches the bed", "", "--onset 0 --depth-range 0.2 0.3", "too few points"},
      {"bulk density zero", "", "--bulk-density 0", "bulk_density must be positive"},
  };
  for (const BadInput& c : cases) {
    test::TempDir dir;
    std::filesystem::path csv = dir / "traj.csv";
    if (c.csv.empty())
      csv = write_impact(dir);
    else
      test::write_text(csv, c.csv);
    const auto result = test::run_gdrag(fmt::format("fit {} {}", csv.string(), c.arguments));
    EXPECT_EQ(result.exit_code, 1) << c.name << ": " << result.output;
    EXPECT_THAT(result.output, HasSubstr("gdrag: error: ")) << c.name;
    EXPECT_THAT(result.output, HasSubstr(c.message)) << c.name;
  }
}

TEST(FitCommand, FreeFlightOnlyNeverReachesTheBed) {
  test::TempDir dir;
  std::string csv = "time,x,y,z,vx,vy,vz,ax,ay,az\n";
  for (int k = 0; k < 200; ++k)  // free fall at 1 g, no drag
    csv += fmt::format("{},0,0,{},0,0,{},0,0,-9.81\n", k / 1600.0,
                       1.0 - 0.5 * 9.81 * k * k / 2.56e6, -9.81 * k / 1600.0);
  test::write_text(dir / "free.csv", csv);
  const auto result = test::run_gdrag(
      fmt::format("fit {} --mass 0.016 --diameter 0.032 --bulk-density 30 --gravity 9.81",
                  (dir / "free.csv").string()));
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("never reaches the bed"));
}

TEST(PredictCommand, MicrogravityNeverStopsAndReachesTheDepthOnTime) {
  test::TempDir dir;
  const auto result = test::run_gdrag(fmt::format(
      "predict --gravity 0 --bulk-density 30 --diameter 0.032 --mass 0.01572 --v0 1 --depth 0.1 "
      "--out {}",
      (dir / "p.csv").string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("never stops"));
  // t(z) = (m/(γ v0)) (exp(γ z/m) − 1) with γ = 1.2 · 30 · π 0.032²/4.
  const double gamma = 1.2 * 30 * 3.14159265358979 * 0.032 * 0.032 / 4, m = 0.01572;
  const double expected = m / gamma * (std::exp(gamma * 0.1 / m) - 1.0);
  EXPECT_THAT(result.output, HasSubstr(fmt::format("after {:.5g} s", expected)));
  EXPECT_TRUE(std::filesystem::exists(dir / "p.csv"));
}

TEST(PredictCommand, GravityNeedsKappaAndThenStops) {
  const std::string base =
      "predict --gravity 9.81 --bulk-density 30 --diameter 0.032 --mass 0.01572 --v0 1";
  const auto missing = test::run_gdrag(base);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, HasSubstr("--kappa is needed"));
  const auto result = test::run_gdrag(base + " --kappa 3");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("stops at depth"));
  EXPECT_THAT(result.output, HasSubstr("C_gd = 3.4"));  // 2.1/1 + 1.3
}

// The synthetic impact with only its z columns (time,z,vz,az), as a one-axis track gives it.
void keep_z_columns(const std::filesystem::path& csv) {
  const io::CsvTable table = io::CsvTable::read(csv);
  std::string text = "time,z,vz,az\n";
  const auto t = table.numbers("time"), z = table.numbers("z"), vz = table.numbers("vz"),
             az = table.numbers("az");
  for (std::size_t i = 0; i < t.size(); ++i)
    text += fmt::format("{},{},{},{}\n", t[i], z[i], vz[i], az[i]);
  test::write_text(csv, text);
}

TEST(FitCommand, ATrajectoryAlongZAloneFitsAndSummarizesAsTheFullOne) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "full");
  std::filesystem::create_directories(dir / "z");
  const auto full = write_impact(dir);
  std::filesystem::copy_file(full, dir / "full/trajectory.csv");
  std::filesystem::copy_file(io::sidecar_path(full), dir / "full/trajectory.json");
  std::filesystem::copy_file(full, dir / "z/trajectory.csv");
  std::filesystem::copy_file(io::sidecar_path(full), dir / "z/trajectory.json");
  keep_z_columns(dir / "z/trajectory.csv");  // the synthetic motion is along z: x = y = 0
  for (const char* run : {"full", "z"}) {
    const auto r = test::run_gdrag(
        fmt::format("fit {0}/trajectory.csv --out {0}/FIT.json", (dir / run).string()));
    ASSERT_EQ(r.exit_code, 0) << run << ": " << r.output;
  }
  EXPECT_DOUBLE_EQ(io::read_json(dir / "z/FIT.json")["cgd"].get<double>(),
                   io::read_json(dir / "full/FIT.json")["cgd"].get<double>());
  const auto r = test::run_gdrag(
      fmt::format("summarize {0}/full {0}/z --no-figures --out {0}/s", dir.path().string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const io::CsvTable summary = io::CsvTable::read(dir / "s/summary.csv");
  ASSERT_EQ(summary.rows(), 2u);
  EXPECT_EQ(summary.numbers("cgd")[0], summary.numbers("cgd")[1]);
}

TEST(FitCommand, AWriteThatFailsNamesTheFileAndLeavesNothingBehind) {
  test::TempDir dir;
  const auto csv = write_impact(dir);
  std::filesystem::create_directories(dir / "out");
  // A 2 KiB file-size limit: FIT.json (over 3 KiB) fails part-way, while the 1 KiB file that
  // LLVM's OpenMP runtime writes at start-up (in a clang build) still fits.
  const auto written = test::run_with_file_size_limit(
      2048, fmt::format("{} fit {} --out {}", GDRAG_BINARY, csv.string(),
                        (dir / "out" / "FIT.json").string()));
  const std::string& output = written.output;
  ASSERT_NE(written.exit_code, -1) << "killed: " << output;
  EXPECT_EQ(written.exit_code, 1) << output;
  EXPECT_THAT(output, HasSubstr("writing '" + (dir / "out" / "FIT.json").string() + "' failed"));
  EXPECT_TRUE(std::filesystem::is_empty(dir / "out"));  // no FIT.json, no temporary file

  // A folder that is a file: one line naming the file.
  test::write_text(dir / "plain", "");
  const auto r = test::run_gdrag(
      fmt::format("fit {} --out {}", csv.string(), (dir / "plain" / "FIT.json").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("cannot write '" + (dir / "plain" / "FIT.json").string() +
                                  "': Not a directory"));
}

TEST(SummarizeCommand, RejectsAFolderWithoutATrajectory) {
  test::TempDir dir;
  const auto result =
      test::run_gdrag(fmt::format("summarize {} --no-figures", dir.path().string()));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.output, HasSubstr("no trajectory.csv"));
}

}  // namespace
}  // namespace gdrag::analysis
