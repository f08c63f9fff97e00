#pragma once
// Builds engines the way `gdrag run` does (TOML text → SimulationSpec → Engine) and watches
// single impacts, for the verification tests.
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "gdrag/dem/engine.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::test {

struct MaterialSpec {
  std::string name;
  double youngs_modulus, poisson_ratio, density;
  double restitution = 1.0, friction = 0.0;
};

inline std::string material_toml(const MaterialSpec& m) {
  return fmt::format(
      "[[materials]]\nname = \"{}\"\ndensity = {}\nyoungs_modulus = {}\npoisson_ratio = {}\n"
      "restitution = {}\nfriction = {}\n",
      m.name, m.density, m.youngs_modulus, m.poisson_ratio, m.restitution, m.friction);
}

inline std::string particle_toml(const Vec3& x, const Vec3& v, const Vec3& w, double r,
                                 const std::string& material, bool fixed = false) {
  return fmt::format(
      "[[particles]]\nposition = [{}, {}, {}]\nvelocity = [{}, {}, {}]\nangular_velocity = [{}, "
      "{}, {}]\n"
      "radius = {}\nmaterial = \"{}\"\nfixed = {}\n",
      x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), r, material, fixed);
}

inline std::string floor_toml(const std::string& material) {
  return fmt::format(
      "[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = \"{}\"\n",
      material);
}

inline std::string simulation_toml(double dt, double duration, const Vec3& gravity = Vec3::Zero()) {
  return fmt::format("[simulation]\ndt = {}\nduration = {}\n[gravity]\nvector = [{}, {}, {}]\n", dt,
                     duration, gravity.x(), gravity.y(), gravity.z());
}

inline dem::Engine engine_from_toml(const std::string& text) {
  const io::ConfigDocument document = io::ConfigDocument::parse(text, "test.toml");
  const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
  document.root().reject_unknown_keys();
  return scenario::make_engine(spec);
}

// What one collision did: the extremes while touching and how long it lasted.
struct ImpactRecord {
  double max_overlap = 0, max_normal_force = 0, contact_time = 0;
  bool ended = false;
};

inline ImpactRecord watch_impact(dem::Engine& engine, double time_limit) {
  ImpactRecord record;
  double start = -1;
  while (engine.time() < time_limit) {
    const double before = engine.time();
    engine.step();
    const auto contacts = engine.contacts();
    if (!contacts.empty()) {
      // The contact began during this step: count it from the middle of the step.
      if (start < 0) start = 0.5 * (before + engine.time());
      for (const auto& c : contacts) {
        record.max_overlap = std::max(record.max_overlap, c.overlap);
        record.max_normal_force = std::max(record.max_normal_force, std::abs(c.normal_force));
      }
    } else if (start >= 0) {
      record.contact_time = 0.5 * (before + engine.time()) - start;
      record.ended = true;
      break;
    }
  }
  return record;
}

// A projectile enters a resting lattice at g = 0: nx × nx × 12 grains (16: 3072, enough for every
// loop to run on two threads) 0.04 mm apart, and a sphere eight times their size 0.05 mm above
// them, moving down at 1.5 m/s.
inline dem::Engine resting_lattice_hit(bool skip_resting = true,
                                       const dem::ActivitySettings& activity = {}, int nx = 16) {
  using namespace dem;
  const Material epp{"epp", 117, 5e6, 0.3, 0.4, 0.5, 0.0};
  const Material plastic{"plastic", 1200, 2e9, 0.35, 0.4, 0.5, 0.0};
  const double r = 1e-3, spacing = 2.04e-3;
  const int nz = 12;
  ParticleStore p;
  std::int64_t id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i)
        p.add(Vec3(i, j, k) * spacing, Vec3::Zero(), Vec3::Zero(), r, epp.density, 0, id++);
  const double big = 8e-3;
  const double centre = 0.5 * (nx - 1) * spacing;
  p.add(Vec3(centre + 0.3e-3, centre, (nz - 1) * spacing + r + big + 0.05e-3), Vec3(0, 0, -1.5),
        Vec3::Zero(), big, plastic.density, 1, id++);
  EngineSettings settings;
  settings.dt = 1e-6;  // a fifth of the grains' Rayleigh time
  settings.skin = 0.2e-3;
  settings.skip_resting = skip_resting;
  settings.activity = activity;
  return Engine(std::move(p), {}, MaterialTable({epp, plastic}, std::vector<PairOverride>{}),
                settings);
}

// The same particles in the same order with the same positions, velocities and spins, bit for bit.
inline void expect_same_motion(const dem::ParticleStore& a, const dem::ParticleStore& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.id[k], b.id[k]);
    ASSERT_EQ(a.position[k], b.position[k]) << "particle " << a.id[k];
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << "particle " << a.id[k];
    ASSERT_EQ(a.angular_velocity[k], b.angular_velocity[k]) << "particle " << a.id[k];
  }
}

}  // namespace gdrag::test
