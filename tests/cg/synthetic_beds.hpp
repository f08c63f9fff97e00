#pragma once
// Synthetic particle states with known answers, for the cg tests and the benchmark.
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "gdrag/io/snapshot.hpp"

namespace gdrag::test {

inline void add_particle(io::Snapshot& s, const Vec3& position, double radius, double density,
                         const Vec3& velocity = Vec3::Zero(),
                         io::ParticleKind kind = io::ParticleKind::grain) {
  s.ids.push_back(static_cast<std::int64_t>(s.ids.size()));
  s.positions.push_back(position);
  s.velocities.push_back(velocity);
  s.angular_velocities.push_back(Vec3::Zero());
  s.radii.push_back(radius);
  s.masses.push_back(density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius);
  s.kinds.push_back(kind);
}

// A uniform random packing without overlaps: one sphere of `radius` per cubic cell of side
// `cell`, placed uniformly where it stays inside its cell, for every cell of [lower, upper] whose
// centre `keep` accepts. Its packing fraction is (4/3)π r³ / cell³ exactly on whole cells.
inline io::Snapshot jittered_bed(const Vec3& lower, const Vec3& upper, double cell, double radius,
                                 double density, unsigned seed,
                                 const std::function<bool(const Vec3&)>& keep = {}) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> offset(radius, cell - radius);
  io::Snapshot s;
  const Eigen::Array3i counts = ((upper - lower) / cell).array().floor().cast<int>();
  for (int k = 0; k < counts[2]; ++k)
    for (int j = 0; j < counts[1]; ++j)
      for (int i = 0; i < counts[0]; ++i) {
        const Vec3 corner = lower + cell * Vec3(i, j, k);
        const Vec3 position = corner + Vec3(offset(random), offset(random), offset(random));
        if (keep && !keep(corner + Vec3::Constant(0.5 * cell))) continue;
        add_particle(s, position, radius, density);
      }
  return s;
}

// A cylindrical bed (radius 60 mm, surface near z = 0, grains of radius 1.7 mm at φ = 0.375) with
// a cone cut out above a projectile (radius 16 mm, moving down at 1 m/s) at depth `depth`: no
// grain centre where ρ < R_p + (z − z_p) tan(α/2) above the projectile's centre, nor inside it.
constexpr double kGrainRadius = 1.7e-3, kCell = 3.8e-3, kProjectileRadius = 16e-3;

inline io::Snapshot cone_bed(double alpha, double depth, double time = 0.0) {
  const double tan_half = std::tan(0.5 * alpha);
  const Vec3 projectile(0.0, 0.0, -depth);
  io::Snapshot s =
      jittered_bed(Vec3(-0.06, -0.06, -0.1), Vec3(0.06, 0.06, 0.0), kCell, kGrainRadius, 50.0, 7,
                   [&](const Vec3& c) {
                     const double rho = std::hypot(c.x(), c.y());
                     if (rho > 0.06) return false;
                     if ((c - projectile).norm() < kProjectileRadius + kGrainRadius) return false;
                     return !(c.z() > projectile.z() &&
                              rho < kProjectileRadius + (c.z() - projectile.z()) * tan_half);
                   });
  add_particle(s, projectile, kProjectileRadius, 916.0, Vec3(0, 0, -1.0),
               io::ParticleKind::projectile);
  s.time = time;
  return s;
}

}  // namespace gdrag::test
