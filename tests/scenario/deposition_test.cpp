#include "gdrag/scenario/deposition.hpp"

#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"

#include "gdrag/scenario/bed_metrics.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::scenario {
namespace {

DepositionSpec small_container() {
  DepositionSpec d;
  d.container_radius = 0.02;
  d.radius_min = 0.0016;
  d.radius_max = 0.0018;
  d.count = 2000;
  return d;
}

dem::ParticleStore as_store(const std::vector<DepositedGrain>& grains) {
  dem::ParticleStore p;
  std::int64_t id = 0;
  for (const DepositedGrain& g : grains)
    p.add(g.position, Vec3::Zero(), Vec3::Zero(), g.radius, 100.0, 0, id++);
  return p;
}

TEST(Deposition, PlacesTheCountWithoutOverlapsInsideTheContainer) {
  const DepositionSpec spec = small_container();
  const auto grains = deposit_grains(spec, 3);
  ASSERT_EQ(grains.size(), 2000u);
  for (const DepositedGrain& g : grains) {
    EXPECT_GE(g.radius, spec.radius_min);
    EXPECT_LE(g.radius, spec.radius_max);
  }
  dem::Wall side{dem::Wall::Kind::cylinder, Vec3::Zero(), Vec3::UnitZ(), spec.container_radius, 0};
  dem::Wall floor{dem::Wall::Kind::plane, Vec3::Zero(), Vec3::UnitZ(), 0.0, 0};
  EXPECT_EQ(check_initial_overlaps(as_store(grains), {side, floor}).fraction, 0.0);
}

TEST(Deposition, IsDeterministicForASeedAndDiffersBetweenSeeds) {
  const auto a = deposit_grains(small_container(), 5);
  const auto b = deposit_grains(small_container(), 5);
  const auto c = deposit_grains(small_container(), 6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].position, b[k].position);
  EXPECT_NE(a[10].position, c[10].position);
}

TEST(Deposition, BuildsADensePileCloseToASettledPacking) {
  const auto grains = deposit_grains(small_container(), 1);
  const BedMetrics m = measure_bed(as_store(grains), BedRegion{Vec3::Zero(), 0.02, 0.0});
  // Random loose packing of spheres is ≈ 0.55 and ballistic (first-contact) deposition ≈ 0.15;
  // lowest-of-32 placement must come within reach of the settled value.
  RecordProperty("packing_fraction", std::to_string(m.packing_fraction));
  EXPECT_GT(m.packing_fraction, 0.45);
  EXPECT_LT(m.packing_fraction, 0.64);  // random close packing bounds any random packing
}

TEST(Deposition, FillHeightBoundsTheGrainTops) {
  DepositionSpec spec = small_container();
  spec.count.reset();
  spec.fill_height = 0.02;
  const auto grains = deposit_grains(spec, 2);
  const BedMetrics m = measure_bed(as_store(grains), BedRegion{Vec3::Zero(), 0.02, 0.0});
  RecordProperty("fill_packing_fraction", std::to_string(m.packing_fraction));
  EXPECT_GT(m.packing_fraction, 0.45);
  for (const DepositedGrain& g : grains) EXPECT_LE(g.position.z() + g.radius, 0.02);
}

TEST(Deposition, RefusesAContainerNarrowerThanAGrain) {
  DepositionSpec spec = small_container();
  spec.container_radius = 0.003;
  EXPECT_THROW(deposit_grains(spec, 1), UserError);
}

TEST(ClearanceHeight, RestsASphereOnTheParticleBelowIt) {
  dem::ParticleStore p;
  p.add(Vec3(0, 0, 0.01), Vec3::Zero(), Vec3::Zero(), 0.002, 100.0, 0, 0);
  // Straight above: centres one radius sum apart.
  EXPECT_NEAR(clearance_height(p, 0, 0, 0.003, 0.0), 0.015, 1e-11);  // 1e-9 × 5 mm contact gap
  // Offset by 3 mm horizontally: sqrt(5² − 3²) = 4 mm above the centre (the 1e-9 gap aside).
  EXPECT_NEAR(clearance_height(p, 0.003, 0, 0.003, 0.0), 0.014, 1e-10);
  // Beside it: only the floor.
  EXPECT_EQ(clearance_height(p, 0.01, 0, 0.003, 0.0), 0.0);
}

}  // namespace
}  // namespace gdrag::scenario
