// `gdrag track FRAMES`: the sphere's centre in side-view frames, as pixels and as a trajectory.
#include <CLI/CLI.hpp>

#include "gdrag/cli/cli_support.hpp"

#ifdef GDRAG_HAVE_OPENCV
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gdrag/io/atomic_file.hpp"
#include "gdrag/vision/frame_source.hpp"
#include "gdrag/vision/overlay.hpp"
#include "gdrag/vision/track_output.hpp"
#include "gdrag/vision/tracker.hpp"
#else
#include "gdrag/cli/needs_opencv.hpp"
#endif

namespace gdrag::cli {

namespace {
constexpr const char* kDescription = "Track the sphere in side-view frames (video or images)";
}

#ifdef GDRAG_HAVE_OPENCV

namespace {

struct TrackOptions {
  std::string frames;
  std::string out;
  vision::TrackSettings settings;
  std::vector<double> origin;
  std::vector<double> surface_y;
};

constexpr double kRadiusMismatch = 0.02;  // a larger one points at a wrong scale

std::string frame_list(const std::vector<long>& frames) {
  constexpr std::size_t kShown = 10;
  if (frames.size() <= kShown) return fmt::format("{}", fmt::join(frames, ", "));
  return fmt::format("{}, ... ({} in all)",
                     fmt::join(frames.begin(), frames.begin() + kShown, ", "), frames.size());
}

void run(TrackOptions& options) {
  namespace fs = std::filesystem;
  vision::TrackSettings& settings = options.settings;
  if (!options.origin.empty())
    settings.origin_px = cv::Point2d(options.origin[0], options.origin[1]);
  if (!options.surface_y.empty()) settings.surface_y_px = options.surface_y[0];
  settings.check();
  auto source = vision::FrameSource::open(options.frames);
  const fs::path out = options.out;
  io::ensure_directory(out);

  vision::OverlayStrip overlay;
  const vision::TrackResult result = vision::track(*source, settings, &overlay);
  vision::write_positions(out / "positions.csv", result);
  io::Trajectory trajectory = vision::track_trajectory(result, settings);
  // The frames as the user named them, seen from DIR (the description holds the path as given).
  trajectory.meta.extra["frames"] = io::relative_to(options.frames, out);
  trajectory.meta.extra["frames_read"] = result.source;
  io::write_trajectory(out / "trajectory.csv", trajectory);
  overlay.write(out / "overlay.png");

  const double measured_px = vision::median_rim_radius(result);
  fmt::print(
      "{}: tracked {} of {} frames read; rim radius measured {:.2f} px (nominal {:.2f} px)\n",
      result.source, result.tracked.size(), result.frames_read, measured_px, settings.radius_px());
  if (std::abs(measured_px / settings.radius_px() - 1) > kRadiusMismatch) {
    fmt::print(
        "note: the measured rim radius is {:+.1f} % off --radius x --scale: check the scale\n",
        100 * (measured_px / settings.radius_px() - 1));
  }
  if (!settings.surface_y_px && vision::partly_hidden_frames(result) > 0) {
    fmt::print(
        "note: {} frames show only part of the rim; give --surface-y (the bed surface's row) "
        "for accurate centres there\n",
        vision::partly_hidden_frames(result));
  }
  if (!result.missing.empty()) {
    fmt::print("missing from the numbering (left out): {}\n", frame_list(result.missing));
  }
  if (!result.untracked.empty()) {
    fmt::print("no sphere found (left out): {}\n", frame_list(result.untracked));
  }
  fmt::print("wrote {}: positions.csv, trajectory.csv, trajectory.json, overlay.png\n",
             out.string());
}

}  // namespace

void add_track_command(CLI::App& app) {
  auto options = std::make_shared<TrackOptions>();
  CLI::App* command = app.add_subcommand("track", kDescription);
  command->add_option("FRAMES", options->frames, "Video file or directory of numbered images")
      ->required();
  command->add_option("--fps", options->settings.fps, "Frame rate, 1/s")->required();
  command->add_option("--scale", options->settings.scale, "Image scale, px per m")->required();
  command->add_option("--radius", options->settings.radius, "Sphere radius, m")->required();
  command->add_option("--out", options->out, "Output directory")->required();
  command
      ->add_option("--origin", options->origin,
                   "X_PX,Y_PX: pixel of the lab origin (default: first tracked centre)")
      ->expected(2)
      ->delimiter(',');
  command
      ->add_option("--surface-y", options->surface_y,
                   "Image row of the bed surface, px (gives surface_z)")
      ->expected(1);
  command
      ->add_option("--time-offset", options->settings.time_offset,
                   "Time of frame 0, s (frame n is at n/fps + offset)")
      ->capture_default_str();
  command
      ->add_option("--min-score", options->settings.min_score,
                   "Least fraction of the rim that must be seen")
      ->capture_default_str();
  set_action(*command, [options] { run(*options); });
}

#else

void add_track_command(CLI::App& app) {
  add_command_needing_opencv(app, "track", kDescription);
}

#endif

}  // namespace gdrag::cli
