#include "gdrag/scenario/deposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "gdrag/core/error.hpp"

namespace gdrag::scenario {
namespace {

// A relative gap left between touching grains so that round-off never makes an overlap.
constexpr double kContactGap = 1e-9;

// Height of a sphere of radius r resting on top of a sphere at (c, rc), horizontal distance²
// h2 between their centres; -inf if they cannot touch.
double resting_on(const Vec3& c, double rc, double r, double h2) {
  const double reach = (r + rc) * (1 + kContactGap);
  if (h2 >= reach * reach) return -std::numeric_limits<double>::infinity();
  return c.z() + std::sqrt(reach * reach - h2);
}

// Uniform doubles in [0, 1) from the generator's bits, the same on every standard library.
double unit_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Columns of a 2D grid over the container: each holds copies of its grains sorted by height,
// so a query scans from the top and stops once no lower grain can reach higher than the best
// so far. The copies keep a column's top grains side by side in memory: a bed of millions of
// grains fits no cache, and a query that chased indices into the grains missed it at every
// grain. With the prefetch below, a deposition of two million grains took 31 s instead of 65 s
// on the 2-vCPU development machine (2026-12-25), placing the same grains bit for bit.
class ColumnGrid {
 public:
  ColumnGrid(const Vec3& centre, double half_width, double cell, double max_radius)
      : x0_(centre.x() - half_width),
        y0_(centre.y() - half_width),
        cell_(cell),
        max_radius_(max_radius),
        n_(static_cast<std::int64_t>(std::ceil(2 * half_width / cell)) + 1),
        columns_(static_cast<std::size_t>(n_ * n_)) {}

  // Lowest height above `floor` for a sphere of radius r centred above (x, y).
  double rest_height(double x, double y, double r, double floor) const {
    double best = floor;
    for_each_column_around(x, y, [&](const std::vector<DepositedGrain>& column) {
      for (auto g = column.rbegin(); g != column.rend(); ++g) {
        if (g->position.z() + r + max_radius_ <= best) break;
        const double dx = g->position.x() - x, dy = g->position.y() - y;
        best = std::max(best, resting_on(g->position, g->radius, r, dx * dx + dy * dy));
      }
    });
    return best;
  }

  // Asks the memory for the top grains of the columns a query at (x, y) scans first, so
  // that the queries of a grain's trials wait for their columns together, not one by one.
  void prefetch(double x, double y) const {
    for_each_column_around(x, y, [](const std::vector<DepositedGrain>& column) {
      if (!column.empty()) __builtin_prefetch(&column.back());
    });
  }

  void insert(const DepositedGrain& g) {
    std::vector<DepositedGrain>& column =
        columns_[column_of(g.position.y() - y0_) * n_ + column_of(g.position.x() - x0_)];
    auto at = column.end();
    while (at != column.begin() && (at - 1)->position.z() > g.position.z()) --at;
    column.insert(at, g);
  }

 private:
  // visit(column) for the column under (x, y) and the eight around it, in a fixed order.
  template <class Visit>
  void for_each_column_around(double x, double y, Visit&& visit) const {
    const std::int64_t cx = column_of(x - x0_), cy = column_of(y - y0_);
    for (std::int64_t j = std::max<std::int64_t>(cy - 1, 0); j <= std::min(cy + 1, n_ - 1); ++j)
      for (std::int64_t i = std::max<std::int64_t>(cx - 1, 0); i <= std::min(cx + 1, n_ - 1); ++i)
        visit(columns_[j * n_ + i]);
  }

  std::int64_t column_of(double offset) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(offset / cell_), 0, n_ - 1);
  }

  double x0_, y0_, cell_, max_radius_;
  std::int64_t n_;
  std::vector<std::vector<DepositedGrain>> columns_;
};

}  // namespace

std::vector<DepositedGrain> deposit_grains(const DepositionSpec& spec, std::uint64_t seed) {
  if (!(spec.radius_min > 0 && spec.radius_max >= spec.radius_min))
    fail("deposition: radii must satisfy 0 < radius_min <= radius_max");
  if (!(spec.container_radius > 2 * spec.radius_max))
    fail("deposition: the container radius {} m must exceed a grain diameter {} m",
         spec.container_radius, 2 * spec.radius_max);
  if (spec.count.has_value() == spec.fill_height.has_value())
    fail("deposition: give either a grain count or a fill height");
  std::mt19937_64 rng(seed);
  ColumnGrid grid(spec.axis_point, spec.container_radius, 2 * spec.radius_max, spec.radius_max);
  std::vector<DepositedGrain> grains;
  const double fill_top = spec.floor_z + spec.fill_height.value_or(0.0);
  // A count the container cannot hold would grow the pile forever: cap it at a bed height of
  // a hundred container radii.
  const double height_cap = spec.floor_z + 100 * spec.container_radius;
  // A fill ends when this many grains in a row find no spot below the fill height: the top
  // layer's last holes are small, and one miss does not mean the layer is full.
  constexpr int kFillMisses = 64;
  int misses = 0;
  std::vector<std::pair<double, double>> spots;
  while (!spec.count || grains.size() < *spec.count) {
    const double r = spec.radius_min + (spec.radius_max - spec.radius_min) * unit_uniform(rng);
    const double reach = spec.container_radius - r * (1 + kContactGap);
    DepositedGrain best{Vec3::Zero(), r};
    double best_z = std::numeric_limits<double>::infinity();
    // The trials' spots first (the numbers drawn do not depend on what the spots find), each
    // uniform in the disc the grain's centre may occupy.
    spots.resize(spec.trials);
    for (auto& [x, y] : spots) {
      const double rho = reach * std::sqrt(unit_uniform(rng));
      const double phi = 2 * std::numbers::pi * unit_uniform(rng);
      x = spec.axis_point.x() + rho * std::cos(phi);
      y = spec.axis_point.y() + rho * std::sin(phi);
      grid.prefetch(x, y);
    }
    for (const auto& [x, y] : spots) {
      const double z = grid.rest_height(x, y, r, spec.floor_z + r * (1 + kContactGap));
      if (z < best_z) {
        best_z = z;
        best.position = Vec3(x, y, z);
      }
    }
    if (spec.fill_height && best_z + r > fill_top) {
      if (++misses == kFillMisses) break;
      continue;
    }
    misses = 0;
    if (best_z > height_cap)
      fail("deposition: {} grains do not fit in a container of radius {} m", *spec.count,
           spec.container_radius);
    grains.push_back(best);
    grid.insert(best);
  }
  return grains;
}

double clearance_height(const dem::ParticleStore& particles, double x, double y, double radius,
                        double floor) {
  double best = floor;
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const double dx = particles.position[k].x() - x, dy = particles.position[k].y() - y;
    best = std::max(
        best, resting_on(particles.position[k], particles.radius[k], radius, dx * dx + dy * dy));
  }
  return best;
}

}  // namespace gdrag::scenario
