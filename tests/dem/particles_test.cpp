#include "gdrag/dem/particles.hpp"

#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

namespace gdrag::dem {
namespace {

// Large enough that the reordering runs on all threads, where every thread must fill the
// calling thread's buffer.
TEST(ParticleStore, PermuteMovesEveryArrayAlongOnAnyThreadCount) {
  const std::size_t n = static_cast<std::size_t>(kParallelPermute) + 4321;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    ParticleStore p;
    for (std::size_t k = 0; k < n; ++k) {
      const double s = static_cast<double>(k);
      p.add(Vec3(s, 2 * s, 3 * s), Vec3(-s, 0, 1), Vec3(0, s, 0), 1.0 + s * 1e-6, 100.0,
            static_cast<MaterialId>(k % 3), static_cast<std::int64_t>(k));
    }
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::shuffle(order.begin(), order.end(), std::mt19937(5));
    p.permute(order);
    p.permute(order);  // twice: the second reuses the first's buffers
    ASSERT_EQ(p.size(), n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t was = order[order[k]];
      const double s = static_cast<double>(was);
      ASSERT_EQ(p.id[k], static_cast<std::int64_t>(was)) << k;
      ASSERT_EQ(p.position[k], Vec3(s, 2 * s, 3 * s)) << k;
      ASSERT_EQ(p.velocity[k], Vec3(-s, 0, 1)) << k;
      ASSERT_EQ(p.angular_velocity[k], Vec3(0, s, 0)) << k;
      ASSERT_EQ(p.radius[k], 1.0 + s * 1e-6) << k;
      ASSERT_EQ(p.material[k], static_cast<MaterialId>(was % 3)) << k;
    }
  }
  omp_set_num_threads(2);
}

}  // namespace
}  // namespace gdrag::dem
