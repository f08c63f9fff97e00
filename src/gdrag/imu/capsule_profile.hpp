#pragma once
// Gravity as the projectile feels it in a drop-tower capsule, in the capsule's frame:
// −g ẑ while the capsule hangs, 0 while it falls, and −B(t) ẑ while it brakes in the
// deceleration container, B rising to a peak and settling at g (a lab run: −g ẑ throughout).
// Kept in a trajectory's sidecar under "capsule", so that synth-imu can turn a whole
// drop-tower record back into sensor readings.
#include <optional>
#include <string>

#include "gdrag/core/vec.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::imu {

struct CapsuleProfile {
  double lab_gravity = 9.81;             // m/s²
  std::optional<double> release;         // s; none in a lab run
  std::optional<double> landing;         // s; the braking starts
  double landing_duration = 0.15;        // s, assumed
  double landing_peak = 25.0 * 9.80665;  // m/s² above the ramp to g, assumed (clips at 16 g)

  Vec3 effective_gravity(double time) const;
};

io::Json to_json(const CapsuleProfile& capsule);
CapsuleProfile capsule_from_json(const io::Json& json, const std::string& source);

}  // namespace gdrag::imu
