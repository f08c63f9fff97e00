#include "gdrag/vision/tracker.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gdrag/core/error.hpp"
#include "gdrag/vision/overlay.hpp"

namespace gdrag::vision {

namespace {

constexpr double kMinRadiusPx = 4.0;       // below this the rim has too few pixels to fit
constexpr double kRadiusTolerance = 0.1;   // Hough's radius bounds: ±10 % of the known radius
constexpr double kSmoothingSigmaPx = 0.7;  // against pixel noise; more pulls shaded edges inward
constexpr long kMaxCoastFrames = 5;        // a prediction older than this is dropped
constexpr std::size_t kMaxHoughGuesses = 3;

// The radius at which the edge detector places the rim, measured on the frames that show all of
// it. Fitting partial arcs with it rather than the nominal radius removes the detector's own
// radial bias (blur, shading), which a whole rim averages out but a half-buried one does not.
class RimRadius {
 public:
  explicit RimRadius(double nominal_px) : nominal_px_(nominal_px) {}
  void observe(const CircleFit& fit) {
    if (fit.score < 1.0) return;
    sum_px_ += fit.radius_px;
    ++count_;
  }
  double value() const { return count_ >= kMinWholeRims ? sum_px_ / count_ : nominal_px_; }

 private:
  static constexpr int kMinWholeRims = 3;
  double nominal_px_;
  double sum_px_ = 0.0;
  int count_ = 0;
};

// Where the sphere should be in frame `number`, from the last two tracked frames.
std::optional<cv::Point2d> predict(const std::vector<TrackedFrame>& tracked, long number) {
  if (tracked.empty() || number - tracked.back().number > kMaxCoastFrames) return std::nullopt;
  const TrackedFrame& last = tracked.back();
  if (tracked.size() == 1) return last.fit.centre;
  const TrackedFrame& before = tracked[tracked.size() - 2];
  const cv::Point2d velocity =
      (last.fit.centre - before.fit.centre) / static_cast<double>(last.number - before.number);
  return last.fit.centre + velocity * static_cast<double>(number - last.number);
}

// First guesses for the fit: Hough's centres near the prediction (nearest first), then the
// prediction itself; without one, Hough's strongest centres.
std::vector<cv::Point2d> first_guesses(std::vector<cv::Point2d> centres,
                                       const std::optional<cv::Point2d>& prediction,
                                       double gate_px) {
  if (!prediction) {
    if (centres.size() > kMaxHoughGuesses) centres.resize(kMaxHoughGuesses);
    return centres;
  }
  const auto distance = [&](const cv::Point2d& c) { return cv::norm(c - *prediction); };
  std::erase_if(centres, [&](const cv::Point2d& c) { return distance(c) > gate_px; });
  std::sort(centres.begin(), centres.end(),
            [&](const cv::Point2d& a, const cv::Point2d& b) { return distance(a) < distance(b); });
  if (centres.size() > kMaxHoughGuesses) centres.resize(kMaxHoughGuesses);
  centres.push_back(*prediction);
  return centres;
}

}  // namespace

void TrackSettings::check() const {
  if (!(fps > 0)) fail("--fps must be positive (got {})", fps);
  if (!(scale > 0)) fail("--scale must be positive px per m (got {})", scale);
  if (!(radius > 0)) fail("--radius must be positive, in m (got {})", radius);
  if (radius_px() < kMinRadiusPx) {
    fail(
        "the sphere is only {:.2f} px in radius at --scale {} px/m; the tracker needs at least "
        "{} px (check that --radius is in metres)",
        radius_px(), scale, kMinRadiusPx);
  }
  if (!(min_score > 0 && min_score <= 1)) {
    fail("--min-score must be a fraction of the circumference in (0, 1] (got {})", min_score);
  }
}

std::vector<cv::Point2d> hough_centres(const cv::Mat& smoothed, double radius_px) {
  cv::Mat gray8;
  cv::normalize(smoothed, gray8, 0, 255, cv::NORM_MINMAX, CV_8U);
  std::vector<cv::Vec3f> circles;
  // Parameters after reference.md §7: dp 1.5, Canny threshold 300, circle "perfectness" 0.8.
  cv::HoughCircles(gray8, circles, cv::HOUGH_GRADIENT_ALT, 1.5, radius_px, 300, 0.8,
                   static_cast<int>(std::floor((1 - kRadiusTolerance) * radius_px)),
                   static_cast<int>(std::ceil((1 + kRadiusTolerance) * radius_px)));
  std::vector<cv::Point2d> centres;
  for (const cv::Vec3f& c : circles) centres.emplace_back(c[0], c[1]);
  return centres;
}

double median_rim_radius(const TrackResult& result) {
  std::vector<double> radii;
  for (const TrackedFrame& frame : result.tracked) radii.push_back(frame.fit.radius_px);
  if (radii.empty()) return 0.0;
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  return radii[radii.size() / 2];
}

long partly_hidden_frames(const TrackResult& result) {
  return std::count_if(result.tracked.begin(), result.tracked.end(),
                       [](const TrackedFrame& frame) { return frame.fit.score < 1.0; });
}

TrackResult track(FrameSource& source, const TrackSettings& settings, OverlayStrip* overlay) {
  settings.check();
  const double radius_px = settings.radius_px();
  // How far a first guess may be off: Hough's centres are good to a pixel or two, a prediction
  // to a fraction of the frame-to-frame motion.
  CircleFitSettings fit_settings{radius_px, std::max(3.0, 0.25 * radius_px), settings.surface_y_px};
  RimRadius rim(radius_px);

  TrackResult result;
  result.source = source.description();
  while (std::optional<Frame> frame = source.next()) {
    ++result.frames_read;
    const EdgeImage edges = make_edge_image(frame->gray, kSmoothingSigmaPx);
    const auto prediction = predict(result.tracked, frame->number);
    std::optional<CircleFit> accepted;
    fit_settings.radius_px = rim.value();
    for (const cv::Point2d& guess :
         first_guesses(hough_centres(edges.smoothed, radius_px), prediction, 0.5 * radius_px)) {
      const auto fit = refine_circle(edges, guess, fit_settings);
      if (fit && fit->score >= settings.min_score &&
          cv::norm(fit->centre - guess) <= fit_settings.search_px) {
        accepted = fit;
        break;
      }
    }
    if (!accepted) {
      result.untracked.push_back(frame->number);
      continue;
    }
    const double time = static_cast<double>(frame->number) / settings.fps + settings.time_offset;
    result.tracked.push_back({frame->number, time, *accepted});
    rim.observe(*accepted);
    if (overlay != nullptr) overlay->add(frame->number, frame->gray, *accepted, radius_px);
  }
  result.missing = source.missing_frames();
  if (result.tracked.empty()) {
    fail(
        "no sphere of radius {:.1f} px (±{:.0f} %) found in any of the {} frames of {}; check "
        "--scale and --radius, and that the sphere is in view",
        radius_px, 100 * kRadiusTolerance, result.frames_read, result.source);
  }
  return result;
}

}  // namespace gdrag::vision
