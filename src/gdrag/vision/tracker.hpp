#pragma once
// `gdrag track`: the sphere's centre in every frame. Per frame: HoughCircles (HOUGH_GRADIENT_ALT,
// radius within ±10 % of the known one) proposes centres; while a track is running, its
// constant-velocity prediction picks among them and stands in when Hough finds none (a half
// buried sphere is no longer a whole circle); refine_circle() then fits the centre to sub-pixel
// with the radius fixed, and the frame counts as tracked when the fitted edge covers an arc of
// at least `min_score` of the circumference. Frames without such a fit are listed as untracked.
// The fixed radius is the nominal one (--radius × --scale) until three frames showing the whole
// rim have measured where the edge detector puts it; from then on it is that measured radius.
// With the bed surface's row given, edge points on and below it are ignored (the bed hides the
// sphere there): that is what keeps the fit on the visible arc once the sphere sinks.
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "gdrag/vision/circle_fit.hpp"
#include "gdrag/vision/frame_source.hpp"

namespace gdrag::vision {

class OverlayStrip;

struct TrackSettings {
  double fps = 0.0;
  double scale = 0.0;        // px per m
  double radius = 0.0;       // the sphere's radius, m
  double time_offset = 0.0;  // s: frame n is at n / fps + time_offset
  double min_score = 0.2;    // least arc accepted (assumed; see docs/vision.md)
  // The bed surface's image row: hides the sphere below it, and gives surface_z. Default: none.
  std::optional<double> surface_y_px;
  // The pixel of the lab origin in the trajectory (default: the first tracked centre).
  std::optional<cv::Point2d> origin_px;

  double radius_px() const { return radius * scale; }
  // Fails with a message naming the option when a value cannot work.
  void check() const;
};

struct TrackedFrame {
  long number = 0;
  double time = 0.0;  // s
  CircleFit fit;
};

struct TrackResult {
  std::vector<TrackedFrame> tracked;
  std::vector<long> missing;    // absent from the image numbering
  std::vector<long> untracked;  // read, but no sphere found
  long frames_read = 0;
  std::string source;  // FrameSource::description()
};

// Tracks every frame of `source`; offers each tracked frame to `overlay` when given. Fails when
// no frame at all shows the sphere.
TrackResult track(FrameSource& source, const TrackSettings& settings,
                  OverlayStrip* overlay = nullptr);

// The median measured rim radius of the tracked frames, px (nothing tracked: 0).
double median_rim_radius(const TrackResult& result);
// How many tracked frames saw less than the whole rim.
long partly_hidden_frames(const TrackResult& result);

// The centres HoughCircles finds in a smoothed CV_32F frame, strongest first.
std::vector<cv::Point2d> hough_centres(const cv::Mat& smoothed, double radius_px);

}  // namespace gdrag::vision
