#pragma once
// MetaWear sensor files as MetaBase and the MetaWear SDK write them: one file per sensor, one row
// per sample, values printed with 3 decimals in g (accelerometer) or deg/s (gyroscope).
//   MetaBase iOS/macOS:  epoc (ms),timestamp (-0700),elapsed (s),x-axis (g),y-axis (g),z-axis (g)
//   MetaBase Android:    epoch (ms),time (+01:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)
//   SDK:                 no header; epoch (ms),elapsed (ms),x,y,z
// The reader finds the columns by name, so any header with an epoch column and x/y/z-axis
// columns is accepted; a unit in a column name must be the sensor's own.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gdrag/core/vec.hpp"

namespace gdrag::imu {

enum class SensorKind { accelerometer, gyroscope };
enum class MetaWearLayout { metabase_ios, metabase_android, sdk };

std::string_view unit_of(SensorKind kind);  // "g" or "deg/s"
// The MetaWear C's full-scale range at its widest setting, SI: 16 g or 2000 deg/s.
double sensor_range(SensorKind kind);
std::string_view layout_name(MetaWearLayout layout);
// "metabase-ios", "metabase-android" or "sdk"; anything else is a UserError.
MetaWearLayout parse_layout(std::string_view name);

struct MetaWearRecord {
  std::filesystem::path source;
  SensorKind kind = SensorKind::accelerometer;
  MetaWearLayout layout = MetaWearLayout::sdk;
  std::vector<double> epoch_ms;    // the time stamps as written (coarse, see sample_clock.hpp)
  std::vector<Vec3> values;        // SI: m/s² or rad/s, sensor frame
  std::vector<std::size_t> lines;  // the file line of each sample, for messages
  std::vector<bool> bridged;       // put back by interpolation across a gap (bridge_gaps)
  bool truncated_last_row_dropped = false;
};

// Reads one sensor file. A last row with too few cells (a record cut off while writing) is
// dropped and flagged; any other damaged row, a missing column, a foreign unit or values beyond
// the sensor's range is a UserError naming the file, line or column.
MetaWearRecord read_metawear(const std::filesystem::path& file, SensorKind kind);

// Writes samples (SI values, converted to g or deg/s and printed with 3 decimals) atomically.
void write_metawear(const std::filesystem::path& file, SensorKind kind, MetaWearLayout layout,
                    const std::vector<double>& epoch_ms, const std::vector<Vec3>& values);

}  // namespace gdrag::imu
