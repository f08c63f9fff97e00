#include "gdrag/imu/strapdown.hpp"

#include <cmath>

#include "gdrag/core/error.hpp"
#include "gdrag/imu/lever_arm.hpp"
#include "gdrag/imu/signal.hpp"
#include "gdrag/imu/units.hpp"

namespace gdrag::imu {
namespace {

// Fewer samples than this where the specific force must vanish give no usable bias estimate.
constexpr std::size_t kFewestBiasSamples = 16;
// Start integrating this long before the detected launch: the projectile is still at rest
// there, and a launch found a little late must not lose the start of the push.
constexpr double kLaunchLead = 0.005;  // s
// The still specific force may differ from the lab gravity by this much (calibration); more
// means wrong units or a sensor that was not at rest.
constexpr double kLargestScaleCorrection = 0.1;

Vec3 mean_over(const std::vector<Vec3>& values, const std::vector<SampleRange>& ranges,
               std::size_t& count) {
  Vec3 sum = Vec3::Zero();
  count = 0;
  for (const SampleRange& r : ranges) {
    for (std::size_t i = r.begin; i < r.end; ++i) sum += values[i];
    count += r.size();
  }
  return count > 0 ? Vec3(sum / static_cast<double>(count)) : Vec3::Zero();
}

Quat rotation_over_step(const Vec3& rate_before, const Vec3& rate_after, double step) {
  const Vec3 angle = 0.5 * (rate_before + rate_after) * step;
  const double magnitude = angle.norm();
  if (magnitude == 0.0) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(magnitude, angle / magnitude));
}

}  // namespace

Reconstruction reconstruct(const ImuRecord& record, const Phases& phases,
                           const StrapdownOptions& options) {
  const std::size_t n = phases.end_index;
  const double step = record.step();
  if (phases.still.size() < kFewestBiasSamples)
    fail(
        "the IMU record has only {} still samples before the first event; the attitude needs "
        "a still period at its start",
        phases.still.size());
  Reconstruction result;
  StrapdownDiagnostics& d = result.diagnostics;

  std::size_t count = 0;
  d.gyroscope_bias =
      mean_over(record.angular_velocity, {phases.still, phases.weightless_rest}, count);
  std::vector<Vec3> rate(n);
  for (std::size_t i = 0; i < n; ++i) rate[i] = record.angular_velocity[i] - d.gyroscope_bias;
  const std::vector<Vec3> force =
      specific_force_at_centre({record.specific_force.begin(),
                                record.specific_force.begin() + static_cast<std::ptrdiff_t>(n)},
                               rate, step, options.lever_arm);

  const Vec3 zero_force_mean =
      mean_over(force, {phases.weightless_rest, phases.free_flight}, count);
  d.accelerometer_bias_measured = count >= kFewestBiasSamples;
  if (d.accelerometer_bias_measured) d.accelerometer_bias = zero_force_mean;
  const Vec3 still_force = mean_over(force, {phases.still}, count) - d.accelerometer_bias;
  d.scale_correction = options.lab_gravity / still_force.norm();
  if (std::abs(d.scale_correction - 1.0) > kLargestScaleCorrection)
    fail(
        "the accelerometer reads {:.4f} g at rest where the lab gravity is {:.4f} g: wrong "
        "units, a sensor that was not at rest, or a wrong --lab-gravity",
        still_force.norm() / kStandardGravity, options.lab_gravity / kStandardGravity);

  std::vector<Quat> attitude(n);
  const Quat initial = Quat::FromTwoVectors(still_force, Vec3::UnitZ());
  for (std::size_t i = 0; i < n; ++i)
    attitude[i] =
        i < phases.still.end
            ? initial
            : (attitude[i - 1] * rotation_over_step(rate[i - 1], rate[i], step)).normalized();

  const Vec3 gravity =
      phases.microgravity ? Vec3::Zero() : Vec3(-options.lab_gravity * Vec3::UnitZ());
  const auto lead = static_cast<std::size_t>(std::ceil(kLaunchLead / step));
  const std::size_t start = phases.launch_index > lead ? phases.launch_index - lead : 0;
  const std::size_t begin = std::max(start, phases.still.end);
  std::vector<Vec3> acceleration(n, Vec3::Zero());
  for (std::size_t i = begin; i < n; ++i)
    acceleration[i] =
        attitude[i] * (d.scale_correction * (force[i] - d.accelerometer_bias)) + gravity;

  const SampleRange rest = phases.rest_after_stop;
  if (rest.size() > 0 && rest.begin > begin) {
    Vec3 velocity = Vec3::Zero();
    for (std::size_t i = begin + 1; i <= rest.begin; ++i)
      velocity += 0.5 * (acceleration[i - 1] + acceleration[i]) * step;
    const Vec3 drift = velocity / (record.time[rest.begin] - record.time[begin]);
    for (std::size_t i = begin; i <= rest.begin; ++i) acceleration[i] -= drift;
    for (std::size_t i = rest.begin; i < rest.end; ++i) acceleration[i].setZero();
    d.rest_correction = true;
    d.velocity_at_rest = velocity;
  }

  const auto at_range = [&](const std::vector<Vec3>& values, SensorKind kind) {
    const double limit = 0.999 * sensor_range(kind);
    std::size_t clipped = 0;
    for (std::size_t i = begin; i < n; ++i)
      clipped += values[i].cwiseAbs().maxCoeff() >= limit ? 1 : 0;
    return clipped;
  };
  d.clipped_accelerometer_samples = at_range(record.specific_force, SensorKind::accelerometer);
  d.clipped_gyroscope_samples = at_range(record.angular_velocity, SensorKind::gyroscope);

  io::Trajectory& trajectory = result.trajectory;
  trajectory.fields.force = false;
  trajectory.samples.resize(n);
  Vec3 velocity = Vec3::Zero(), position = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (i > begin) {
      const Vec3 previous = velocity;
      velocity += 0.5 * (acceleration[i - 1] + acceleration[i]) * step;
      if (i >= rest.begin && i < rest.end) velocity.setZero();
      position += 0.5 * (previous + velocity) * step;
    }
    io::TrajectorySample& s = trajectory.samples[i];
    s.time = record.time[i];
    s.position = position;
    s.velocity = velocity;
    s.acceleration = acceleration[i];
    s.orientation = attitude[i];
    s.angular_velocity = attitude[i] * rate[i];
  }
  trajectory.meta.gravity = phases.microgravity ? 0.0 : options.lab_gravity;
  return result;
}

io::Json to_json(const StrapdownDiagnostics& d) {
  const auto vec = [](const Vec3& v) { return io::Json::array({v.x(), v.y(), v.z()}); };
  return io::Json{{"gyroscope_bias", vec(d.gyroscope_bias)},
                  {"accelerometer_bias", vec(d.accelerometer_bias)},
                  {"accelerometer_bias_measured", d.accelerometer_bias_measured},
                  {"scale_correction", d.scale_correction},
                  {"rest_correction", d.rest_correction},
                  {"velocity_at_rest", vec(d.velocity_at_rest)},
                  {"clipped_accelerometer_samples", d.clipped_accelerometer_samples},
                  {"clipped_gyroscope_samples", d.clipped_gyroscope_samples}};
}

}  // namespace gdrag::imu
