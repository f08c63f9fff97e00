#include "gdrag/analysis/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "gdrag/analysis/drag_law.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::analysis {

double gamma_from_cgd(double cgd, double bulk_density, double diameter) {
  return cgd * bulk_density * std::numbers::pi * diameter * diameter / 4.0;
}

io::Trajectory synthesize_drag_trajectory(const SyntheticImpact& spec) {
  if (!(spec.mass > 0.0 && spec.gamma > 0.0 && spec.v0 > 0.0 && spec.sample_rate > 0.0))
    fail("synthetic impact: mass, gamma, v0 and sample_rate must be positive");
  const double dt = 1.0 / spec.sample_rate;
  // Free flight v(t) = v0 + g t (t < 0) must still move down at the first sample.
  double lead = spec.lead_time;
  if (spec.gravity > 0.0) lead = std::min(lead, 0.9 * spec.v0 / spec.gravity);
  const long lead_samples = std::lround(lead * spec.sample_rate);
  const double entry_time = static_cast<double>(lead_samples) * dt;
  const double radius = spec.diameter / 2.0;
  // Depth of the leading point below the surface; the floor is where it touches.
  const double floor_depth = spec.floor_z ? spec.surface_z - *spec.floor_z : INFINITY;

  const DragLaw law{spec.mass, spec.gamma, spec.kappa, spec.gravity};
  const DragMotion motion =
      integrate_drag_motion(law, spec.v0, 0.0, dt, spec.max_time, floor_depth);

  std::vector<MotionSample> path;
  for (long k = 0; k < lead_samples; ++k) {
    const double t = static_cast<double>(k - lead_samples) * dt;  // < 0
    path.push_back(
        {t, spec.v0 * t + 0.5 * spec.gravity * t * t, spec.v0 + spec.gravity * t, spec.gravity});
  }
  for (const MotionSample& s : motion.samples) {
    if (s.depth > floor_depth) break;
    path.push_back(s);
  }
  if (motion.stop_time) {
    const long rest_samples = std::lround(spec.rest_time * spec.sample_rate);
    const double first = std::floor(*motion.stop_time / dt) + 1.0;
    for (long k = 0; k < rest_samples; ++k)
      path.push_back({(first + static_cast<double>(k)) * dt, *motion.stop_depth, 0.0, 0.0});
  }

  std::mt19937_64 random(spec.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  io::Trajectory trajectory;
  trajectory.fields = {spec.with_velocity, spec.with_acceleration, spec.with_force,
                       spec.with_rotation, spec.with_rotation};
  const Vec3 spin_axis = spec.spin.axis.normalized();
  for (const MotionSample& s : path) {
    io::TrajectorySample sample;
    sample.time = s.time + entry_time;
    const double z = spec.surface_z + radius - s.depth;  // centre height, z up
    sample.position = Vec3(0.0, 0.0, z + spec.noise.position * normal(random));
    sample.velocity = Vec3(0.0, 0.0, -s.speed + spec.noise.velocity * normal(random));
    sample.acceleration =
        Vec3(0.0, 0.0, -s.acceleration + spec.noise.acceleration * normal(random));
    const double drag_force = spec.mass * (spec.gravity - s.acceleration);
    sample.force =
        Vec3(0.0, 0.0, drag_force + spec.mass * spec.noise.acceleration * normal(random));
    const double angle = spec.spin.per_metre * s.depth;  // depth: the distance from the entry
    sample.orientation = Quat(Eigen::AngleAxisd(angle, spin_axis)) * spec.spin.initial;
    sample.angular_velocity = spec.spin.per_metre * s.speed * spin_axis;
    trajectory.samples.push_back(sample);
  }
  io::TrajectoryMeta& meta = trajectory.meta;
  meta.mass = spec.mass;
  meta.diameter = spec.diameter;
  meta.bulk_density = spec.bulk_density;
  meta.gravity = spec.gravity;
  if (spec.write_surface_z) meta.surface_z = spec.surface_z;
  meta.floor_z = spec.floor_z;
  meta.v0 = spec.v0;
  meta.extra["synthetic"] = {{"gamma", spec.gamma},
                             {"kappa", spec.kappa},
                             {"entry_time", entry_time},
                             {"seed", spec.seed}};
  return trajectory;
}

}  // namespace gdrag::analysis
