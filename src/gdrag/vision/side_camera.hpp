#pragma once
// The side-view camera shared by the tracker and the frame synthesiser: an orthographic view of
// the lab's x–z plane (depth y is not seen). Pixels are OpenCV's: x to the right, y down, the
// top-left pixel's centre at (0, 0). Lab x points right and z up; `origin_px` is the pixel where
// the lab origin appears.
#include <opencv2/core/types.hpp>

namespace gdrag::vision {

struct SideCamera {
  double scale = 1.0;  // px per m
  cv::Point2d origin_px{0.0, 0.0};

  cv::Point2d to_pixel(double x, double z) const {
    return {origin_px.x + scale * x, origin_px.y - scale * z};
  }
  double lab_x(double x_px) const { return (x_px - origin_px.x) / scale; }
  double lab_z(double y_px) const { return (origin_px.y - y_px) / scale; }
};

}  // namespace gdrag::vision
