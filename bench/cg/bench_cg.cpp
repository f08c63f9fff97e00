// The paper's bed size: 410,240 grains (radii uniform in [1.6, 1.8] mm, φ ≈ 0.6) in the
// container (D = 310 mm), coarse-grained with w = 0.85 mm on a 1 mm (r, z) grid about the axis,
// and on a 1 mm 3D grid over a 60 mm cube at its centre.
#include <benchmark/benchmark.h>

#include <random>

#include "cg/synthetic_beds.hpp"
#include "gdrag/cg/fields.hpp"

using namespace gdrag;

namespace {

// Random centres in a cylinder (overlaps allowed: only the count and the extent matter for the
// cost), the height chosen for φ ≈ 0.6 with 410,240 grains.
const io::Snapshot& paper_bed() {
  static const io::Snapshot bed = [] {
    const std::size_t count = 410240;
    const double radius = 0.155,
                 mean_volume = 4.0 / 3.0 * std::numbers::pi * 1.7e-3 * 1.7e-3 * 1.7e-3;
    const double height = count * mean_volume / (0.6 * std::numbers::pi * radius * radius);
    std::mt19937_64 random(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0), grain(1.6e-3, 1.8e-3);
    io::Snapshot s;
    while (s.positions.size() < count) {
      const Vec3 p((2 * unit(random) - 1) * radius, (2 * unit(random) - 1) * radius,
                   height * unit(random));
      if (std::hypot(p.x(), p.y()) > radius - 1.8e-3) continue;
      test::add_particle(s, p, grain(random), 50.0, Vec3(0.0, 0.0, -0.1 * unit(random)));
    }
    return s;
  }();
  return bed;
}

void BM_Axisymmetric410k(benchmark::State& state) {
  const io::Snapshot& bed = paper_bed();
  const cg::CoarseGrainingOptions options{0.85e-3};
  const cg::ParticleBounds bounds = cg::particle_bounds(bed, options);
  const cg::Grid grid = cg::Grid::axisymmetric(0, 0, bounds.largest_axis_distance, bounds.lower.z(),
                                               bounds.upper.z(), 1e-3);
  for (auto _ : state) benchmark::DoNotOptimize(cg::coarse_grain(bed, grid, options));
  state.counters["particles"] = static_cast<double>(bed.positions.size());
  state.counters["nodes"] = static_cast<double>(grid.size());
}
BENCHMARK(BM_Axisymmetric410k)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);

void BM_Cartesian410kCentralCube(benchmark::State& state) {
  const io::Snapshot& bed = paper_bed();
  const cg::CoarseGrainingOptions options{0.85e-3};
  const cg::Grid grid = cg::Grid::cartesian(Vec3(-0.03, -0.03, 0.03), Vec3(0.03, 0.03, 0.09), 1e-3);
  for (auto _ : state) benchmark::DoNotOptimize(cg::coarse_grain(bed, grid, options));
  state.counters["nodes"] = static_cast<double>(grid.size());
}
BENCHMARK(BM_Cartesian410kCentralCube)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
