#include "gdrag/cg/fields.hpp"

#include <gtest/gtest.h>

#include "cg/synthetic_beds.hpp"
#include "gdrag/cg/kernel.hpp"
#include "gdrag/core/error.hpp"

using namespace gdrag;

namespace {

io::Snapshot random_cloud(std::size_t count, double box, unsigned seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> coordinate(0.0, box), radius(0.8e-3, 1.2e-3),
      speed(-1.0, 1.0);
  io::Snapshot s;
  for (std::size_t n = 0; n < count; ++n)
    test::add_particle(s, Vec3(coordinate(random), coordinate(random), coordinate(random)),
                       radius(random), 1000.0, Vec3(speed(random), speed(random), speed(random)));
  return s;
}

double total(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum;
}

}  // namespace

// The cut kernel is renormalised, so no mass is lost to the cut: what remains is the grid's
// quadrature error. With spacing w/2 the midpoint sum of a Gaussian is exact to ~1e-10; the
// cut's step (the kernel drops from e^{-4.5} ≈ 1.1 % of its peak to 0) adds an O(h/w) error
// that averages out over many particles: 1e-3 bounds it.
TEST(Fields, MassAndVolumeAreConservedOnBothGrids) {
  const io::Snapshot s = random_cloud(400, 0.02, 1);
  const cg::CoarseGrainingOptions options{1e-3};
  const cg::ParticleBounds bounds = cg::particle_bounds(s, options, 0.01, 0.01);
  const double mass = total(s.masses);
  double volume = 0.0;
  for (double r : s.radii) volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;

  const cg::Grid cartesian = cg::Grid::cartesian(bounds.lower, bounds.upper, 0.5e-3);
  const cg::Fields f3 = cg::coarse_grain(s, cartesian, options);
  EXPECT_NEAR(cg::integrate(cartesian, f3.density) / mass, 1.0, 1e-3);
  EXPECT_NEAR(cg::integrate(cartesian, f3.volume_fraction) / volume, 1.0, 1e-3);

  const cg::Grid rings = cg::Grid::axisymmetric(0.01, 0.01, bounds.largest_axis_distance,
                                                bounds.lower.z(), bounds.upper.z(), 0.5e-3);
  const cg::Fields fa = cg::coarse_grain(s, rings, options);
  EXPECT_NEAR(cg::integrate(rings, fa.density) / mass, 1.0, 1e-3);
}

