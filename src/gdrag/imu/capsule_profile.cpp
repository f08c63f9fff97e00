#include "gdrag/imu/capsule_profile.hpp"

#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"

namespace gdrag::imu {

Vec3 CapsuleProfile::effective_gravity(double time) const {
  if (!release || time < *release) return -lab_gravity * Vec3::UnitZ();
  if (!landing || time < *landing) return Vec3::Zero();
  const double phase = (time - *landing) / landing_duration;
  if (phase >= 1.0) return -lab_gravity * Vec3::UnitZ();
  const double bump = std::sin(std::numbers::pi * phase);
  return -(landing_peak * bump * bump + lab_gravity * phase) * Vec3::UnitZ();
}

io::Json to_json(const CapsuleProfile& c) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? io::Json(*v) : io::Json(nullptr);
  };
  return io::Json{{"lab_gravity", c.lab_gravity},
                  {"release", optional(c.release)},
                  {"landing", optional(c.landing)},
                  {"landing_duration", c.landing_duration},
                  {"landing_peak", c.landing_peak}};
}

CapsuleProfile capsule_from_json(const io::Json& json, const std::string& source) {
  CapsuleProfile c;
  if (!json.is_object()) fail("{}: 'capsule' must be an object", source);
  const auto number = [&](const char* key, bool nullable) -> std::optional<double> {
    if (!json.contains(key)) fail("{}: 'capsule' lacks the key '{}'", source, key);
    const io::Json& v = json.at(key);
    if (v.is_null() && nullable) return std::nullopt;
    if (!v.is_number()) fail("{}: 'capsule.{}' must be a number", source, key);
    return v.get<double>();
  };
  c.lab_gravity = *number("lab_gravity", false);
  c.release = number("release", true);
  c.landing = number("landing", true);
  c.landing_duration = *number("landing_duration", false);
  c.landing_peak = *number("landing_peak", false);
  if (!(c.landing_duration > 0.0)) fail("{}: 'capsule.landing_duration' must be > 0", source);
  return c;
}

}  // namespace gdrag::imu
