#pragma once
// Grains against walls: each wall keeps the list of grains within reach + skin of it (rebuilt
// with the grain list), and its contacts are evaluated block by block, inside the pair pass,
// as soon as a block's grains have all their pair forces.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "gdrag/dem/contact.hpp"
#include "gdrag/dem/contact_geometry.hpp"
#include "gdrag/dem/contact_list.hpp"
#include "gdrag/dem/grain_activity.hpp"
#include "gdrag/dem/material.hpp"
#include "gdrag/dem/particles.hpp"
#include "gdrag/dem/wall.hpp"

namespace gdrag::dem {

// The lists of the grains [0, grains) near each wall; each grain keeps the history it had in
// `lists` (its old index: old_of_new).
void build_wall_lists(std::vector<ContactList>& lists, const std::vector<Wall>& walls,
                      const ParticleStore& p, std::uint32_t grains, double skin,
                      const std::vector<std::uint32_t>& old_of_new);

// The contacts of the grains [begin, end) with one wall (the list is sorted by grain).
template <class Model, RollingModel kRolling>
void wall_forces(const Model& model, const Wall& wall, ContactList& list, std::uint32_t begin,
                 std::uint32_t end, ParticleStore& p, GrainActivity& activity,
                 const MaterialTable& materials, double dt, bool advance_springs) {
  const std::vector<std::uint32_t>& grains = list.grain;
  const auto first = std::lower_bound(grains.begin(), grains.end(), begin);
  const auto last = std::lower_bound(first, grains.end(), end);
  for (auto entry = first - grains.begin(); entry < last - grains.begin(); ++entry) {
    const std::uint32_t k = grains[entry];
    // At rest and apart from the wall since the last step, or frozen (the contact held).
    if (activity.awake[k] != GrainActivity::kAwake) continue;
    Vec3 normal;
    const double overlap = p.radius[k] - wall.gap(p.position[k], normal);
    if (overlap <= 0 || p.inv_mass[k] == 0) {
      list.separate(entry);
      continue;
    }
    const ContactForce c = model.template force<kRolling>(
        materials.pair(p.material[k], wall.material), wall_geometry(p, k, normal, overlap), dt,
        list.history[entry], advance_springs);
    p.force[k] += c.force;
    p.torque[k] += contact_torques(c, p.radius[k], 0.0).on_i;
    activity.touched[k] = 1;
    list.force[entry] = c.force;
    list.overlap[entry] = overlap;
  }
}

}  // namespace gdrag::dem
