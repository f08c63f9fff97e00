#pragma once
// Renders side-view test frames: a shaded sphere in front of a dark backdrop, above a bed whose
// grainy texture fills the image below its surface line. The sphere is drawn only above that
// line, so once it sinks into the bed it disappears behind the surface as in the experiment.
// Each pixel is the mean over 4×4 sub-pixel samples and over the sphere's path during the
// exposure (motion blur); Gaussian noise is added and the result quantised to 8 bit.
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace gdrag::vision {

struct SceneSettings {
  cv::Size size{320, 240};             // px
  double radius_px = 16.0;             // the sphere's radius
  std::optional<double> surface_y_px;  // the bed fills the image below this row; none: no bed
  double noise = 0.01;                 // standard deviation of the noise, fraction of full scale
  unsigned seed = 1;                   // for the bed texture and the noise
};

class FrameRenderer {
 public:
  explicit FrameRenderer(const SceneSettings& settings);

  // One CV_8U frame; `path_px` holds the sphere centre at equally spaced instants of the
  // exposure (one point: no motion blur).
  cv::Mat render(const std::vector<cv::Point2d>& path_px);

 private:
  double sphere_shade(cv::Point2d offset) const;

  SceneSettings settings_;
  cv::Mat background_;  // CV_32F, the scene without the sphere
  cv::RNG rng_;
};

}  // namespace gdrag::vision
