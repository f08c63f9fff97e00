#pragma once
// The overlay strip for checking a track by eye: a row of tiles, each a close-up of one tracked
// frame with the fitted circle (green) and centre (red) drawn on it, spread over the whole track.
// Frames arrive one at a time and their number is not known ahead (a video), so the strip keeps
// every stride-th close-up and doubles the stride whenever it holds twice the tiles it needs.
#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "gdrag/vision/circle_fit.hpp"

namespace gdrag::vision {

class OverlayStrip {
 public:
  explicit OverlayStrip(int tiles = 8) : tiles_(tiles) {}

  // Offers a tracked frame (CV_32F grey) and its fit; `radius_px` is the fixed radius.
  void add(long frame_number, const cv::Mat& gray, const CircleFit& fit, double radius_px);
  // Writes the strip as a PNG (atomically); nothing was added: no file.
  void write(const std::filesystem::path& png) const;

 private:
  struct CloseUp {
    long frame_number;
    cv::Mat crop;        // CV_32F
    cv::Point2d centre;  // fitted centre in crop pixels
    double radius_px;
  };
  cv::Mat tile(const CloseUp& close_up) const;

  int tiles_;
  long offered_ = 0;
  long stride_ = 1;
  std::vector<CloseUp> kept_;
};

}  // namespace gdrag::vision
