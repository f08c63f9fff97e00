#include <string>

#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/imu/trajectory_alignment.hpp"

namespace gdrag::cli {

void add_align_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "align", "Time offset between an IMU trajectory and a camera track, and their disagreement");
  auto imu_file = std::make_shared<std::string>();
  auto camera_file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  command->add_option("IMU_TRAJ", *imu_file, "Trajectory from `gdrag imu`")->required();
  command->add_option("CAMERA_TRAJ", *camera_file, "Trajectory from `gdrag track`")->required();
  command->add_option("--out", *out, "Write the result to this JSON file");
  set_action(*command, [=] {
    const imu::TrajectoryAlignment a =
        imu::align_trajectories(io::read_trajectory(*imu_file), io::read_trajectory(*camera_file));
    if (!out->empty()) io::write_json(*out, imu::to_json(a));
    fmt::print("camera time + {:.6f} s = IMU time; camera z − IMU z = {:.6f} m\n", a.time_offset,
               a.height_offset);
    fmt::print("disagreement in z over {} samples: rms {:.3g} m, largest {:.3g} m\n",
               a.compared_samples, a.rms_disagreement, a.largest_disagreement);
  });
}

}  // namespace gdrag::cli
