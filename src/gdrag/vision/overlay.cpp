#include "gdrag/vision/overlay.hpp"

#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "gdrag/vision/png_output.hpp"

namespace gdrag::vision {

namespace {
constexpr int kTilePx = 192;
constexpr int kDrawShift = 4;  // cv::circle's fractional bits: draws at 1/16 px
}  // namespace

void OverlayStrip::add(long frame_number, const cv::Mat& gray, const CircleFit& fit,
                       double radius_px) {
  if (offered_++ % stride_ != 0) return;
  const int side = static_cast<int>(std::ceil(4 * radius_px));
  const cv::Point2d corner(std::round(fit.centre.x) - side / 2,
                           std::round(fit.centre.y) - side / 2);
  cv::Mat crop;
  // getRectSubPix takes the patch's centre and repeats the border where it leaves the image.
  cv::getRectSubPix(gray, cv::Size(side, side),
                    cv::Point2f(static_cast<float>(corner.x + (side - 1) / 2.0),
                                static_cast<float>(corner.y + (side - 1) / 2.0)),
                    crop);
  kept_.push_back({frame_number, crop, fit.centre - corner, radius_px});
  if (static_cast<int>(kept_.size()) == 2 * tiles_) {
    std::vector<CloseUp> thinned;
    for (std::size_t i = 0; i < kept_.size(); i += 2) thinned.push_back(kept_[i]);
    kept_ = std::move(thinned);
    stride_ *= 2;
  }
}

cv::Mat OverlayStrip::tile(const CloseUp& close_up) const {
  cv::Mat grey8;
  cv::Mat resized;
  cv::resize(close_up.crop, resized, cv::Size(kTilePx, kTilePx), 0, 0, cv::INTER_NEAREST);
  resized.convertTo(grey8, CV_8U, 255.0);
  cv::Mat colour;
  cv::cvtColor(grey8, colour, cv::COLOR_GRAY2BGR);
  // Pixel centres: crop pixel p spans tile pixels around (p + ½)·f − ½.
  const double f = static_cast<double>(kTilePx) / close_up.crop.cols;
  const double unit = 1 << kDrawShift;
  const cv::Point centre(
      static_cast<int>(std::lround(((close_up.centre.x + 0.5) * f - 0.5) * unit)),
      static_cast<int>(std::lround(((close_up.centre.y + 0.5) * f - 0.5) * unit)));
  cv::circle(colour, centre, static_cast<int>(std::lround(close_up.radius_px * f * unit)),
             cv::Scalar(0, 220, 0), 1, cv::LINE_AA, kDrawShift);
  const int arm = static_cast<int>(6 * unit);
  cv::line(colour, centre - cv::Point(arm, 0), centre + cv::Point(arm, 0), cv::Scalar(0, 0, 255), 1,
           cv::LINE_AA, kDrawShift);
  cv::line(colour, centre - cv::Point(0, arm), centre + cv::Point(0, arm), cv::Scalar(0, 0, 255), 1,
           cv::LINE_AA, kDrawShift);
  cv::putText(colour, "frame " + std::to_string(close_up.frame_number), cv::Point(4, 16),
              cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 255, 255), 1, cv::LINE_AA);
  return colour;
}

void OverlayStrip::write(const std::filesystem::path& png) const {
  if (kept_.empty()) return;
  const int shown = std::min<int>(tiles_, static_cast<int>(kept_.size()));
  std::vector<cv::Mat> tiles;
  for (int i = 0; i < shown; ++i) {
    const std::size_t index = shown == 1 ? 0 : i * (kept_.size() - 1) / (shown - 1);
    tiles.push_back(tile(kept_[index]));
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  write_png(png, strip);
}

}  // namespace gdrag::vision
