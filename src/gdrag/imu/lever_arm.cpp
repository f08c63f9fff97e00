#include "gdrag/imu/lever_arm.hpp"

#include <algorithm>
#include <cmath>

#include "gdrag/imu/signal.hpp"

namespace gdrag::imu {

std::vector<Vec3> specific_force_at_centre(const std::vector<Vec3>& force,
                                           const std::vector<Vec3>& rate, double step,
                                           const Vec3& lever_arm) {
  if (lever_arm.isZero()) return force;
  const std::vector<Vec3> rate_change = differentiate(rate, step);
  std::vector<Vec3> centre(force.size());
  for (std::size_t i = 0; i < force.size(); ++i)
    centre[i] =
        force[i] - rate_change[i].cross(lever_arm) - rate[i].cross(rate[i].cross(lever_arm));
  return centre;
}

ImuRecord record_at_centre(const ImuRecord& record, const Vec3& lever_arm, double still_duration) {
  ImuRecord centred = record;
  if (lever_arm.isZero() || record.time.size() < 2) return centred;
  const auto still = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::ceil(still_duration / record.step())), 1, record.time.size());
  const Vec3 bias = mean_vector(record.angular_velocity, 0, still);
  std::vector<Vec3> rate = record.angular_velocity;
  for (Vec3& w : rate) w -= bias;
  centred.specific_force =
      specific_force_at_centre(record.specific_force, rate, record.step(), lever_arm);
  return centred;
}

}  // namespace gdrag::imu
