// Google Benchmarks of the engine's kernels: the contact law alone, a whole step of a dense bed
// and the neighbor-list build. Run: build/release/bench/dem/bench_dem
#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>

#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/hertz_mindlin.hpp"

namespace gdrag::dem {
namespace {

Material epp() {
  return {"epp", 117, 5e6, 0.3, 0.4, 0.5, 0.0};
}

// The scalar contact law on a batch of typical grain contacts (δ/R ~ 1e-3, random motion).
void BM_HertzMindlinKernel(benchmark::State& state) {
  const PairConstants c = make_pair_constants(epp(), epp(), 0.4, 0.5, 0.0);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<ContactGeometry> contacts(4096);
  for (ContactGeometry& g : contacts) {
    g.normal = Vec3(u(rng), u(rng), u(rng)).normalized();
    g.overlap = 1.7e-6 * (1.5 + u(rng));
    g.relative_velocity = 0.1 * Vec3(u(rng), u(rng), u(rng));
    g.surface_spin = 1.7e-3 * 20 * Vec3(u(rng), u(rng), u(rng));
    g.relative_spin = 20 * Vec3(u(rng), u(rng), u(rng));
    g.effective_radius = 0.85e-3;
    g.effective_mass = 1.2e-6;
    g.stiffness_root = std::sqrt(g.effective_radius * g.overlap);
  }
  std::vector<ContactHistory> history(contacts.size());
  for (auto _ : state) {
    Vec3 total = Vec3::Zero();
    for (std::size_t k = 0; k < contacts.size(); ++k)
      total += hertz_mindlin<RollingModel::none>(c, contacts[k], 5e-6, history[k]).force;
    benchmark::DoNotOptimize(total);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(contacts.size()));
}
BENCHMARK(BM_HertzMindlinKernel);

// A settling dense bed: grains on a jittered lattice slightly closer than their diameter, in a
// box of planes, under gravity (about six contacts per grain).
Engine dense_bed(int per_side) {
  ParticleStore p;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> jitter(-0.05e-3, 0.05e-3), radius(1.6e-3, 1.8e-3);
  const double spacing = 3.45e-3;
  std::int64_t id = 0;
  for (int k = 0; k < per_side; ++k)
    for (int j = 0; j < per_side; ++j)
      for (int i = 0; i < per_side; ++i)
        p.add(
            Vec3(i + 0.5, j + 0.5, k + 0.5) * spacing + Vec3(jitter(rng), jitter(rng), jitter(rng)),
            Vec3::Zero(), Vec3::Zero(), radius(rng), 117, 0, id++);
  std::vector<Wall> walls;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.point = Vec3::Zero();
      w.point[axis] = side == 0 ? -0.5e-3 : per_side * spacing + 0.5e-3;
      w.direction = Vec3::Zero();
      w.direction[axis] = side == 0 ? 1 : -1;
      walls.push_back(w);
    }
  EngineSettings settings;
  settings.dt = 5e-6;
  settings.gravity = Vec3(0, 0, -9.81);
  settings.skin = 0.4e-3;
  Engine engine(std::move(p), walls, MaterialTable({epp()}, std::vector<PairOverride>{}), settings);
  engine.run(50);
  return engine;
}

// One whole step (forces dominate); argument: threads.
void BM_EngineStepDenseBed(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Engine engine = dense_bed(30);
  for (auto _ : state) engine.step();
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(engine.particles().size()));
  state.counters["contacts/grain"] =
      static_cast<double>(engine.contact_count()) / engine.particles().size();
}
BENCHMARK(BM_EngineStepDenseBed)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({1, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same at the paper's size (74³ = 405,224 grains): the pair data no longer fits in cache.
void BM_EngineStepPaperSizeBed(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Engine engine = dense_bed(74);
  for (auto _ : state) engine.step();
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(engine.particles().size()));
}
BENCHMARK(BM_EngineStepPaperSizeBed)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);

// The neighbor-list build (binning, sorting, the full list with history carried over).
void BM_NeighborListBuild(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  Engine engine = dense_bed(30);
  for (auto _ : state) engine.rebuild_neighbors();
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(engine.particles().size()));
}
BENCHMARK(BM_NeighborListBuild)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gdrag::dem

BENCHMARK_MAIN();
