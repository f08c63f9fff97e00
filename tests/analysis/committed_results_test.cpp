// The committed results of the paper's campaign (docs/paper-campaign/), of the gravity sweep
// (docs/gravities/), of the sensitivity study (docs/sensitivity/) and of the campaign in adaptive
// mode (docs/activity/campaign/) are what `gdrag summarize` makes of the committed runs today,
// and the calibration's (docs/calibration/) what `gdrag calibrate --report` makes of its. A
// change to the analysis that moves any number of a table fails here until the table is made again
// with the command in that folder's README.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace gdrag {
namespace {

class WorkingDirectory {
 public:
  explicit WorkingDirectory(const std::filesystem::path& dir)
      : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~WorkingDirectory() { std::filesystem::current_path(previous_); }

 private:
  std::filesystem::path previous_;
};

// Splits text into the runs between numbers and the numbers themselves; the runs must agree
// exactly and each number to `relative` of the larger magnitude.
[[maybe_unused]] void expect_same_text_and_close_numbers(const std::string& made,
                                                         const std::string& expected,
                                                         double relative, const std::string& name) {
  static const std::regex number(R"([-+]?[0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)");
  auto a = std::sregex_iterator(made.begin(), made.end(), number);
  auto b = std::sregex_iterator(expected.begin(), expected.end(), number);
  std::size_t a_end = 0, b_end = 0;
  for (const std::sregex_iterator end; a != end && b != end; ++a, ++b) {
    ASSERT_EQ(made.substr(a_end, a->position() - a_end),
              expected.substr(b_end, b->position() - b_end))
        << name << " near character " << b->position();
    const double x = std::stod(a->str()), y = std::stod(b->str());
    EXPECT_LE(std::abs(x - y), relative * std::max(std::abs(x), std::abs(y)))
        << name << ": " << a->str() << " against the committed " << b->str();
    a_end = a->position() + a->length();
    b_end = b->position() + b->length();
  }
  EXPECT_EQ(a == std::sregex_iterator(), b == std::sregex_iterator())
      << name << ": count of numbers";
  EXPECT_EQ(made.substr(a_end), expected.substr(b_end)) << name << " at its end";
}

// `gdrag summarize RUNS` made again in a scratch folder gives the tables committed in `folder`.
void expect_summarize_rebuilds(const std::string& folder, const std::string& runs) {
  const std::filesystem::path committed = test::source_dir() / folder;
  ASSERT_TRUE(std::filesystem::exists(committed / "summary.csv"));
  test::TempDir dir;
  test::CommandResult result;
  {
    // The committed tables name each run's trajectory relative to the repository's root.
    WorkingDirectory root(test::source_dir());
    result = test::run_gdrag("summarize " + runs + " --no-figures --out '" +
                             (dir / "out").string() + "'");
  }
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* name : {"summary.csv", "summary.md", "summary.json"}) {
    const std::string made = test::read_text(dir / "out" / name);
    const std::string expected = test::read_text(committed / name);
#ifdef __clang__
    // The tables were made by GCC's release build, which fuses multiply-adds; clang's rounding
    // moves the bootstrap errors in their sixth digit and the fits' iteration counts, so a clang
    // build checks the text between the numbers exactly, the numbers to 1e-4 of their size, and
    // not the iteration counts.
    static const std::regex iterations(R"("iterations": [0-9]+)");
    expect_same_text_and_close_numbers(std::regex_replace(made, iterations, "\"iterations\""),
                                       std::regex_replace(expected, iterations, "\"iterations\""),
                                       1e-4, name);
#else
    EXPECT_EQ(made, expected) << name;
#endif
  }
}

TEST(CommittedResults, SummarizeRebuildsThePaperCampaignsTables) {
  expect_summarize_rebuilds("docs/paper-campaign", "docs/paper-campaign/runs/*");
}

// The gravity sweep's table holds its own runs and the paper campaign's P9270 runs (g̃ = 0, 1).
TEST(CommittedResults, SummarizeRebuildsTheGravitySweepsTables) {
  expect_summarize_rebuilds("docs/gravities",
                            "docs/gravities/runs/* docs/paper-campaign/runs/P9270_*");
}

// The sensitivity study's runs, all at 1.5 m/s: the per-run table and the groups' C_gd (its
// table of variants against their baselines is examples/paper/sensitivity_report.py's).
TEST(CommittedResults, SummarizeRebuildsTheSensitivityStudysTables) {
  expect_summarize_rebuilds("docs/sensitivity", "docs/sensitivity/runs/*");
}

// The paper's campaign run again in adaptive mode (docs/activity/campaign/).
TEST(CommittedResults, SummarizeRebuildsTheAdaptiveCampaignsTables) {
  expect_summarize_rebuilds("docs/activity/campaign", "docs/activity/campaign/runs/*");
}

// The full-scale calibration's tables (docs/calibration/) are what `gdrag calibrate --report`
// makes of its archived runs alone. They name the base config and the runs relative to where
// they are.
TEST(CommittedResults, CalibrateReportRebuildsTheCalibrationsTables) {
  const std::filesystem::path committed = test::source_dir() / "docs/calibration";
  test::TempDir dir;
  const std::filesystem::path out = dir / "out";
  const auto result = test::run_gdrag(
      "calibrate '" + (test::source_dir() / "examples/paper/calibration.toml").string() +
      "' --report --archived '" + (committed / "runs").string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::string base = "examples/paper/full-scale-microgravity.toml";
  const std::array<std::pair<std::string, std::string>, 2> moved{{
      {std::filesystem::relative(test::source_dir() / base, out).string(), "../../" + base},
      {std::filesystem::relative(committed / "runs", out).string(), "runs"},
  }};
  for (const char* name : {"calibration.json", "misfit.csv", "misfit.md", "calibrated.toml"}) {
    std::string made = test::read_text(out / name);
    for (const auto& [there, here] : moved)
      for (std::size_t at = made.find(there); at != std::string::npos; at = made.find(there, at))
        made.replace(at, there.size(), here);
    const std::string expected = test::read_text(committed / name);
#ifdef __clang__
    expect_same_text_and_close_numbers(made, expected, 1e-4, name);  // see above
#else
    EXPECT_EQ(made, expected) << name;
#endif
  }
}

}  // namespace
}  // namespace gdrag
