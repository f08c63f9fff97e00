// gdrag's measured drag law across gravities (the summary.json of `gdrag summarize`), read and
// interpolated for `gdrag predict --table`.
#include "gdrag/analysis/measured_law.hpp"

#include <gtest/gtest.h>

#include "gdrag/analysis/prediction.hpp"
#include "gdrag/core/error.hpp"
#include "support/test_support.hpp"

namespace gdrag::analysis {
namespace {

// Bed A at g̃ = 0 (C_gd 1.1), 0.4 and 1 (k, C∞ fits; κ per run), bed B at g̃ = 0 only.
constexpr const char* kSummary = R"({
  "runs": [
    {"run": "a0", "material": "A", "fit": {"kappa": 0}},
    {"run": "a4_1", "material": "A", "fit": {"kappa": 1.5}},
    {"run": "a4_2", "material": "A", "fit": {"kappa": 2.5}},
    {"run": "a1", "material": "A", "fit": {"kappa": 5}},
    {"run": "b0", "material": "B", "fit": {"kappa": 0}}],
  "laws": {"cgd_groups": [
    {"g_tilde": 0, "bulk_density": 28, "runs": ["b0"], "cgd": {"mean": 1.3},
     "inverse_speed_fit": null},
    {"g_tilde": 0, "bulk_density": 66, "runs": ["a0"], "cgd": {"mean": 1.1},
     "inverse_speed_fit": null},
    {"g_tilde": 1, "bulk_density": 69, "runs": ["a1"], "cgd": {"mean": 2},
     "inverse_speed_fit": {"slope": 0.8, "intercept": 1.4}},
    {"g_tilde": 0.4, "bulk_density": 67, "runs": ["a4_1", "a4_2"], "cgd": {"mean": 2},
     "inverse_speed_fit": {"slope": 0.2, "intercept": 1.2}}]}
})";

MeasuredLaw bed_a(const test::TempDir& dir) {
  test::write_text(dir / "summary.json", kSummary);
  return read_measured_law(dir / "summary.json", "A");
}

TEST(MeasuredLaw, ReadsOneBedsGroupsInOrderOfGravity) {
  test::TempDir dir;
  const MeasuredLaw law = bed_a(dir);
  ASSERT_EQ(law.points.size(), 3u);
  EXPECT_EQ(law.points[0].g_tilde, 0.0);
  EXPECT_EQ(law.points[0].c_inf, 1.1);  // microgravity: C'_gd = C_gd
  EXPECT_EQ(law.points[0].k, 0.0);
  EXPECT_EQ(law.points[1].g_tilde, 0.4);
  EXPECT_EQ(law.points[1].kappa, 2.0);  // the mean of its two runs
  EXPECT_EQ(law.points[2].k, 0.8);
}

TEST(MeasuredLaw, InterpolatesLinearlyInGravityAndHitsTheMeasuredPoints) {
  test::TempDir dir;
  const MeasuredLaw law = bed_a(dir);
  const InterpolatedLaw at_point = interpolate_measured_law(law, 0.4);
  EXPECT_DOUBLE_EQ(at_point.k, 0.2);
  EXPECT_DOUBLE_EQ(at_point.kappa, 2.0);
  const InterpolatedLaw moon = interpolate_measured_law(law, 0.2);  // halfway from 0 to 0.4
  EXPECT_DOUBLE_EQ(moon.k, 0.1);
  EXPECT_DOUBLE_EQ(moon.c_inf, 1.15);
  EXPECT_DOUBLE_EQ(moon.kappa, 1.0);
  EXPECT_DOUBLE_EQ(moon.bulk_density, 66.5);
  const InterpolatedLaw mars = interpolate_measured_law(law, 0.7);  // halfway from 0.4 to 1
  EXPECT_DOUBLE_EQ(mars.k, 0.5);
  EXPECT_DOUBLE_EQ(mars.kappa, 3.5);
  EXPECT_NE(mars.description.find("between its runs at g̃ = 0.4 and 1"), std::string::npos)
      << mars.description;
}

TEST(MeasuredLaw, RefusesToExtrapolateAndNamesTheBedsItHolds) {
  test::TempDir dir;
  const MeasuredLaw law = bed_a(dir);
  EXPECT_THROW(
      {
        try {
          interpolate_measured_law(law, 1.5);
        } catch (const UserError& e) {
          EXPECT_NE(std::string(e.what()).find("does not extrapolate"), std::string::npos);
          throw;
        }
      },
      UserError);
  EXPECT_THROW(
      {
        try {
          read_measured_law(dir / "summary.json", "");
        } catch (const UserError& e) {
          EXPECT_NE(std::string(e.what()).find("holds the beds A, B"), std::string::npos)
              << e.what();
          throw;
        }
      },
      UserError);
  EXPECT_THROW(read_measured_law(dir / "summary.json", "C"), UserError);
  test::write_text(dir / "other.json", R"({"runs": []})");
  EXPECT_THROW(read_measured_law(dir / "other.json", "A"), UserError);
}

TEST(MeasuredLaw, PredictUsesItInPlaceOfThePapersLaw) {
  test::TempDir dir;
  PredictionInput in;
  in.gravity = 0.7 * in.earth_gravity;
  in.bulk_density = 68;
  in.diameter = 0.032;
  in.mass = 0.01572;
  in.v0 = 1.0;
  in.measured = interpolate_measured_law(bed_a(dir), 0.7);
  const Prediction p = predict_impact(in);  // no --kappa needed: the table has one
  EXPECT_DOUBLE_EQ(p.cgd, 0.5 / 1.0 + 1.3);
  EXPECT_DOUBLE_EQ(p.kappa, 3.5);
  EXPECT_NE(p.cgd_law.find("gdrag's measured law"), std::string::npos) << p.cgd_law;
  ASSERT_TRUE(p.motion.stop_depth);  // with gravity and κ > 0 it stops
}

}  // namespace
}  // namespace gdrag::analysis
