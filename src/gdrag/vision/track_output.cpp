#include "gdrag/vision/track_output.hpp"

#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"
#include "gdrag/vision/side_camera.hpp"

namespace gdrag::vision {

io::Trajectory track_trajectory(const TrackResult& result, const TrackSettings& settings) {
  const SideCamera camera{settings.scale,
                          settings.origin_px.value_or(result.tracked.front().fit.centre)};
  io::Trajectory trajectory;
  trajectory.fields = {false, false, false, false, false};
  for (const TrackedFrame& frame : result.tracked) {
    io::TrajectorySample sample;
    sample.time = frame.time;
    sample.position = Vec3(camera.lab_x(frame.fit.centre.x), 0.0, camera.lab_z(frame.fit.centre.y));
    trajectory.samples.push_back(sample);
  }
  io::TrajectoryMeta& meta = trajectory.meta;
  meta.diameter = 2 * settings.radius;
  if (settings.surface_y_px) meta.surface_z = camera.lab_z(*settings.surface_y_px);
  meta.extra["source"] = "camera track";
  meta.extra["frames"] = result.source;
  meta.extra["fps"] = settings.fps;
  meta.extra["scale_px_per_m"] = settings.scale;
  meta.extra["origin_px"] = {camera.origin_px.x, camera.origin_px.y};
  meta.extra["missing_frames"] = result.missing;
  meta.extra["untracked_frames"] = result.untracked;
  return trajectory;
}

void write_positions(const std::filesystem::path& csv, const TrackResult& result) {
  io::write_file_atomically(csv, [&](std::ostream& out) {
    io::CsvWriter writer(out, {"frame", "time", "x_px", "y_px", "radius_px", "score"});
    for (const TrackedFrame& f : result.tracked) {
      writer.row(f.number, f.time, f.fit.centre.x, f.fit.centre.y, f.fit.radius_px, f.fit.score);
    }
  });
}

}  // namespace gdrag::vision
