#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/imu/drop_record.hpp"
#include "gdrag/imu/launch_wrap.hpp"
#include "gdrag/imu/synthetic_imu.hpp"
#include "gdrag/imu/units.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::cli {

void add_synth_imu_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "synth-imu", "Turn a trajectory (or a generated drop-tower record) into MetaWear files");
  struct Options {
    std::string trajectory, out, layout = "metabase-ios", stamps = "logged";
    bool drop_record = false, lab = false;
    std::uint64_t seed = 1;
    std::vector<double> lever_arm;
    imu::DropRecordParameters record;
    std::optional<double> wrap_still;
    imu::LaunchWrap wrap;
    imu::SensorModel sensor;
  };
  auto o = std::make_shared<Options>();
  command->add_option("TRAJ", o->trajectory,
                      "Trajectory CSV with orientation and angular velocity");
  command->add_option("--out", o->out, "Output folder")->required();
  command->add_option("--seed", o->seed, "Seed of the sensor errors")->capture_default_str();
  command->add_option("--layout", o->layout, "File layout: metabase-ios, metabase-android, sdk")
      ->capture_default_str();
  command->add_option("--stamps", o->stamps, "Time stamps: logged or streamed")
      ->capture_default_str();
  command->add_option("--lever-arm", o->lever_arm, "Sensor offset from the centre, body frame, m")
      ->delimiter(',')
      ->expected(3);
  command->add_option("--clock-error", o->sensor.clock_error, "Relative error of the sensor clock")
      ->capture_default_str();
  command->add_flag("--drop-record", o->drop_record,
                    "Generate the known-truth record instead of reading TRAJ (writes truth.csv)");
  command->add_option("--wrap-still", o->wrap_still,
                      "Put TRAJ (a simulated impact that starts moving) inside a launch record: "
                      "this many s held still, then release (g = 0), push, free flight, TRAJ, "
                      "stop, rest (writes truth.csv)");
  command
      ->add_option("--wrap-flight", o->wrap.flight_height,
                   "With --wrap-still: m of free flight before TRAJ's first sample")
      ->capture_default_str();
  command->add_flag("--lab", o->lab, "With --drop-record: a lab run at 1 g, no capsule drop");
  command->add_option("--v0", o->record.launch_speed, "With --drop-record: launch speed, m/s")
      ->capture_default_str();
  command
      ->add_option("--bulk-density", o->record.bulk_density,
                   "With --drop-record: bed bulk density, kg/m³")
      ->capture_default_str();
  set_action(*command, [o] {
    if (o->drop_record == !o->trajectory.empty())
      fail("synth-imu: give either a trajectory file or --drop-record");
    if (o->wrap_still && o->drop_record)
      fail("synth-imu: --wrap-still wraps a trajectory file; --drop-record makes its own record");
    if (!o->lever_arm.empty())
      o->sensor.lever_arm = Vec3(o->lever_arm[0], o->lever_arm[1], o->lever_arm[2]);
    o->sensor.stamps = imu::parse_stamp_behaviour(o->stamps);
    const imu::MetaWearLayout layout = imu::parse_layout(o->layout);
    io::Trajectory truth;
    if (o->drop_record) {
      o->record.microgravity = !o->lab;
      truth = imu::synthesize_drop_record(o->record);
      io::ensure_directory(o->out);
      io::write_trajectory(std::filesystem::path(o->out) / "truth.csv", truth);
    } else if (o->wrap_still) {
      o->wrap.still_duration = *o->wrap_still;
      truth = imu::wrap_in_launch(io::read_trajectory(o->trajectory), o->wrap);
      io::ensure_directory(o->out);
      io::write_trajectory(std::filesystem::path(o->out) / "truth.csv", truth);
    } else {
      truth = io::read_trajectory(o->trajectory);
    }
    const imu::SyntheticImu synthetic = imu::synthesize_imu(truth, o->sensor, o->seed);
    imu::write_synthetic_imu(o->out, synthetic, layout);
    fmt::print(
        "{} accelerometer and {} gyroscope samples ({} layout, {} stamps) written to "
        "{}/accelerometer.csv and gyroscope.csv\n",
        synthetic.accelerometer.values.size(), synthetic.gyroscope.values.size(), o->layout,
        o->stamps, o->out);
    fmt::print(
        "drawn biases: accelerometer ({:.4f}, {:.4f}, {:.4f}) g, gyroscope ({:.3f}, "
        "{:.3f}, {:.3f}) deg/s\n",
        synthetic.accelerometer_bias.x() / imu::kStandardGravity,
        synthetic.accelerometer_bias.y() / imu::kStandardGravity,
        synthetic.accelerometer_bias.z() / imu::kStandardGravity,
        synthetic.gyroscope_bias.x() / imu::kRadiansPerDegree,
        synthetic.gyroscope_bias.y() / imu::kRadiansPerDegree,
        synthetic.gyroscope_bias.z() / imu::kRadiansPerDegree);
  });
}

}  // namespace gdrag::cli
