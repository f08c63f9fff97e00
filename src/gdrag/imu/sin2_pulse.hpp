#pragma once
// The smooth push and stop of the synthetic records: an acceleration pulse a(τ) = A sin²(πτ/T)
// over 0 ≤ τ ≤ T, which gains the speed A T / 2 in all. Closed form, so that the synthetic
// sensor readings are exact.
#include <cmath>
#include <numbers>

namespace gdrag::imu {

// Motion along a path (forward positive) at one instant.
struct PathState {
  double distance = 0.0;
  double speed = 0.0;
  double acceleration = 0.0;
};

// Distance and speed gained by τ into the pulse of `duration` and `peak`, from rest.
inline PathState sin2_pulse(double tau, double duration, double peak) {
  constexpr double kPi = std::numbers::pi;
  const double w = 2.0 * kPi / duration;
  const double s = std::sin(kPi * tau / duration);
  return {peak * (tau * tau / 4.0 + (std::cos(w * tau) - 1.0) / (2.0 * w * w)),
          peak * (tau / 2.0 - std::sin(w * tau) / (2.0 * w)), peak * s * s};
}

}  // namespace gdrag::imu
