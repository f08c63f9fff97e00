// `gdrag synth-frames TRAJ.csv`: side-view test frames of a trajectory, with the true centres.
#include <CLI/CLI.hpp>

#include "gdrag/cli/cli_support.hpp"

#ifdef GDRAG_HAVE_OPENCV
#include <string>
#include <vector>

#include <fmt/format.h>

#include "gdrag/io/trajectory.hpp"
#include "gdrag/vision/synthetic_frames.hpp"
#else
#include "gdrag/cli/needs_opencv.hpp"
#endif

namespace gdrag::cli {

namespace {
constexpr const char* kDescription = "Render side-view camera frames of a trajectory";
}

#ifdef GDRAG_HAVE_OPENCV

namespace {

struct SynthFramesOptions {
  std::string trajectory;
  std::string out;
  vision::SyntheticFramesSettings settings;
  std::vector<int> size{320, 240};
  std::vector<double> origin;
  std::vector<double> radius;
  std::vector<double> surface_z;
};

void run(SynthFramesOptions& options) {
  vision::SyntheticFramesSettings& settings = options.settings;
  settings.size = cv::Size(options.size[0], options.size[1]);
  // Default origin: the image centre.
  settings.camera.origin_px =
      options.origin.empty()
          ? cv::Point2d((settings.size.width - 1) / 2.0, (settings.size.height - 1) / 2.0)
          : cv::Point2d(options.origin[0], options.origin[1]);
  if (!options.radius.empty()) settings.radius = options.radius[0];
  if (!options.surface_z.empty()) settings.surface_z = options.surface_z[0];

  const io::Trajectory trajectory = io::read_trajectory(options.trajectory);
  const auto summary = vision::write_synthetic_frames(trajectory, settings, options.out);
  fmt::print("wrote {} frames {}x{} px and truth.csv to {}; sphere radius {:.2f} px",
             summary.frames, settings.size.width, settings.size.height, options.out,
             summary.radius_px);
  if (summary.surface_y_px) fmt::print(", bed surface at row {:.2f}", *summary.surface_y_px);
  fmt::print(
      "\ntrack with: gdrag track {} --fps {} --scale {} --radius {} --origin {},{} --out DIR\n",
      options.out, settings.fps, settings.camera.scale, summary.radius_px / settings.camera.scale,
      settings.camera.origin_px.x, settings.camera.origin_px.y);
}

}  // namespace

void add_synth_frames_command(CLI::App& app) {
  auto options = std::make_shared<SynthFramesOptions>();
  CLI::App* command = app.add_subcommand("synth-frames", kDescription);
  command->add_option("TRAJ", options->trajectory, "Trajectory CSV (lab frame, z up)")->required();
  command->add_option("--out", options->out, "Output directory")->required();
  command->add_option("--fps", options->settings.fps, "Frame rate, 1/s")->required();
  command->add_option("--scale", options->settings.camera.scale, "Image scale, px per m")
      ->required();
  command->add_option("--size", options->size, "W,H: image size, px")
      ->expected(2)
      ->delimiter(',')
      ->capture_default_str();
  command
      ->add_option("--origin", options->origin,
                   "X_PX,Y_PX: pixel of the lab origin (default: image centre)")
      ->expected(2)
      ->delimiter(',');
  command
      ->add_option("--radius", options->radius,
                   "Sphere radius, m (default: half the trajectory's diameter)")
      ->expected(1);
  command
      ->add_option("--surface-z", options->surface_z,
                   "Bed surface height, m (default: the trajectory's surface_z; none: no bed)")
      ->expected(1);
  command
      ->add_option("--exposure", options->settings.exposure,
                   "Exposure, fraction of the frame interval (motion blur)")
      ->capture_default_str();
  command->add_option("--noise", options->settings.noise, "Noise sigma, fraction of full scale")
      ->capture_default_str();
  command->add_option("--seed", options->settings.seed, "Seed of texture and noise")
      ->capture_default_str();
  set_action(*command, [options] { run(*options); });
}

#else

void add_synth_frames_command(CLI::App& app) {
  add_command_needing_opencv(app, "synth-frames", kDescription);
}

#endif

}  // namespace gdrag::cli
