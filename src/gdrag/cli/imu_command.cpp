#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/imu/imu_pipeline.hpp"
#include "gdrag/imu/samples_output.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/gnuplot.hpp"

namespace gdrag::cli {
namespace {

std::string phase_text(const std::optional<imu::PhaseTime>& phase) {
  return phase ? fmt::format("{:.4f} ± {:.4f} s", phase->time, phase->uncertainty) : "none";
}

}  // namespace

void add_imu_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "imu", "Reconstruct a trajectory from MetaWear accelerometer and gyroscope files");
  struct Options {
    std::string accelerometer, gyroscope, out;
    std::vector<double> lever_arm;
    imu::ImuRunOptions run;
  };
  auto options = std::make_shared<Options>();
  command->add_option("--acc", options->accelerometer, "Accelerometer CSV (g)")->required();
  command->add_option("--gyro", options->gyroscope, "Gyroscope CSV (deg/s)")->required();
  command->add_option("--out", options->out, "Output folder")->required();
  command
      ->add_option("--lab-gravity", options->run.strapdown.lab_gravity,
                   "Gravity at rest in the lab, m/s²")
      ->capture_default_str();
  command
      ->add_option("--lever-arm", options->lever_arm,
                   "Sensor position from the sphere's centre in the sensor frame, m: X,Y,Z")
      ->delimiter(',')
      ->expected(3);
  command->add_option("--mass", options->run.mass, "Projectile mass, kg (for the sidecar)");
  command->add_option("--diameter", options->run.diameter, "Projectile diameter, m");
  command->add_option("--bulk-density", options->run.bulk_density, "Bed bulk density, kg/m³");
  command
      ->add_option("--stamp-tolerance", options->run.clock.stamp_tolerance,
                   "How far time stamps may stray from the rebuilt clock, s")
      ->capture_default_str();
  command
      ->add_option("--fill-gaps", options->run.clock.fill_gaps,
                   "Bridge gaps in the samples (dropped packets) up to this long by "
                   "interpolation, s; the bridged samples are marked in samples.csv "
                   "(default: refuse every gap)")
      ->check(CLI::NonNegativeNumber);
  set_action(*command, [options] {
    Options& o = *options;
    if (!o.lever_arm.empty())
      o.run.strapdown.lever_arm = Vec3(o.lever_arm[0], o.lever_arm[1], o.lever_arm[2]);
    // The samples first: a record without a drop still gives them.
    const imu::ImuRecord record = imu::read_imu_record(o.accelerometer, o.gyroscope, o.run.clock);
    const std::filesystem::path out(o.out);
    io::ensure_directory(out);
    imu::write_samples(out / "samples.csv", record);
    for (const std::string& warning : record.alignment.warnings)
      fmt::print(stderr, "warning: {}\n", warning);
    const bool plot = io::gnuplot_available();
    std::optional<imu::ImuRun> found;
    try {
      found = imu::process_imu_record(record, o.accelerometer, o.gyroscope, o.run);
    } catch (const UserError& e) {
      if (plot) imu::plot_samples(out / "samples.png", record, nullptr);
      fail("{}\n(the samples are in {}{}, for a look at what the record holds)", e.what(),
           (out / "samples.csv").string(), plot ? " and samples.png" : "");
    }
    const imu::ImuRun& run = *found;
    imu::write_imu_run(out, run);
    if (plot) imu::plot_samples(out / "samples.png", run.record, &run.phases);
    const imu::StreamAlignment& streams = run.record.alignment;
    const io::Trajectory& trajectory = run.reconstruction.trajectory;
    fmt::print(
        "streams: accelerometer {:.2f} Hz, gyroscope {:.2f} Hz, gyroscope starts at "
        "{:.5f} s ({})\n",
        streams.accelerometer_rate, streams.gyroscope_rate, streams.gyroscope_start,
        streams.refined_by_correlation ? "refined by correlation" : "from the epochs");
    fmt::print("{} run: release {}, launch {}, impact {}, stop {}, landing {}\n",
               run.phases.microgravity ? "drop-tower" : "lab", phase_text(run.phases.release),
               phase_text(run.phases.launch), phase_text(run.phases.impact),
               phase_text(run.phases.stop), phase_text(run.phases.landing));
    const imu::StrapdownDiagnostics& d = run.reconstruction.diagnostics;
    if (d.clipped_accelerometer_samples + d.clipped_gyroscope_samples > 0)
      fmt::print(
          "warning: {} accelerometer and {} gyroscope samples of the motion are at the "
          "sensor's range (clipped); the trajectory is unreliable there\n",
          d.clipped_accelerometer_samples, d.clipped_gyroscope_samples);
    if (streams.accelerometer_gaps_bridged + streams.gyroscope_gaps_bridged > 0)
      fmt::print("bridged {} accelerometer and {} gyroscope gaps ({} rows marked in samples.csv)\n",
                 streams.accelerometer_gaps_bridged, streams.gyroscope_gaps_bridged,
                 std::count(run.record.bridged.begin(), run.record.bridged.end(), true));
    fmt::print("impact speed {:.4f} m/s; {} samples to {:.4f} s written to {}/trajectory.csv\n",
               *trajectory.meta.v0, trajectory.samples.size(), trajectory.samples.back().time,
               o.out);
  });
}

}  // namespace gdrag::cli
