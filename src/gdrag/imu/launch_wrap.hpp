#pragma once
// A simulated impact starts already moving, just above the bed, and may end still moving (at d/2
// above the floor). The IMU reconstruction needs the experiment's known states around it: held
// still (attitude, gyroscope bias), the falling capsule (drop tower), free flight
// (accelerometer bias) and rest after the stop (drift). wrap_in_launch() puts the impact
// inside such a record, continuously in position, velocity, orientation and angular velocity:
//
//   still at the lab gravity → [release, held in the falling capsule] → spring push (sin²) →
//   free flight → the impact as given → a sin² stop if it ends moving → rest → [capsule landing]
//
// g = 0 in the impact's sidecar makes a drop-tower record (the sensor feels the lab gravity while
// the capsule hangs and when it lands); any other gravity a lab run at that gravity.
#include "gdrag/imu/capsule_profile.hpp"
#include "gdrag/io/trajectory.hpp"

namespace gdrag::imu {

struct LaunchWrap {
  double still_duration = 0.3;        // s held still before the release (or the lab launch)
  double hold_duration = 0.5;         // s from the release to the launch (the paper's 0.5 s)
  double push_peak = 10.0 * 9.80665;  // m/s² at the push's peak, as in the drop record
  double flight_height = 0.05;        // m of free flight before the impact's first sample,
                                      // *assumed*; at g > 0 at most 3/4 of v²/2g
  double stop_duration = 0.015;       // s, at least (its peak stays within push_peak)
  double rest_duration = 0.2;         // s at rest after the stop
  double after_landing = 0.2;         // s recorded after the capsule's braking (lab: rest)
  double lab_gravity = 9.81;          // m/s² felt while held in a drop-tower record
  double sample_rate = 8000.0;        // Hz of the added samples
  CapsuleProfile capsule;             // braking shape; times set by the wrapper
};

// The impact needs velocity and acceleration columns, at least 2 samples, a gravity in its
// sidecar and a first velocity pointing down. Orientation and angular velocity are used when
// present (identity and zero otherwise). The result keeps the impact's positions and its
// sidecar (the extra key "wrap" gives time_offset — add it to the impact's times —, launch_time,
// entry_time and stop_time; "capsule" the drop-tower profile); it has no force columns.
io::Trajectory wrap_in_launch(const io::Trajectory& impact, const LaunchWrap& wrap);

}  // namespace gdrag::imu
