#include "gdrag/vision/frame_renderer.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gdrag::vision {

namespace {

// Grey levels (fraction of full scale); the sphere is lit from the upper left, in front.
constexpr double kBackdrop = 0.2;
constexpr double kBedMean = 0.47;
constexpr double kBedContrast = 0.18;  // half the range of the grain texture
constexpr double kGrainPx = 3.0;       // size of the texture's grains
constexpr double kAlbedo = 0.9;
constexpr double kAmbient = 0.45;  // keeps the unlit limb brighter than the backdrop
constexpr int kSubsamples = 4;     // per pixel and axis

cv::Mat make_background(const SceneSettings& settings, cv::RNG& rng) {
  cv::Mat background(settings.size, CV_32F, cv::Scalar(kBackdrop));
  if (!settings.surface_y_px) return background;
  const cv::Size grains(std::max(2, static_cast<int>(settings.size.width / kGrainPx)),
                        std::max(2, static_cast<int>(settings.size.height / kGrainPx)));
  cv::Mat coarse(grains, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, kBedMean - kBedContrast, kBedMean + kBedContrast);
  cv::Mat bed;
  cv::resize(coarse, bed, settings.size, 0, 0, cv::INTER_CUBIC);
  const double surface = *settings.surface_y_px;
  for (int y = 0; y < settings.size.height; ++y) {
    // Fraction of the pixel row [y − ½, y + ½] below the surface line.
    const double covered = std::clamp(y + 0.5 - surface, 0.0, 1.0);
    if (covered == 0.0) continue;
    float* row = background.ptr<float>(y);
    const float* bed_row = bed.ptr<float>(y);
    for (int x = 0; x < settings.size.width; ++x) {
      row[x] = static_cast<float>((1 - covered) * kBackdrop + covered * bed_row[x]);
    }
  }
  return background;
}

}  // namespace

FrameRenderer::FrameRenderer(const SceneSettings& settings)
    : settings_(settings), rng_(settings.seed) {
  background_ = make_background(settings_, rng_);
}

double FrameRenderer::sphere_shade(cv::Point2d offset) const {
  // Lambertian sphere: the normal from the offset to the centre (image y down, z to the camera).
  const double nx = offset.x / settings_.radius_px;
  const double ny = offset.y / settings_.radius_px;
  const double nz = std::sqrt(std::max(0.0, 1 - nx * nx - ny * ny));
  static const cv::Vec3d light = cv::normalize(cv::Vec3d(-0.4, -0.5, 0.77));
  const double lit = std::max(0.0, nx * light[0] + ny * light[1] + nz * light[2]);
  return kAlbedo * (kAmbient + (1 - kAmbient) * lit);
}

cv::Mat FrameRenderer::render(const std::vector<cv::Point2d>& path_px) {
  cv::Mat frame = background_.clone();
  const double r = settings_.radius_px;
  const double surface = settings_.surface_y_px.value_or(settings_.size.height + r);
  cv::Rect2d bounds(path_px.front(), path_px.front());
  for (const cv::Point2d& p : path_px) bounds |= cv::Rect2d(p, p);
  const cv::Rect pixels = cv::Rect(static_cast<int>(std::floor(bounds.x - r - 1)),
                                   static_cast<int>(std::floor(bounds.y - r - 1)),
                                   static_cast<int>(std::ceil(bounds.width + 2 * r + 3)),
                                   static_cast<int>(std::ceil(bounds.height + 2 * r + 3))) &
                          cv::Rect(cv::Point(0, 0), settings_.size);
  const double samples = static_cast<double>(path_px.size()) * kSubsamples * kSubsamples;
  for (int y = pixels.y; y < pixels.y + pixels.height; ++y) {
    float* row = frame.ptr<float>(y);
    const float* background_row = background_.ptr<float>(y);
    for (int x = pixels.x; x < pixels.x + pixels.width; ++x) {
      double sum = 0.0;
      for (int sy = 0; sy < kSubsamples; ++sy) {
        const double py = y - 0.5 + (sy + 0.5) / kSubsamples;
        for (int sx = 0; sx < kSubsamples; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / kSubsamples;
          for (const cv::Point2d& centre : path_px) {
            const cv::Point2d offset(px - centre.x, py - centre.y);
            const bool on_sphere = offset.dot(offset) < r * r && py < surface;
            sum += on_sphere ? sphere_shade(offset) : background_row[x];
          }
        }
      }
      row[x] = static_cast<float>(sum / samples);
    }
  }
  cv::Mat noise(frame.size(), CV_32F);
  rng_.fill(noise, cv::RNG::NORMAL, 0.0, settings_.noise);
  frame += noise;
  cv::Mat quantised;
  frame.convertTo(quantised, CV_8U, 255.0);  // rounds and saturates
  return quantised;
}

}  // namespace gdrag::vision
