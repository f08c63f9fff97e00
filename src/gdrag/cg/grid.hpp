#pragma once
// Where fields are evaluated: a regular 3D grid (x, y, z), or a regular (r, z) grid about a
// vertical axis whose values are azimuthal averages (vectors and tensors in the local (r, θ, z)
// basis). Axisymmetric nodes sit at r = (i + ½) h, so none lies on the axis itself.
#include <array>
#include <cstddef>
#include <string>

#include "gdrag/core/vec.hpp"

namespace gdrag::cg {

enum class Geometry { cartesian, axisymmetric };

struct Grid {
  Geometry geometry = Geometry::cartesian;
  // Cartesian: the first node. Axisymmetric: (r of the first node, unused, z of the first node).
  Vec3 origin = Vec3::Zero();
  double spacing = 1e-3;
  std::array<std::size_t, 3> counts{1, 1, 1};  // axisymmetric: {nr, 1, nz}
  double axis_x = 0.0, axis_y = 0.0;           // axisymmetric: the axis (vertical) position

  // The nodes covering [lower, upper] (snapped outward to whole spacings).
  static Grid cartesian(const Vec3& lower, const Vec3& upper, double spacing);
  // Rings up to r_max about (axis_x, axis_y), levels covering [z_lower, z_upper].
  static Grid axisymmetric(double axis_x, double axis_y, double r_max, double z_lower,
                           double z_upper, double spacing);

  std::size_t size() const { return counts[0] * counts[1] * counts[2]; }
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return i + counts[0] * (j + counts[1] * k);
  }
  // Node coordinates: (x, y, z), or (r, 0, z) on the axisymmetric grid.
  Vec3 node(std::size_t flat_index) const;
  // Names of the coordinates and of vector/tensor components: "x","y","z" or "r","theta","z".
  std::array<std::string, 3> component_names() const;
  // The volume a node stands for (h³, or 2π r h² for a ring), for integrals over the grid.
  double node_volume(std::size_t flat_index) const;
};

}  // namespace gdrag::cg
