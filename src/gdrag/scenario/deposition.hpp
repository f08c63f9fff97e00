#pragma once
// Geometric sequential deposition: grains are placed one by one where they first touch the pile
// when lowered vertically, each at the lowest of several random trial spots. Choosing the lowest
// spot fills pockets first, so the pile grows in flat layers close to a settled packing and the
// DEM settling that follows only has to let grains roll into their last contacts (no rain from
// a tall column). Cost: O(grains × trials), seconds for the paper's 410,240 grains.
#include <cstdint>
#include <optional>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/particles.hpp"

namespace gdrag::scenario {

struct DepositionSpec {
  Vec3 axis_point = Vec3::Zero();  // a point on the container's vertical axis (x, y used)
  double container_radius = 0.0;
  double floor_z = 0.0;
  double radius_min = 0.0, radius_max = 0.0;  // uniform radii; equal for a constant radius
  std::optional<std::uint64_t> count;         // place exactly this many grains, or
  std::optional<double> fill_height;          // fill until grain tops reach floor_z + fill_height
  int trials = 32;                            // random spots tried per grain (*assumed*)
};

struct DepositedGrain {
  Vec3 position = Vec3::Zero();
  double radius = 0.0;
};

// The grains, in deposition order; they touch (within a relative gap of 1e-9) but never overlap
// each other, the floor or the cylinder. Deterministic for a seed.
std::vector<DepositedGrain> deposit_grains(const DepositionSpec& spec, std::uint64_t seed);

// The lowest centre height at which a sphere of `radius` above (x, y) clears every particle
// when lowered from above; `floor` when no particle is in the way.
double clearance_height(const dem::ParticleStore& particles, double x, double y, double radius,
                        double floor);

}  // namespace gdrag::scenario
