#pragma once
// Strapdown reconstruction of the projectile's path from an IMU record and its phases:
//  1. gyroscope bias: the mean rate while the projectile is held still;
//  2. lever arm: the specific force moved from the sensor to the centre,
//     f_centre = f − ω̇ × r − ω × (ω × r);
//  3. accelerometer bias: the mean specific force where it must be zero (held in the falling
//     capsule, free flight); scale: |f| at rest must equal the lab gravity;
//  4. attitude: the still period's specific force points up (+z); yaw is not observable, so the
//     lab x axis is the sensor's own heading at rest;
//  5. orientation: q̇ = ½ q ⊗ (0, ω) at second order (the midpoint rate over each step, applied
//     as an exact rotation), in double precision;
//  6. acceleration a = R f + g of the phase (−g ẑ in the lab, 0 in the falling capsule);
//     velocity and position by the trapezoid rule from rest just before the launch;
//  7. drift: when the projectile comes to rest, the velocity left over there is removed as a
//     constant acceleration error since the launch, and the rest is held at zero velocity.
#include "gdrag/imu/imu_record.hpp"
#include "gdrag/imu/phase_detection.hpp"
#include "gdrag/io/trajectory.hpp"

namespace gdrag::imu {

struct StrapdownOptions {
  double lab_gravity = 9.81;      // m/s², the paper's g_E (assumed for the local value)
  Vec3 lever_arm = Vec3::Zero();  // sensor position from the sphere's centre, sensor frame, m
};

struct StrapdownDiagnostics {
  Vec3 gyroscope_bias = Vec3::Zero();      // rad/s
  Vec3 accelerometer_bias = Vec3::Zero();  // m/s²
  bool accelerometer_bias_measured = false;
  double scale_correction = 1.0;  // applied to the specific force
  bool rest_correction = false;
  Vec3 velocity_at_rest = Vec3::Zero();  // m/s, removed by the drift correction
  // Samples of the reconstructed span at the sensor's range: the reading there is a bound only.
  std::size_t clipped_accelerometer_samples = 0;
  std::size_t clipped_gyroscope_samples = 0;
};

struct Reconstruction {
  io::Trajectory trajectory;  // lab frame, z up; ω in the lab frame; q turns sensor into lab
  StrapdownDiagnostics diagnostics;
};

Reconstruction reconstruct(const ImuRecord& record, const Phases& phases,
                           const StrapdownOptions& options = {});

io::Json to_json(const StrapdownDiagnostics& diagnostics);

}  // namespace gdrag::imu
