#pragma once
// The raw samples of a record on its one clock, written before any phase is looked for, so that a
// record without a drop (or whose phases are not found) still gives its data:
//   samples.csv  time,ax,ay,az,wx,wy,wz,bridged   s from the first accelerometer sample; m/s²
//                and rad/s in the sensor frame; bridged = 1 where a gap was filled
//   samples.png  |a| (g) and |ω| (rad/s) against time, with the detected phases marked
#include <filesystem>

#include "gdrag/imu/imu_record.hpp"
#include "gdrag/imu/phase_detection.hpp"

namespace gdrag::imu {

void write_samples(const std::filesystem::path& file, const ImuRecord& record);

// `phases` may be null (none found): the figure then shows the samples alone.
void plot_samples(const std::filesystem::path& file, const ImuRecord& record, const Phases* phases);

}  // namespace gdrag::imu
