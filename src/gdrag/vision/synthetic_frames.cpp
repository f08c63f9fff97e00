#include "gdrag/vision/synthetic_frames.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/vision/frame_renderer.hpp"
#include "gdrag/vision/png_output.hpp"

namespace gdrag::vision {

namespace {

constexpr int kExposureSamples = 16;  // instants averaged for the motion blur
constexpr long kMaxFrames = 100000;

// Lab x and z at time t, linear between samples and held at the ends.
cv::Point2d lab_xz_at(const std::vector<io::TrajectorySample>& samples, double t) {
  const auto after =
      std::lower_bound(samples.begin(), samples.end(), t,
                       [](const io::TrajectorySample& s, double time) { return s.time < time; });
  if (after == samples.begin()) return {samples.front().position.x(), samples.front().position.z()};
  if (after == samples.end()) return {samples.back().position.x(), samples.back().position.z()};
  const io::TrajectorySample& a = *(after - 1);
  const io::TrajectorySample& b = *after;
  const double f = (t - a.time) / (b.time - a.time);
  const Vec3 p = (1 - f) * a.position + f * b.position;
  return {p.x(), p.z()};
}

void check(const SyntheticFramesSettings& s, const io::Trajectory& trajectory, double radius) {
  if (trajectory.samples.empty()) fail("the trajectory has no samples");
  if (!(s.fps > 0)) fail("--fps must be positive (got {})", s.fps);
  if (!(s.camera.scale > 0)) fail("--scale must be positive px per m (got {})", s.camera.scale);
  if (s.size.width < 8 || s.size.height < 8) {
    fail("--size must be at least 8x8 px (got {}x{})", s.size.width, s.size.height);
  }
  if (!(radius > 0)) fail("the sphere radius must be positive (got {} m)", radius);
  if (!(s.exposure >= 0 && s.exposure <= 1)) {
    fail("--exposure must be a fraction of the frame interval in [0, 1] (got {})", s.exposure);
  }
  if (!(s.noise >= 0)) fail("--noise must be non-negative (got {})", s.noise);
}

}  // namespace

SyntheticFramesSummary write_synthetic_frames(const io::Trajectory& trajectory,
                                              const SyntheticFramesSettings& settings,
                                              const std::filesystem::path& out_dir) {
  std::optional<double> radius = settings.radius;
  if (!radius && trajectory.meta.diameter) radius = *trajectory.meta.diameter / 2;
  if (!radius) fail("the trajectory's sidecar has no diameter: give the sphere's --radius");
  check(settings, trajectory, *radius);
  const auto& samples = trajectory.samples;
  const double t_first = samples.front().time;
  const double duration = samples.back().time - t_first;
  const long frames = static_cast<long>(std::floor(duration * settings.fps + 1e-9)) + 1;
  if (frames > kMaxFrames) {
    fail("{} frames at {} fps is more than the {} this command writes; lower --fps", frames,
         settings.fps, kMaxFrames);
  }

  SyntheticFramesSummary summary;
  summary.frames = frames;
  summary.radius_px = *radius * settings.camera.scale;
  const std::optional<double> surface_z =
      settings.surface_z ? settings.surface_z : trajectory.meta.surface_z;
  if (surface_z) summary.surface_y_px = settings.camera.to_pixel(0.0, *surface_z).y;

  FrameRenderer renderer(
      {settings.size, summary.radius_px, summary.surface_y_px, settings.noise, settings.seed});
  io::ensure_directory(out_dir);
  io::AtomicOutputFile truth_file(out_dir / "truth.csv");
  io::CsvWriter truth(truth_file.stream(), {"frame", "time", "x_px", "y_px"});
  const int exposure_samples = settings.exposure > 0 ? kExposureSamples : 1;
  for (long k = 0; k < frames; ++k) {
    const double t = t_first + k / settings.fps;
    std::vector<cv::Point2d> path;
    for (int i = 0; i < exposure_samples; ++i) {
      const double offset = ((i + 0.5) / exposure_samples - 0.5) * settings.exposure;
      const cv::Point2d lab = lab_xz_at(samples, t + offset / settings.fps);
      path.push_back(settings.camera.to_pixel(lab.x, lab.y));
    }
    // The centre averaged over the exposure: what the blurred image shows (the same as the
    // centre at t_k but at the trajectory's ends, where the path is held still).
    cv::Point2d centre(0.0, 0.0);
    for (const cv::Point2d& p : path) centre += p / static_cast<double>(path.size());
    truth.row(k, t, centre.x, centre.y);

    write_png(out_dir / fmt::format("frame_{:06d}.png", k), renderer.render(path));
  }
  truth_file.commit();
  return summary;
}

}  // namespace gdrag::vision
