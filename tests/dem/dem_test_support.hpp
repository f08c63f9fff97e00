#pragma once
// Builds engines the way `gdrag run` does (TOML text → SimulationSpec → Engine) and watches
// single impacts, for the verification tests.
#include <string>

#include <fmt/format.h>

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

}  // namespace gdrag::test
