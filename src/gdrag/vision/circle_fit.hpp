#pragma once
// Sub-pixel centre of a circle of known radius: edge points found along rays through an annulus
// around a first guess, then a least-squares fit of the centre with the radius fixed. The fit
// down-weights points off the circle (Tukey's biweight), so that where the sphere is half
// buried only the visible arc counts: the rays that cross the bed find texture, not the rim.
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace gdrag::vision {

// A frame prepared for locating edges: smoothed, with its intensity gradient (per px).
struct EdgeImage {
  cv::Mat smoothed;    // CV_32F
  cv::Mat gradient_x;  // CV_32F
  cv::Mat gradient_y;  // CV_32F
};
EdgeImage make_edge_image(const cv::Mat& gray, double smoothing_px);

struct EdgePoint {
  cv::Point2d position;  // px
  int ray = 0;           // which ray found it (rays are equally spaced in angle)
};

struct CircleFit {
  cv::Point2d centre;      // px
  double radius_px = 0.0;  // median distance of the accepted edge points from the centre
  double score = 0.0;      // longest arc of accepted edge points, fraction of the circumference
  double rms_px = 0.0;     // RMS distance of the accepted edge points from the fitted circle
  int accepted_points = 0;
};

struct CircleFitSettings {
  double radius_px = 0.0;  // the fixed radius
  double search_px = 0.0;  // how far the first guess may be off (annulus half-width, first pass)
  // The bed surface's image row: the bed hides what lies below it, so edge points there (and
  // on the surface line itself) are not the sphere's rim. None: the whole image is open.
  std::optional<double> hidden_below_y;
};

// The rays through the annulus: one per pixel of circumference, at least 32.
int ray_count(double radius_px);

// Along each of `rays` rays from `centre`, the strongest intensity step within `half_width` px
// of the radius, located to sub-pixel by a parabola through the radial gradient's peak. Rays
// that leave the image or cross no step, and points on or below `hidden_below_y`, are left out.
std::vector<EdgePoint> find_edge_points(const EdgeImage& edges, cv::Point2d centre,
                                        double radius_px, double half_width, int rays,
                                        std::optional<double> hidden_below_y);

// Least-squares centre of `points` for a circle of the given radius, starting at `guess`, with
// points further than `tolerance_px` from the circle given no weight. Nothing when too few
// points carry weight. `rays` is the count the points were found with.
std::optional<CircleFit> fit_fixed_radius(const std::vector<EdgePoint>& points, cv::Point2d guess,
                                          double radius_px, double tolerance_px, int rays);

// Both steps, first with a wide annulus around `guess`, then a narrow one around the result.
// Where the first pass sees the whole rim, the second uses the rim's measured radius instead of
// the given one (a whole rim pins the centre either way; a partial arc needs the radius).
std::optional<CircleFit> refine_circle(const EdgeImage& edges, cv::Point2d guess,
                                       const CircleFitSettings& settings);

}  // namespace gdrag::vision
