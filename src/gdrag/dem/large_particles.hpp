#pragma once
// Large particles (a projectile ten times a grain) stay out of the cell grid, so that its cells
// stay small: each keeps its own list of the grains within its radius + grain radius + its skin,
// found by querying the grid and refreshed on its own when its or the grains' displacements
// could have brought a grain within reach unseen.
#include <cstdint>
#include <vector>

#include "gdrag/core/bytes.hpp"
#include "gdrag/dem/cell_grid.hpp"
#include "gdrag/dem/contact_list.hpp"
#include "gdrag/dem/particles.hpp"

namespace gdrag::dem {

struct LargeList : ContactList {
  std::uint32_t owner = 0;                       // the large particle
  std::vector<Vec3> owner_torque, grain_torque;  // of each contact, from the last evaluation
  Vec3 built_at = Vec3::Zero();                  // the owner's position when the list was made
  double grain_drift_at_build = 0.0;  // how far grains had moved since their binning then

  void start(std::vector<std::uint32_t> grains) {
    ContactList::start(std::move(grains));
    owner_torque.assign(size(), Vec3::Zero());
    grain_torque.assign(size(), Vec3::Zero());
  }
  void separate(std::size_t entry) {
    ContactList::separate(entry);
    owner_torque[entry].setZero();
    grain_torque[entry].setZero();
  }
  // The list stays complete while the owner's and the grains' displacements since it was made
  // add up to less than the skin.
  bool stale(const ParticleStore& p, double skin, double grain_drift) const {
    return (p.position[owner] - built_at).norm() + grain_drift + grain_drift_at_build > skin;
  }
  // Makes the list anew from the grid (grains have moved up to grain_drift since they were
  // binned: the search widens by that much); old_of_new gives a grain's index in the list
  // before (empty: unchanged).
  // Spread over ranks, only the grains [first, end) (those the rank owns) join the list.
  void refresh(const CellGrid& grid, const ParticleStore& p, double largest_grain_radius,
               double skin, double grain_drift, const std::vector<std::uint32_t>& old_of_new,
               std::uint32_t first = 0, std::uint32_t end = kNotFound);

  void save(ByteWriter& out) const;
  // Reads what save() wrote; checks it against the numbers of particles and grains.
  static LargeList load(ByteReader& in, std::size_t particles, std::uint32_t grains);
};

}  // namespace gdrag::dem
