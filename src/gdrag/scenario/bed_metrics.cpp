#include "gdrag/scenario/bed_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "gdrag/core/error.hpp"

namespace gdrag::scenario {

BedMetrics measure_bed(const dem::ParticleStore& particles, const BedRegion& region,
                       std::optional<std::int64_t> skip_id) {
  BedMetrics m;
  double largest = 0.0, height_sum = 0.0;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    if (particles.id[k] == skip_id) continue;
    largest = std::max(largest, particles.radius[k]);
    height_sum += particles.position[k].z() - region.floor_z;
    ++m.grains;
  }
  if (m.grains == 0) fail("the bed has no grains to measure");
  m.mean_height = height_sum / static_cast<double>(m.grains);

  // Surface: columns one grain diameter wide over the measured disc; each column's top is its
  // highest grain top; the median ignores grains that fly above the bed in microgravity.
  const double inner = kMeasuredRadiusFraction * region.radius;
  const double column = 2 * largest;
  auto horizontal = [&](std::size_t k) {
    const Vec3 d = particles.position[k] - region.axis_point;
    return Vec3(d.x(), d.y(), 0.0);
  };
  std::map<std::pair<std::int64_t, std::int64_t>, double> tops;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    if (particles.id[k] == skip_id) continue;
    const Vec3 h = horizontal(k);
    if (h.norm() > inner) continue;
    const std::pair<std::int64_t, std::int64_t> key{
        static_cast<std::int64_t>(std::floor(h.x() / column)),
        static_cast<std::int64_t>(std::floor(h.y() / column))};
    const double top = particles.position[k].z() + particles.radius[k];
    auto [it, inserted] = tops.emplace(key, top);
    if (!inserted) it->second = std::max(it->second, top);
  }
  if (tops.empty()) fail("the bed has no grains within {} m of its axis", inner);
  std::vector<double> heights;
  for (const auto& [key, top] : tops) heights.push_back(top);
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  m.surface_z = heights[heights.size() / 2];

  // Packing: grains whose centres lie in the inner cylinder, a grain diameter clear of the floor
  // and of the surface (the layers there are looser by geometry, not by preparation).
  const double bottom = region.floor_z + column, top = m.surface_z - column;
  if (top > bottom) {
    double volume = 0.0, mass = 0.0;
    for (std::size_t k = 0; k < particles.size(); ++k) {
      if (particles.id[k] == skip_id) continue;
      const double z = particles.position[k].z();
      if (z < bottom || z > top || horizontal(k).norm() > inner) continue;
      volume += 4.0 / 3.0 * std::numbers::pi * std::pow(particles.radius[k], 3);
      mass += particles.mass[k];
    }
    const double region_volume = std::numbers::pi * inner * inner * (top - bottom);
    m.packing_fraction = volume / region_volume;
    m.bulk_density = mass / region_volume;
  }
  return m;
}

io::Json bed_metrics_json(const BedMetrics& m) {
  return io::Json{{"grains", m.grains},
                  {"surface_z", m.surface_z},
                  {"packing_fraction", m.packing_fraction},
                  {"bulk_density", m.bulk_density},
                  {"mean_height", m.mean_height},
                  {"contacts", m.contacts}};
}

}  // namespace gdrag::scenario
