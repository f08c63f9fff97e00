#pragma once
// Units of the MetaWear files: accelerations in g, angular rates in deg/s. Inside gdrag all is SI.
#include <numbers>

namespace gdrag::imu {

// The g that the MetaWear firmware (Bosch BMI160) uses to scale its accelerometer output.
inline constexpr double kStandardGravity = 9.80665;  // m/s²
inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

}  // namespace gdrag::imu
