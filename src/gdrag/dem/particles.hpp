#pragma once
// Particle state as a structure of arrays: the hot loops stream through what they need.
#include <cstdint>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/material.hpp"

namespace gdrag::dem {

// Above this many particles, permute() runs on all threads.
inline constexpr std::int64_t kParallelPermute = 65536;

struct ParticleStore {
  std::vector<Vec3> position, velocity, angular_velocity, force, torque;
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<MaterialId> material;
  std::vector<std::int64_t> id;   // stable identity: the index in the input, kept through sorting
  std::vector<Quat> orientation;  // integrated for large particles (projectiles) only

  std::size_t size() const { return position.size(); }

  // Appends a solid sphere of `density`; moment of inertia 2/5 m r².
  void add(const Vec3& x, const Vec3& v, const Vec3& omega, double r, double density,
           MaterialId mat, std::int64_t identity);
  // Appends a sphere of given mass (a projectile whose mass is not density × volume).
  void add_with_mass(const Vec3& x, const Vec3& v, const Vec3& omega, double r, double m,
                     MaterialId mat, std::int64_t identity);
  // Makes particle k immovable (infinite mass and inertia: a fixed obstacle).
  void fix(std::size_t k);
  bool is_fixed(std::size_t k) const { return inv_mass[k] == 0.0; }
  // Reorders every array: new index k holds what was at old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // The particles order[0], order[1], … alone, in that order.
  ParticleStore subset(const std::vector<std::uint32_t>& order) const;
  // Appends every particle of `other`, as it is.
  void append(const ParticleStore& other);
  // Appends the particles order[0], order[1], … of `other` (append(other.subset(order)) without
  // the copy in between).
  void append(const ParticleStore& other, const std::vector<std::uint32_t>& order);

  // f(array of `store`, the same array of each of `others`…) for every per-particle array, in
  // one fixed order: whatever goes over all of a particle's state (reordering, copying,
  // sending) goes through here, so no array is forgotten.
  template <class Store, class... Others, class F>
  static void for_each_array(F&& f, Store& store, Others&... others) {
    f(store.position, others.position...);
    f(store.velocity, others.velocity...);
    f(store.angular_velocity, others.angular_velocity...);
    f(store.force, others.force...);
    f(store.torque, others.torque...);
    f(store.radius, others.radius...);
    f(store.mass, others.mass...);
    f(store.inv_mass, others.inv_mass...);
    f(store.inv_inertia, others.inv_inertia...);
    f(store.material, others.material...);
    f(store.id, others.id...);
    f(store.orientation, others.orientation...);
  }
};

}  // namespace gdrag::dem
