#include "gdrag/imu/imu_pipeline.hpp"

#include <utility>

#include "gdrag/imu/lever_arm.hpp"
#include "gdrag/imu/signal.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::imu {
namespace {

// The record starts with the projectile at rest for at least this long (see phase_detection).
constexpr double kStillAtStart = 0.1;  // s

}  // namespace

ImuRecord read_imu_record(const std::filesystem::path& accelerometer,
                          const std::filesystem::path& gyroscope, const ClockOptions& options) {
  return combine_streams(read_metawear(accelerometer, SensorKind::accelerometer),
                         read_metawear(gyroscope, SensorKind::gyroscope), options);
}

ImuRun process_imu_files(const std::filesystem::path& accelerometer,
                         const std::filesystem::path& gyroscope, const ImuRunOptions& options) {
  return process_imu_record(read_imu_record(accelerometer, gyroscope, options.clock), accelerometer,
                            gyroscope, options);
}

ImuRun process_imu_record(ImuRecord record, const std::filesystem::path& accelerometer,
                          const std::filesystem::path& gyroscope, const ImuRunOptions& options) {
  ImuRun run;
  run.record = std::move(record);
  // Phases are found at the centre: an off-centre sensor on a spinning sphere reads a
  // centripetal part that would hide the free flight.
  run.phases =
      detect_phases(record_at_centre(run.record, options.strapdown.lever_arm, kStillAtStart));
  run.reconstruction = reconstruct(run.record, run.phases, options.strapdown);

  io::Trajectory& trajectory = run.reconstruction.trajectory;
  io::TrajectoryMeta& meta = trajectory.meta;
  meta.mass = options.mass;
  meta.diameter = options.diameter;
  meta.bulk_density = options.bulk_density;
  // The bed surface is where the impact starts: its height and the speed there.
  std::vector<double> times, heights, speeds;
  for (const auto& s : trajectory.samples) {
    times.push_back(s.time);
    heights.push_back(s.position.z());
    speeds.push_back(s.velocity.norm());
  }
  const double impact = run.phases.impact->time;
  meta.surface_z = interpolate(times, heights, impact);
  meta.v0 = interpolate(times, speeds, impact);
  meta.extra["source"] = "imu";
  // The impact the phases found: `gdrag fit` starts there unless told otherwise.
  meta.extra["impact_time"] = impact;
  meta.extra["impact_time_uncertainty"] = run.phases.impact->uncertainty;
  meta.extra["accelerometer_file"] = accelerometer.string();
  meta.extra["gyroscope_file"] = gyroscope.string();
  meta.extra["streams"] = to_json(run.record.alignment);
  meta.extra["strapdown"] = to_json(run.reconstruction.diagnostics);
  meta.extra["lever_arm"] =
      io::Json::array({options.strapdown.lever_arm.x(), options.strapdown.lever_arm.y(),
                       options.strapdown.lever_arm.z()});
  return run;
}

void write_imu_run(const std::filesystem::path& dir, const ImuRun& run) {
  io::ensure_directory(dir);
  io::Trajectory trajectory = run.reconstruction.trajectory;
  // The sidecar names the two files as seen from its own folder.
  for (const char* key : {"accelerometer_file", "gyroscope_file"})
    if (trajectory.meta.extra.contains(key))
      trajectory.meta.extra[key] =
          io::relative_to(trajectory.meta.extra[key].get<std::string>(), dir);
  io::write_trajectory(dir / "trajectory.csv", trajectory);
  io::write_json(dir / "phases.json", to_json(run.phases));
}

}  // namespace gdrag::imu
