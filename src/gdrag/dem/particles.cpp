#include "gdrag/dem/particles.hpp"

#include <numbers>

namespace gdrag::dem {

void ParticleStore::add(const Vec3& x, const Vec3& v, const Vec3& omega, double r, double density,
                        MaterialId mat, std::int64_t identity) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  add_with_mass(x, v, omega, r, m, mat, identity);
}

void ParticleStore::add_with_mass(const Vec3& x, const Vec3& v, const Vec3& omega, double r,
                                  double m, MaterialId mat, std::int64_t identity) {
  position.push_back(x);
  velocity.push_back(v);
  angular_velocity.push_back(omega);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  material.push_back(mat);
  id.push_back(identity);
  orientation.push_back(Quat::Identity());
}

void ParticleStore::fix(std::size_t k) {
  inv_mass[k] = 0.0;
  inv_inertia[k] = 0.0;
}

namespace {
// values[k] = values[order[k]]. The scratch buffer is kept from call to call: grains are sorted
// at every neighbor-list build, and fresh buffers of that size would be new pages each time.
template <class T>
void apply(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  thread_local std::vector<T> kept;
  // The calling thread's buffer: inside the parallel loop, `kept` would name each thread's own.
  std::vector<T>& scratch = kept;
  scratch.resize(values.size());
  const std::int64_t n = static_cast<std::int64_t>(order.size());
#pragma omp parallel for schedule(static) if (n > kParallelPermute)
  for (std::int64_t k = 0; k < n; ++k) scratch[k] = values[order[k]];
  values.swap(scratch);
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  for_each_array([&](auto& values) { apply(values, order); }, *this);
}

ParticleStore ParticleStore::subset(const std::vector<std::uint32_t>& order) const {
  ParticleStore kept;
  kept.append(*this, order);
  return kept;
}

void ParticleStore::append(const ParticleStore& other, const std::vector<std::uint32_t>& order) {
  for_each_array(
      [&](auto& values, const auto& more) {
        const std::size_t start = values.size();
        values.resize(start + order.size());
        for (std::size_t k = 0; k < order.size(); ++k) values[start + k] = more[order[k]];
      },
      *this, other);
}

void ParticleStore::append(const ParticleStore& other) {
  for_each_array(
      [](auto& values, const auto& more) { values.insert(values.end(), more.begin(), more.end()); },
      *this, other);
}

}  // namespace gdrag::dem
