#pragma once
// Small impact configs for tests that run the engine: a narrow container, a few hundred to a few
// thousand EPP grains, a projectile of 16 mm (five grain radii: kept out of the grain grid).
#include <string>

#include <fmt/format.h>

namespace gdrag::test {

struct SmallImpact {
  int grains = 600;
  double container_radius = 0.015;
  double preparation_gravity = 9.81;
  double impact_gravity = 0.0;
  double relax_duration = 0.0;
  double duration = 0.01;  // impact time limit
  double v0 = 1.5;
  double projectile_mass = 0.002;
  std::string extra;  // appended TOML
};

inline std::string small_impact_toml(const SmallImpact& s) {
  return fmt::format(R"(
[simulation]
dt = "auto"
duration = {duration}
seed = 7

[gravity]
vector = [0, 0, {impact_gravity}]

[[materials]]
preset = "epp-p9270"
name = "epp"

[[materials]]
name = "shell"
density = 916
youngs_modulus = 2e9
poisson_ratio = 0.35
restitution = 0.4
friction = 0.5

[container]
radius = {container_radius}
height = 0.1
material = "epp"

[bed]
count = {grains}
radius_min = 0.0016
radius_max = 0.0018
material = "epp"
preparation_gravity = {preparation_gravity}

[relaxation]
duration = {relax_duration}

[projectile]
diameter = 0.016
mass = {projectile_mass}
material = "shell"
v0 = {v0}
{extra}
)",
                     fmt::arg("duration", s.duration),
                     fmt::arg("impact_gravity", -s.impact_gravity),
                     fmt::arg("container_radius", s.container_radius), fmt::arg("grains", s.grains),
                     fmt::arg("preparation_gravity", s.preparation_gravity),
                     fmt::arg("relax_duration", s.relax_duration), fmt::arg("v0", s.v0),
                     fmt::arg("projectile_mass", s.projectile_mass), fmt::arg("extra", s.extra));
}

}  // namespace gdrag::test
