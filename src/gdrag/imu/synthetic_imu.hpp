#pragma once
// A synthetic MetaWear C: turns a trajectory (with orientation and angular velocity) into the
// accelerometer and gyroscope files the sensor and MetaBase would give, with the sensor's
// failings: per-axis bias and scale error, white noise, a clock that runs off its nominal rate,
// range clipping, 3-decimal printing, coarse time stamps (logger ticks or shared packet stamps),
// and two streams that start and end at different moments.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/imu/metawear_file.hpp"
#include "gdrag/io/trajectory.hpp"

namespace gdrag::imu {

enum class StampBehaviour { logged, streamed };
StampBehaviour parse_stamp_behaviour(std::string_view name);  // "logged" or "streamed"

// Defaults: the MetaWear C's BMI160 at the paper's 1600 Hz; error sizes are assumed for a
// pre-calibrated board (see docs/imu.md).
struct SensorModel {
  double rate = 1600.0;               // Hz, nominal, both streams
  double clock_error = 3e-4;          // relative: true rate = rate · (1 + error)
  double gyroscope_delay = 0.0029;    // s from accelerometer sample 0 to gyroscope sample 0
  double gyroscope_shortfall = 0.05;  // s the gyroscope stops before the accelerometer
  double accelerometer_noise = 0.003 * 9.80665;            // m/s² rms per sample
  double gyroscope_noise = 0.1 * 0.017453292519943295;     // rad/s rms per sample
  double accelerometer_bias = 0.01 * 9.80665;              // m/s², σ per axis
  double gyroscope_bias = 0.5 * 0.017453292519943295;      // rad/s, σ per axis
  double scale_error = 0.002;                              // σ per axis, both sensors
  double accelerometer_range = 16.0 * 9.80665;             // m/s²
  double gyroscope_range = 2000.0 * 0.017453292519943295;  // rad/s
  Vec3 lever_arm = Vec3::Zero();  // sensor position from the centre, body frame, m
  StampBehaviour stamps = StampBehaviour::logged;
  double logger_tick = 1.465e-3;   // s between logger time stamps
  std::size_t packet_samples = 3;  // samples sharing one host stamp when streamed, assumed
  double host_latency = 0.004;     // s, largest BLE/host delay when streamed, assumed
  double start_epoch = 1.7e9;      // s, Unix time of accelerometer sample 0
};

struct SensorStreamSamples {
  std::vector<double> epoch_ms;
  std::vector<Vec3> values;  // SI, clipped, before printing
};

struct SyntheticImu {
  SensorStreamSamples accelerometer;
  SensorStreamSamples gyroscope;
  Vec3 accelerometer_bias = Vec3::Zero();  // the drawn errors, for checking
  Vec3 gyroscope_bias = Vec3::Zero();
};

// The effective gravity comes from meta.extra "capsule" when present (a drop-tower record),
// otherwise from meta.gravity; the trajectory needs acceleration (or velocity) columns.
// Accelerometer sample 0 is at the trajectory's first time.
SyntheticImu synthesize_imu(const io::Trajectory& truth, const SensorModel& model,
                            std::uint64_t seed);

// DIR/accelerometer.csv and DIR/gyroscope.csv.
void write_synthetic_imu(const std::filesystem::path& dir, const SyntheticImu& imu,
                         MetaWearLayout layout);

}  // namespace gdrag::imu
