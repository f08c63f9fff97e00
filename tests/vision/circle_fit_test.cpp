#include "gdrag/vision/circle_fit.hpp"

#include <gtest/gtest.h>

#include "gdrag/vision/frame_renderer.hpp"
#include "gdrag/vision/frame_source.hpp"

using namespace gdrag::vision;

namespace {

constexpr double kRadius = 32.0;
constexpr double kSurfaceY = 90.0;
constexpr double kSmoothing = 0.7;  // as the tracker

EdgeImage rendered(cv::Point2d centre, std::optional<double> surface_y, unsigned seed = 3) {
  FrameRenderer renderer({cv::Size(160, 160), kRadius, surface_y, 0.01, seed});
  return make_edge_image(to_gray_float(renderer.render({centre}), "test"), kSmoothing);
}

}  // namespace

TEST(CircleFit, WholeRimGivesTheCentreToAFewHundredthsOfAPixel) {
  const cv::Point2d truth(80.37, 61.81);
  const auto fit = refine_circle(rendered(truth, std::nullopt), truth + cv::Point2d(2.0, -1.5),
                                 {kRadius, 8, std::nullopt});
  ASSERT_TRUE(fit);
  // Measured 0.05 px: the sphere's limb shading pulls the lit side's edges inward a little.
  EXPECT_LT(cv::norm(fit->centre - truth), 0.1);
  EXPECT_DOUBLE_EQ(fit->score, 1.0);
  EXPECT_NEAR(fit->radius_px, kRadius, 0.3);  // the same inward pull, measured −0.15 px
  EXPECT_LT(fit->rms_px, 0.3);
}

TEST(CircleFit, HalfBuriedSphereIsFittedOnItsVisibleArc) {
  // The tracker fits partial arcs with the rim radius measured on whole-rim frames.
  const cv::Point2d in_flight(80.2, 40.4);
  const auto whole =
      refine_circle(rendered(in_flight, kSurfaceY), in_flight, {kRadius, 8, std::nullopt});
  ASSERT_TRUE(whole);
  const cv::Point2d truth(79.73, kSurfaceY + 0.3 * kRadius);
  const EdgeImage edges = rendered(truth, kSurfaceY, 5);
  const auto fit =
      refine_circle(edges, truth + cv::Point2d(1.5, -1.2), {whole->radius_px, 8, kSurfaceY});
  ASSERT_TRUE(fit);
  // Measured 0.09 px at 0.3 R below the surface (docs/vision.md has the table).
  EXPECT_LT(cv::norm(fit->centre - truth), 0.2);
  // The visible arc above the line y = surface − 1.5 px: acos((0.3 R + 1.5) / R) / π ≈ 0.39.
  EXPECT_NEAR(fit->score, 0.39, 0.05);
  // No edge point is taken from the surface line or the bed below it.
  for (const EdgePoint& p :
       find_edge_points(edges, truth, kRadius, 2.5, ray_count(kRadius), kSurfaceY)) {
    EXPECT_LT(p.position.y, kSurfaceY - 1.5);
  }
}

TEST(CircleFit, BlankImageGivesNoFit) {
  cv::Mat blank(100, 100, CV_32F, cv::Scalar(0.3));
  EXPECT_FALSE(refine_circle(make_edge_image(blank, kSmoothing), {50, 50}, {20, 5, std::nullopt}));
}

TEST(CircleFit, RaysLeavingTheImageAreLeftOut) {
  const cv::Point2d truth(20.4, 80.0);  // the left 12 px of the disk are outside
  const EdgeImage edges = rendered(truth, std::nullopt);
  const auto points =
      find_edge_points(edges, truth, kRadius, 2.5, ray_count(kRadius), std::nullopt);
  for (const EdgePoint& p : points) EXPECT_GE(p.position.x, 0.0);
  const auto fit = refine_circle(edges, truth, {kRadius, 8, std::nullopt});
  ASSERT_TRUE(fit);
  EXPECT_LT(fit->score, 0.9);
  EXPECT_LT(cv::norm(fit->centre - truth), 0.2);
}

TEST(CircleFit, WholeRimIsFoundWithANominalRadiusAFewPercentOff) {
  const cv::Point2d truth(80.37, 61.81);
  const EdgeImage edges = rendered(truth, std::nullopt);
  for (double nominal : {0.95 * kRadius, 1.05 * kRadius}) {
    const auto fit =
        refine_circle(edges, truth + cv::Point2d(1.0, 1.0), {nominal, 8, std::nullopt});
    ASSERT_TRUE(fit) << nominal;
    EXPECT_LT(cv::norm(fit->centre - truth), 0.1) << nominal;  // as with the right radius
    EXPECT_NEAR(fit->radius_px, kRadius, 0.3) << nominal;      // measured, not the nominal
  }
}
