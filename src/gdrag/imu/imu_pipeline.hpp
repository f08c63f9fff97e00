#pragma once
// `gdrag imu` as a library call: MetaWear files → one record (DIR/samples.csv) → phases →
// strapdown → the trajectory currency (DIR/trajectory.csv + .json) and DIR/phases.json.
#include <filesystem>
#include <optional>

#include "gdrag/imu/imu_record.hpp"
#include "gdrag/imu/phase_detection.hpp"
#include "gdrag/imu/strapdown.hpp"

namespace gdrag::imu {

struct ImuRunOptions {
  ClockOptions clock;
  StrapdownOptions strapdown;
  std::optional<double> mass;          // kg, copied into the sidecar
  std::optional<double> diameter;      // m
  std::optional<double> bulk_density;  // kg/m³
};

struct ImuRun {
  ImuRecord record;
  Phases phases;
  Reconstruction reconstruction;  // its trajectory's sidecar is complete
};

// The two files on the accelerometer's clock: the first stage, which needs no drop in the record.
ImuRecord read_imu_record(const std::filesystem::path& accelerometer,
                          const std::filesystem::path& gyroscope, const ClockOptions& options);

// The phases, the strapdown and the trajectory's sidecar (which names the two files).
ImuRun process_imu_record(ImuRecord record, const std::filesystem::path& accelerometer,
                          const std::filesystem::path& gyroscope, const ImuRunOptions& options);

// Both stages.
ImuRun process_imu_files(const std::filesystem::path& accelerometer,
                         const std::filesystem::path& gyroscope, const ImuRunOptions& options);

// DIR/trajectory.csv (+ .json) and DIR/phases.json; the samples are samples_output's.
void write_imu_run(const std::filesystem::path& dir, const ImuRun& run);

}  // namespace gdrag::imu
