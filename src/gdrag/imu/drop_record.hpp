#pragma once
// A known-truth record of one run, for testing the IMU chain end to end: the projectile held
// still at 1 g, the capsule released (drop tower) or not (lab), the spring launch straight down,
// free flight, penetration with m v̇ = m g − γ v² (g = 0 in the falling capsule), a stop at the
// container floor, rest, and the capsule's landing. The projectile tumbles: its body rotates
// about two body axes at once, at a rate proportional to its speed.
// Every phase is in closed form (the push and the stop are sin² pulses), sampled uniformly.
#include "gdrag/core/vec.hpp"
#include "gdrag/imu/capsule_profile.hpp"
#include "gdrag/io/trajectory.hpp"

namespace gdrag::imu {

struct DropRecordParameters {
  bool microgravity = true;
  double lab_gravity = 9.81;          // m/s²
  double still_duration = 0.4;        // s at 1 g before the release (or the lab launch)
  double hold_duration = 0.5;         // s from the release to the launch (the paper's 0.5 s)
  double launch_speed = 1.0;          // m/s at the end of the spring's push
  double push_peak = 10.0 * 9.80665;  // m/s², largest push acceleration (the sensor clips at 16 g)
  double flight_height = 0.05;        // m from the end of the push to the bed surface, assumed
  double mass = 0.01572;              // kg (the paper's projectile)
  double diameter = 0.032;            // m
  double bulk_density = 70.0;         // kg/m³ (P9270)
  double drag_coefficient = 1.2;      // C_gd = γ / (ρ_b A)
  double stop_depth = 0.134;          // m below the surface: d/2 above the floor of a 0.15 m bed
  double stop_duration = 0.015;       // (at least: its peak stays within push_peak)
                                      // s of the stop at the floor
  double rest_duration = 0.2;         // s at rest before the capsule lands (or the lab record ends)
  double after_landing = 0.2;         // s recorded after the braking (lab: after the rest)
  double spin_rate = 15.0;            // rad/s at the launch speed
  double sample_rate = 8000.0;        // Hz of the truth samples
  CapsuleProfile capsule;             // release and landing times are set by the generator
  Quat initial_orientation = Quat(Eigen::AngleAxisd(0.4, Vec3(1.0, 1.0, 0.0).normalized()));

  double drag() const;  // γ, kg/m
};

// The truth: lab frame, z up, bed surface at z = 0; ω in the lab frame; q turns body into lab;
// meta carries mass, diameter, bulk_density, gravity, surface_z, floor_z, v0 (the speed at the
// surface), and extra "capsule" (see capsule_profile.hpp) and "drag" (γ).
io::Trajectory synthesize_drop_record(const DropRecordParameters& parameters);

}  // namespace gdrag::imu
