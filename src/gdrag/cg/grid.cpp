#include "gdrag/cg/grid.hpp"

#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"

namespace gdrag::cg {
namespace {

void check_spacing(double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    fail("the grid spacing must be positive, got {}", spacing);
}

std::size_t nodes_between(double lower, double upper, double spacing, const char* axis) {
  if (!(upper >= lower) || !std::isfinite(lower) || !std::isfinite(upper))
    fail("the grid's {} range [{}, {}] is empty or not finite", axis, lower, upper);
  const double count = std::ceil((upper - lower) / spacing - 1e-9) + 1.0;
  if (count > 1e5) fail("the grid has {} nodes along {}: is the spacing in metres?", count, axis);
  return static_cast<std::size_t>(count);
}

}  // namespace

Grid Grid::cartesian(const Vec3& lower, const Vec3& upper, double spacing) {
  check_spacing(spacing);
  Grid grid;
  grid.geometry = Geometry::cartesian;
  grid.spacing = spacing;
  const char* axes[] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    grid.origin[c] = std::floor(lower[c] / spacing) * spacing;
    grid.counts[c] = nodes_between(grid.origin[c], upper[c], spacing, axes[c]);
  }
  return grid;
}

Grid Grid::axisymmetric(double axis_x, double axis_y, double r_max, double z_lower, double z_upper,
                        double spacing) {
  check_spacing(spacing);
  if (!(r_max > 0.0)) fail("the axisymmetric grid needs a positive r_max, got {}", r_max);
  Grid grid;
  grid.geometry = Geometry::axisymmetric;
  grid.spacing = spacing;
  grid.axis_x = axis_x;
  grid.axis_y = axis_y;
  grid.origin = Vec3(0.5 * spacing, 0.0, std::floor(z_lower / spacing) * spacing);
  grid.counts = {nodes_between(0.5 * spacing, r_max, spacing, "r"), 1,
                 nodes_between(grid.origin.z(), z_upper, spacing, "z")};
  return grid;
}

Vec3 Grid::node(std::size_t flat_index) const {
  const std::size_t i = flat_index % counts[0];
  const std::size_t j = (flat_index / counts[0]) % counts[1];
  const std::size_t k = flat_index / (counts[0] * counts[1]);
  return origin +
         spacing * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
}

std::array<std::string, 3> Grid::component_names() const {
  if (geometry == Geometry::axisymmetric) return {"r", "theta", "z"};
  return {"x", "y", "z"};
}

double Grid::node_volume(std::size_t flat_index) const {
  const double cell = spacing * spacing * spacing;
  if (geometry == Geometry::cartesian) return cell;
  return 2.0 * std::numbers::pi * node(flat_index).x() * spacing * spacing;
}

}  // namespace gdrag::cg
