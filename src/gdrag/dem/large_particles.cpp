#include "gdrag/dem/large_particles.hpp"

#include <algorithm>

namespace gdrag::dem {

void LargeList::refresh(const CellGrid& grid, const ParticleStore& p, double largest_grain_radius,
                        double skin, double grain_drift,
                        const std::vector<std::uint32_t>& old_of_new, std::uint32_t first,
                        std::uint32_t end) {
  const Vec3 x = p.position[owner];
  const double radius = p.radius[owner];
  std::vector<std::uint32_t> near;
  grid.for_each_grain_near(x, radius + largest_grain_radius + skin + grain_drift,
                           [&](std::uint32_t j) {
                             if (j < first || j >= end) return;
                             const double cutoff = radius + p.radius[j] + skin;
                             if ((x - p.position[j]).squaredNorm() < cutoff * cutoff)
                               near.push_back(j);
                           });
  std::sort(near.begin(), near.end());
  const ContactList old = std::move(static_cast<ContactList&>(*this));
  start(std::move(near));
  carry_history_from(old, old_of_new);
  built_at = x;
  grain_drift_at_build = grain_drift;
}

void LargeList::save(ByteWriter& out) const {
  out.value(owner);
  out.vector(grain);
  out.vector(history);
  out.vector(force);
  out.vector(owner_torque);
  out.vector(grain_torque);
  out.vector(overlap);
  out.value(built_at);
  out.value(grain_drift_at_build);
}

LargeList LargeList::load(ByteReader& in, std::size_t particles, std::uint32_t grains) {
  const std::uint64_t most = std::uint64_t{1} << 34;
  LargeList l;
  l.owner = in.value<std::uint32_t>();
  l.grain = in.vector<std::uint32_t>(most);
  l.history = in.vector<ContactHistory>(most);
  l.force = in.vector<Vec3>(most);
  l.owner_torque = in.vector<Vec3>(most);
  l.grain_torque = in.vector<Vec3>(most);
  l.overlap = in.vector<double>(most);
  l.built_at = in.value<Vec3>();
  l.grain_drift_at_build = in.value<double>();
  const std::size_t m = l.size();
  const bool ok =
      l.owner < particles && l.owner >= grains && l.history.size() == m && l.force.size() == m &&
      l.owner_torque.size() == m && l.grain_torque.size() == m && l.overlap.size() == m &&
      std::all_of(l.grain.begin(), l.grain.end(), [&](std::uint32_t j) { return j < grains; });
  if (!ok) fail("{} is inconsistent (large-particle list)", in.subject());
  return l;
}

}  // namespace gdrag::dem
