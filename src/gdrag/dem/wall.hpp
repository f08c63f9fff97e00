#pragma once
// Analytic walls: an infinite plane, or the inside of an infinite cylinder. Walls do not move.
#include <cmath>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/material.hpp"

namespace gdrag::dem {

struct Wall {
  enum class Kind { plane, cylinder };
  Kind kind = Kind::plane;
  Vec3 point = Vec3::Zero();       // plane: a point on it; cylinder: a point on the axis
  Vec3 direction = Vec3::UnitZ();  // plane: unit normal towards the particles; cylinder: unit axis
  double radius = 0.0;             // cylinder only
  MaterialId material = 0;

  // Distance from a centre at `x` to the wall surface and the unit normal from the wall towards
  // the centre. For a cylinder, particles are inside; for a plane, on the normal's side.
  double gap(const Vec3& x, Vec3& normal) const {
    if (kind == Kind::plane) {
      normal = direction;
      return (x - point).dot(direction);
    }
    const Vec3 d = x - point;
    const Vec3 radial = d - d.dot(direction) * direction;
    const double rho = radial.norm();
    normal = rho > 0 ? Vec3(-radial / rho) : Vec3(Vec3::UnitX());
    return radius - rho;
  }
};

}  // namespace gdrag::dem
