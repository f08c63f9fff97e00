#pragma once
// `gdrag align`: the time offset between an IMU trajectory and a camera track of the same run,
// and how far they disagree once aligned. Only the height z is compared: the IMU's horizontal
// axes follow the sensor's unobservable heading, and the camera's origin is its own, so a
// constant height offset is fitted along with the time offset.
#include <cstddef>

#include "gdrag/io/json_file.hpp"
#include "gdrag/io/trajectory.hpp"

namespace gdrag::imu {

struct TrajectoryAlignment {
  double time_offset = 0.0;           // s: camera time + offset = IMU time
  double height_offset = 0.0;         // m: camera z − IMU z, on average
  double rms_disagreement = 0.0;      // m, in z after alignment
  double largest_disagreement = 0.0;  // m
  std::size_t compared_samples = 0;
};

// Searches every offset that keeps the whole camera track inside the IMU record, on a grid of
// the IMU's step, then refines by golden-section search. A camera track that does not move or
// is longer than the IMU record is a UserError.
TrajectoryAlignment align_trajectories(const io::Trajectory& imu, const io::Trajectory& camera);

io::Json to_json(const TrajectoryAlignment& alignment);

}  // namespace gdrag::imu