// Momentum is conserved too, and the kinetic stress integrates to Σ m (v − V)⊗(v − V) where
// the velocity field is uniform; here a bed moving as a whole has no kinetic stress at all.
TEST(Fields, UniformMotionHasVelocityAndNoKineticStress) {
  io::Snapshot s = test::jittered_bed(Vec3::Zero(), Vec3::Constant(0.02), 2.5e-3, 1e-3, 1000.0, 2);
  for (Vec3& v : s.velocities) v = Vec3(0.3, -0.2, 1.5);
  const cg::CoarseGrainingOptions options{0.8e-3};
  const cg::ParticleBounds bounds = cg::particle_bounds(s, options);
  const cg::Fields f =
      cg::coarse_grain(s, cg::Grid::cartesian(bounds.lower, bounds.upper, 1e-3), options);
  for (std::size_t n = 0; n < f.grid.size(); ++n) {
    if (f.density[n] < 1e-6 * 1000.0) continue;  // far outside, only round-off
    EXPECT_NEAR((f.velocity[n] - Vec3(0.3, -0.2, 1.5)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(f.kinetic_stress[n].norm(), 0.0, 1e-9 * f.density[n]);
  }
}

// A non-overlapping uniform random packing, one sphere per 2.5 mm cell (φ = 0.2681): the
// volume-fraction field averaged over a whole number of cells far from the edges returns φ.
// Only particles within the cutoff of the averaging box's faces move the average; their
// scatter is ≈ 0.4 % here, so 1 % (the requirement) holds with margin.
TEST(Fields, UniformRandomPackingReturnsItsPackingFraction) {
  const double cell = 2.5e-3, radius = 1e-3;
  const double expected = 4.0 / 3.0 * std::numbers::pi * std::pow(radius / cell, 3);
  const io::Snapshot s =
      test::jittered_bed(Vec3::Zero(), Vec3::Constant(0.05), cell, radius, 1000.0, 3);
  const cg::CoarseGrainingOptions options{0.5 * radius};  // the paper's w = r/2
  const double h = 0.5e-3;
  const cg::Grid grid = cg::Grid::cartesian(Vec3::Constant(5e-3), Vec3::Constant(45e-3 - h), h);
  const cg::Fields f = cg::coarse_grain(s, grid, options);
  const double mean = total(f.volume_fraction) / static_cast<double>(grid.size());
  EXPECT_NEAR(mean / expected, 1.0, 0.01);
  EXPECT_NEAR(total(f.density) / static_cast<double>(grid.size()) / (1000.0 * expected), 1.0, 0.01);
}

namespace {

// A simple cubic lattice (spacing a) compressed by a force F on every bond, held between a floor
// and a lid: the stress inside is σ = F/a² I (compression positive).
struct CompressedLattice {
  io::Snapshot snapshot;
  double a = 2e-3, force = 0.5;
  int n = 10;

  CompressedLattice() {
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          test::add_particle(snapshot, a * Vec3(i, j, k), 0.51 * a, 1000.0);
    snapshot.has_contacts = true;
    const auto id = [&](int i, int j, int k) {
      return static_cast<std::int64_t>(i + n * (j + n * k));
    };
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 here = a * Vec3(i, j, k);
          if (i + 1 < n)
            snapshot.contacts.push_back(
                {id(i, j, k), id(i + 1, j, k), here + Vec3(0.5 * a, 0, 0), Vec3(-force, 0, 0)});
          if (j + 1 < n)
            snapshot.contacts.push_back(
                {id(i, j, k), id(i, j + 1, k), here + Vec3(0, 0.5 * a, 0), Vec3(0, -force, 0)});
          if (k + 1 < n)
            snapshot.contacts.push_back(
                {id(i, j, k), id(i, j, k + 1), here + Vec3(0, 0, 0.5 * a), Vec3(0, 0, -force)});
          if (k == 0)
            snapshot.contacts.push_back(
                {id(i, j, k), -1, here - Vec3(0, 0, 0.5 * a), Vec3(0, 0, force)});
          if (k == n - 1)
            snapshot.contacts.push_back(
                {id(i, j, k), -2, here + Vec3(0, 0, 0.5 * a), Vec3(0, 0, -force)});
        }
  }
};

}  // namespace

// With w = 0.6 a the rows of bonds blur into a uniform field: their modulation is
// 2 exp(−2π² w²/a²) ≈ 0.2 %, so interior nodes must match F/a² within 1 %.
TEST(Fields, CompressedLatticeHasTheExpectedContactStress) {
  const CompressedLattice lattice;
  const double w = 0.6 * lattice.a, expected = lattice.force / (lattice.a * lattice.a);
  const cg::CoarseGrainingOptions options{w};
  const cg::ParticleBounds bounds = cg::particle_bounds(lattice.snapshot, options);
  const cg::Grid grid = cg::Grid::cartesian(bounds.lower, bounds.upper, 0.5 * lattice.a);
  const cg::Fields f = cg::coarse_grain(lattice.snapshot, grid, options);
  ASSERT_TRUE(f.has_contact_stress);
  const double margin = cg::GaussianKernel(w).cutoff() + lattice.a;
  const double extent = lattice.a * (lattice.n - 1);
  std::size_t interior = 0;
  Mat3 integral = Mat3::Zero();
  for (std::size_t node = 0; node < grid.size(); ++node) {
    integral += f.contact_stress[node] * grid.node_volume(node);
    const Vec3 x = grid.node(node);
    if ((x.array() < margin).any() || (x.array() > extent - margin).any()) continue;
    ++interior;
    EXPECT_NEAR(f.contact_stress[node](0, 0) / expected, 1.0, 0.01);
    EXPECT_NEAR(f.contact_stress[node](1, 1) / expected, 1.0, 0.01);
    EXPECT_NEAR(f.contact_stress[node](2, 2) / expected, 1.0, 0.01);
    EXPECT_NEAR(f.contact_stress[node](0, 1) / expected, 0.0, 1e-3);
  }
  EXPECT_GT(interior, 50u);
  // Over all space the field integrates to Σ f ⊗ branch: F a per bond, F a/2 per wall contact
  // (the branch runs from the contact point). σ_zz: n² columns of (n − 1) bonds + 2 half bonds.
  // The grid sums the cut kernel's step; with the bonds on grid lines that error is systematic
  // rather than averaged out (measured 1.6e-3 at h = a/2), hence 3e-3.
  const double bonds_per_direction = lattice.n * lattice.n * (lattice.n - 1.0);
  const double fa = lattice.force * lattice.a;
  EXPECT_NEAR(integral(0, 0) / (bonds_per_direction * fa), 1.0, 3e-3);
  EXPECT_NEAR(integral(2, 2) / ((bonds_per_direction + lattice.n * lattice.n) * fa), 1.0, 3e-3);
}

namespace {

// Rings of particles about the z axis, evenly spaced in azimuth, with velocities and contact
// forces that depend on (ρ, z) only (in the local cylindrical basis): an axisymmetric state.
io::Snapshot ring_state() {
  io::Snapshot s;
  const int per_ring = 120, rings = 10, layers = 10;
  const double step = 1e-3;
  const auto id = [&](int ring, int layer, int n) {
    return static_cast<std::int64_t>(n + per_ring * (ring + rings * layer));
  };
  for (int layer = 0; layer < layers; ++layer)
    for (int ring = 0; ring < rings; ++ring)
      for (int n = 0; n < per_ring; ++n) {
        const double rho = step * (ring + 1), z = step * layer;
        const double theta = 2.0 * std::numbers::pi * (n + 0.3) / per_ring;
        const Vec3 er(std::cos(theta), std::sin(theta), 0.0),
            et(-std::sin(theta), std::cos(theta), 0.0);
        const double vr = 20.0 * rho, vt = 0.05, vz = -0.2 + 0.01 * layer + (n % 2 ? 0.02 : -0.02);
        test::add_particle(s, rho * er + Vec3(0, 0, z), 0.4e-3, 1000.0,
                           vr * er + vt * et + Vec3(0, 0, vz));
      }
  s.has_contacts = true;
  for (int layer = 0; layer < layers; ++layer)
    for (int ring = 0; ring < rings; ++ring)
      for (int n = 0; n < per_ring; ++n) {
        const std::size_t k = static_cast<std::size_t>(id(ring, layer, n));
        const Vec3& p = s.positions[k];
        const Vec3 er = Vec3(p.x(), p.y(), 0).normalized(), et(-er.y(), er.x(), 0.0);
        if (ring + 1 < rings)  // outward neighbor pushes inward, with some tangential friction
          s.contacts.push_back({id(ring, layer, n), id(ring + 1, layer, n), p + 0.5e-3 * er,
                                -(1.0 + 0.1 * ring) * er + 0.3 * et});
        if (layer + 1 < layers)
          s.contacts.push_back({id(ring, layer, n), id(ring, layer + 1, n), p + Vec3(0, 0, 0.5e-3),
                                Vec3(0, 0, -2.0) + 0.2 * er});
      }
  return s;
}

double largest(const std::vector<double>& values) {
  double m = 0.0;
  for (double v : values) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

// The azimuthal average (exact in θ up to the quadrature) must equal the 3D field along the
// ray θ = 0, where the Cartesian basis (x, y, z) is the cylindrical (r, θ, z). With 120 particles
// per ring (ρ ≤ 10 w) the 3D field's azimuthal ripple is below e^{-18}; what remains is the
// quadrature error, which the tolerances (0.5 % of each field's largest value) bound.
TEST(Fields, CartesianAndAxisymmetricGridsAgreeForAnAxisymmetricState) {
  const io::Snapshot s = ring_state();
  const cg::CoarseGrainingOptions options{1e-3};
  const double h = 1e-3;
  const cg::Grid rings = cg::Grid::axisymmetric(0.0, 0.0, 10e-3, 0.0, 9e-3, h);
  cg::Grid ray = rings;  // the same nodes, as a plane of the 3D grid at y = 0
  ray.geometry = cg::Geometry::cartesian;
  const cg::Fields fa = cg::coarse_grain(s, rings, options);
  const cg::Fields f3 = cg::coarse_grain(s, ray, options);
  const double phi_scale = largest(f3.volume_fraction);
  double velocity_scale = 0.0, kinetic_scale = 0.0, contact_scale = 0.0;
  for (std::size_t n = 0; n < ray.size(); ++n) {
    velocity_scale = std::max(velocity_scale, f3.velocity[n].cwiseAbs().maxCoeff());
    kinetic_scale = std::max(kinetic_scale, f3.kinetic_stress[n].cwiseAbs().maxCoeff());
    contact_scale = std::max(contact_scale, f3.contact_stress[n].cwiseAbs().maxCoeff());
  }
  ASSERT_GT(kinetic_scale, 0.0);
  ASSERT_GT(contact_scale, 0.0);
  for (std::size_t n = 0; n < ray.size(); ++n) {
    SCOPED_TRACE(testing::Message() << "node " << ray.node(n).transpose());
    EXPECT_NEAR(fa.volume_fraction[n], f3.volume_fraction[n], 5e-3 * phi_scale);
    if (f3.density[n] > 1e-3 * largest(f3.density)) {
      EXPECT_LT((fa.velocity[n] - f3.velocity[n]).cwiseAbs().maxCoeff(), 5e-3 * velocity_scale);
      EXPECT_LT((fa.kinetic_stress[n] - f3.kinetic_stress[n]).cwiseAbs().maxCoeff(),
                5e-3 * kinetic_scale);
    }
    EXPECT_LT((fa.contact_stress[n] - f3.contact_stress[n]).cwiseAbs().maxCoeff(),
              5e-3 * contact_scale);
  }
}

TEST(Fields, ProjectileIsLeftOutUnlessAsked) {
  io::Snapshot s;
  test::add_particle(s, Vec3::Zero(), 1e-3, 1000.0);
  test::add_particle(s, Vec3(0.01, 0, 0), 5e-3, 900.0, Vec3::Zero(), io::ParticleKind::projectile);
  cg::CoarseGrainingOptions options{1e-3};
  const cg::Grid grid =
      cg::Grid::cartesian(Vec3(-5e-3, -5e-3, -5e-3), Vec3(15e-3, 5e-3, 5e-3), 0.5e-3);
  EXPECT_NEAR(cg::integrate(grid, cg::coarse_grain(s, grid, options).density) / s.masses[0], 1.0,
              1e-3);
  options.include_projectile = true;
  EXPECT_NEAR(
      cg::integrate(grid, cg::coarse_grain(s, grid, options).density) / (s.masses[0] + s.masses[1]),
      1.0, 1e-3);
}

TEST(Fields, BadGridsAndSnapshotsAreUserErrors) {
  EXPECT_THROW(cg::Grid::cartesian(Vec3::Zero(), Vec3::Ones(), 0.0), UserError);
  EXPECT_THROW(cg::Grid::cartesian(Vec3::Ones(), Vec3::Zero(), 0.1), UserError);
  EXPECT_THROW(cg::Grid::cartesian(Vec3::Zero(), Vec3::Ones(), 1e-6),
               UserError);  // 1e6 nodes per axis
  EXPECT_THROW(cg::Grid::axisymmetric(0, 0, -1.0, 0, 1, 0.1), UserError);
  io::Snapshot empty;
  EXPECT_THROW(cg::particle_bounds(empty, {1e-3}), UserError);
  io::Snapshot s;
  test::add_particle(s, Vec3::Zero(), 1e-3, 1000.0);
  s.has_contacts = true;
  s.contacts.push_back({0, 7, Vec3::Zero(), Vec3::UnitX()});
  EXPECT_THROW(cg::coarse_grain(s, cg::Grid::cartesian(Vec3::Zero(), Vec3::Zero(), 1e-3), {1e-3}),
               UserError);
}
