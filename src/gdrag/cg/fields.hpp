#pragma once
// Coarse-grained continuum fields of a particle snapshot (Goldhirsch 2010; Weinhart et al. 2012):
//   volume fraction φ = Σ V_i K,  density ρ = Σ m_i K,  velocity V = Σ m_i v_i K / ρ,
//   kinetic stress σᵏ = Σ m_i v_i' ⊗ v_i' K  (v' = v − V),
//   contact stress σᶜ = Σ_contacts f_ij ⊗ b_ij ψ_ij,
// K the cut Gaussian (kernel.hpp) and ψ its average along the branch b_ij = r_i − r_j (for a
// wall, or the excluded projectile, from the contact point c to the centre: b = r_i − c). Stress
// is positive in compression. On the axisymmetric grid every field is the azimuthal average of the
// 3D field, its vectors and tensors in the local (r, θ, z) basis.
#include <vector>

#include "gdrag/cg/grid.hpp"
#include "gdrag/core/vec.hpp"
#include "gdrag/io/snapshot.hpp"

namespace gdrag::cg {

struct CoarseGrainingOptions {
  double width = 0.85e-3;           // kernel standard deviation w, m
  bool include_projectile = false;  // by default the fields are those of the grains alone
  bool contact_stress = true;       // computed when the snapshot has contacts
};

struct Fields {
  Grid grid;
  double time = 0.0;
  std::vector<double> volume_fraction;
  // Density and kinetic stress need the grains' masses; without them (has_mass false) they are
  // not written, and the velocity is the volume-weighted mean.
  bool has_mass = true;
  std::vector<double> density;
  std::vector<Vec3> velocity;  // zero where no mass is
  std::vector<Mat3> kinetic_stress;
  bool has_contact_stress = false;  // the snapshot had contacts
  std::vector<Mat3> contact_stress;
};

Fields coarse_grain(const io::Snapshot& snapshot, const Grid& grid,
                    const CoarseGrainingOptions& options);

// The snapshot's grains (or all particles with include_projectile) that reach a grid: the
// bounding box of their centres, padded by the kernel's cutoff.
struct ParticleBounds {
  Vec3 lower, upper;
  double largest_axis_distance;  // of a centre from the vertical axis (axis_x, axis_y)
};
ParticleBounds particle_bounds(const io::Snapshot& snapshot, const CoarseGrainingOptions& options,
                               double axis_x = 0.0, double axis_y = 0.0);

// The grains' mean radius r̄, and half of it: the paper's choice of width, w = r̄/2.
double mean_grain_radius(const io::Snapshot& snapshot);
double default_width(const io::Snapshot& snapshot);

// Σ field × node volume: the integral over the grid (for checks of mass and volume).
double integrate(const Grid& grid, const std::vector<double>& field);

}  // namespace gdrag::cg
