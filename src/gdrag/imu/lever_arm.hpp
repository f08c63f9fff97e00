#pragma once
// A sensor off the sphere's centre by r (sensor frame) feels, besides the centre's specific
// force, the tangential and centripetal accelerations of its own circle:
//   f_sensor = f_centre + ω̇ × r + ω × (ω × r).
// This moves the readings to the centre; ω̇ comes from central differences of ω.
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/imu/imu_record.hpp"

namespace gdrag::imu {

// `rate` is the bias-free angular velocity on the same grid as `force`.
std::vector<Vec3> specific_force_at_centre(const std::vector<Vec3>& force,
                                           const std::vector<Vec3>& rate, double step,
                                           const Vec3& lever_arm);

// The record with its specific force moved to the centre, the gyroscope bias taken as the mean
// rate over the first `still_duration` (the record starts at rest). For phase detection.
ImuRecord record_at_centre(const ImuRecord& record, const Vec3& lever_arm, double still_duration);

}  // namespace gdrag::imu
