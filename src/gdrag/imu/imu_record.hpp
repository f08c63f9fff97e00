#pragma once
// One IMU record on one time grid: the accelerometer's samples, with the gyroscope's resampled
// onto them. Time is in seconds from the first accelerometer sample.
#include <cstddef>
#include <string>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/imu/metawear_file.hpp"
#include "gdrag/imu/sample_clock.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::imu {

struct StreamAlignment {
  double accelerometer_rate = 0.0;  // Hz
  double gyroscope_rate = 0.0;      // Hz
  // Gyroscope sample 0 on the accelerometer clock: from the fitted epochs, then refined.
  double gyroscope_start_from_epochs = 0.0;  // s
  double gyroscope_start = 0.0;              // s
  bool refined_by_correlation = false;
  double correlation = 0.0;  // peak normalised correlation of the event signals
  std::size_t accelerometer_rows_outside_gyroscope = 0;
  bool accelerometer_truncated_row_dropped = false;
  bool gyroscope_truncated_row_dropped = false;
  std::size_t accelerometer_samples_per_stamp = 1;  // samples of one packet sharing a stamp
  std::size_t gyroscope_samples_per_stamp = 1;
  std::size_t accelerometer_gaps_bridged = 0;  // with ClockOptions::fill_gaps
  std::size_t gyroscope_gaps_bridged = 0;
  std::vector<std::string> warnings;  // e.g. a stream too slow to resolve an impact
};

// Below this rate a stream resolves the launch push (about 20 ms at the paper's 10 g) with
// fewer than 10 samples; the paper records both sensors at 1600 Hz. Assumed.
inline constexpr double kSlowestImpactRate = 500.0;  // Hz

struct ImuRecord {
  std::vector<double> time;            // s from the first accelerometer sample, uniform
  std::vector<Vec3> specific_force;    // sensor frame, m/s²
  std::vector<Vec3> angular_velocity;  // sensor frame, rad/s
  // The row's accelerometer sample, or a gyroscope sample it is interpolated from, was put back
  // across a gap.
  std::vector<bool> bridged;
  StreamAlignment alignment;
  double step() const { return time.size() > 1 ? time[1] - time[0] : 0.0; }
};

// Bridges gaps where the options allow, rebuilds both clocks, places the gyroscope on the
// accelerometer's clock by their first epochs, refines that by cross-correlating sharp events
// (|a| against |dω/dt|), and keeps the accelerometer samples that the gyroscope covers, with the
// gyroscope interpolated onto them (the streams may run at different rates). Streams of
// different lengths are cut to their overlap; an overlap of under half a second is a UserError.
ImuRecord combine_streams(MetaWearRecord accelerometer, MetaWearRecord gyroscope,
                          const ClockOptions& options = {});

io::Json to_json(const StreamAlignment& alignment);

}  // namespace gdrag::imu
