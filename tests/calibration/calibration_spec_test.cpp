// The calibration file: what it reads, and every mistake named before any run starts.
#include "gdrag/calibration/calibration_spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calibration_files.hpp"

namespace gdrag::calibration {
namespace {

using ::testing::HasSubstr;

TEST(CalibrationSpec, ReadsParametersTargetsAndTheImpactsTheyNeed) {
  test::TempDir dir;
  const CalibrationSpec spec = test_support::write_calibration(dir, R"(
base = "impact.toml"
runs = 20

[set]
"simulation.rolling_model" = "epsd"

[[parameter]]
key = "materials[0].friction"
range = [0.3, 0.9]

[[parameter]]
key = "materials[0].rolling_friction"
range = [0, 0.3]

[[parameter]]
key = "projectile.v0"
range = [1, 2]

[[target]]
quantity = "cgd"
value = 1.22
error = 0.01

[[target]]
quantity = "stress_slope"
value = 1.12
error = 0.02

[[target]]
quantity = "kappa"
value = 5
error = 0.5
v0 = 0.42
gravity = 9.81
)");
  ASSERT_EQ(spec.parameters.size(), 3U);
  EXPECT_EQ(spec.parameters[1].key, "materials[0].rolling_friction");
  EXPECT_DOUBLE_EQ(spec.parameters[1].high, 0.3);
  EXPECT_TRUE(spec.parameters[0].shapes_bed);
  EXPECT_FALSE(spec.parameters[2].shapes_bed);  // the projectile's: the bed is reused
  ASSERT_EQ(spec.targets.size(), 3U);
  EXPECT_DOUBLE_EQ(spec.targets[0].v0, 1.5);  // the base's launch speed and gravity
  EXPECT_DOUBLE_EQ(spec.targets[0].gravity, 0.0);
  EXPECT_EQ(spec.initial_sets, 5);  // three parameters: d + 2
  const std::vector<std::pair<double, double>> impacts = impacts_per_set(spec);
  ASSERT_EQ(impacts.size(), 2U);  // cgd and the stress slope share one impact
  EXPECT_EQ(impacts[0], std::make_pair(0.42, 9.81));
  EXPECT_EQ(impacts[1], std::make_pair(1.5, 0.0));
  ASSERT_EQ(spec.common_overrides.size(), 1U);
}

TEST(CalibrationSpec, TakesATargetFromAMeasuredFit) {
  test::TempDir dir;
  io::write_json(dir / "FIT.json", {{"cgd", 1.19},
                                    {"cgd_err", 0.03},
                                    {"v0", 0.93},
                                    {"kappa_fitted", false},
                                    {"inputs", {{"gravity", 0.0}}}});
  const CalibrationSpec spec = test_support::write_calibration(dir, R"(
base = "impact.toml"
runs = 4
[[parameter]]
key = "materials[0].friction"
range = [0.3, 0.9]
[[target]]
quantity = "cgd"
fit = "FIT.json"
)");
  ASSERT_EQ(spec.targets.size(), 1U);
  EXPECT_DOUBLE_EQ(spec.targets[0].value, 1.19);
  EXPECT_DOUBLE_EQ(spec.targets[0].error, 0.03);
  EXPECT_DOUBLE_EQ(spec.targets[0].v0, 0.93);  // the experiment's, not the base's
  EXPECT_EQ(spec.targets[0].fit, dir / "FIT.json");
}

// Each mistake, with the words the message must hold: the entry and what is wrong.
TEST(CalibrationSpec, RefusesBadInputNamingTheEntry) {
  const std::string head = "base = \"impact.toml\"\nruns = 8\n";
  const std::string friction =
      "[[parameter]]\nkey = \"materials[0].friction\"\nrange = [0.3, 0.9]\n";
  const std::string cgd = "[[target]]\nquantity = \"cgd\"\nvalue = 1.2\nerror = 0.01\n";
  const struct {
    std::string text;
    std::vector<std::string> words;
  } cases[] = {
      {head + "[[parameter]]\nkey = \"materials[0].frictoin\"\nrange = [0.3, 0.9]\n" + cgd,
       {"materials[0].frictoin"}},
      {head + "[[parameter]]\nkey = \"materials[0].friction\"\nrange = [0.9, 0.3]\n" + cgd,
       {"range", "empty"}},
      {head + "[[parameter]]\nkey = \"materials[0].friction\"\nrange = [-0.5, 0.3]\n" + cgd,
       {"materials[0].friction = -0.5"}},
      {head + friction + "[[target]]\nquantity = \"kappa\"\nvalue = 5\nerror = 1\n",
       {"target", "κ cannot be measured"}},
      {head + friction + "[[target]]\nquantity = \"speed\"\nvalue = 5\nerror = 1\n",
       {"quantity", "\"speed\""}},
      {head + friction + "[[target]]\nquantity = \"cgd\"\nvalue = 1.2\nerror = 0\n",
       {"error", "> 0"}},
      {head + friction + "[[target]]\nquantity = \"cgd\"\nfit = \"missing.json\"\n",
       {"fit", "missing.json"}},
      {"base = \"impact.toml\"\nruns = 1\n" + friction + cgd +
           "[[target]]\nquantity = \"cgd\"\nvalue = 2\nerror = 0.1\ngravity = 9.81\n",
       {"runs", "budget"}},
      {head + cgd, {"parameter"}},
      {head + friction, {"target"}},
      {"base = \"none.toml\"\nruns = 8\n" + friction + cgd, {"none.toml"}},
      {head + "rns = 3\n" + friction + cgd, {"rns"}},
  };
  for (const auto& c : cases) {
    test::TempDir dir;
    try {
      (void)test_support::write_calibration(dir, c.text);
      ADD_FAILURE() << "accepted:\n" << c.text;
    } catch (const UserError& error) {
      for (const std::string& word : c.words) EXPECT_THAT(error.what(), HasSubstr(word)) << c.text;
    }
  }
}

// The paper's calibration, as users start from it: its base reads with every parameter at both
// ends, and its targets need four impacts a set.
TEST(CalibrationSpec, ThePapersCalibrationReads) {
  const CalibrationSpec spec =
      read_calibration(test::source_dir() / "examples/paper/calibration.toml");
  EXPECT_EQ(spec.parameters.size(), 2U);
  EXPECT_EQ(spec.targets.size(), 5U);
  EXPECT_EQ(impacts_per_set(spec).size(), 4U);
  EXPECT_EQ(spec.runs / 4, 10);
}

}  // namespace
}  // namespace gdrag::calibration
