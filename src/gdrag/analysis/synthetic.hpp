#pragma once
// Synthetic impact trajectories from the exact drag law: free flight, entry at v0, the drag-law
// motion until it rests or touches the floor, then rest. Sampled like a sensor (IMU-like rates)
// with optional white Gaussian noise, written in the trajectory currency (lab frame, z up), so
// that any part's tests can feed known γ, κ into their pipeline (fit, IMU round trip, tracking).
#include <cstdint>
#include <optional>

#include "gdrag/io/trajectory.hpp"

namespace gdrag::analysis {

struct SyntheticNoise {       // standard deviations of independent Gaussian noise per sample
  double position = 0.0;      // m, on z
  double velocity = 0.0;      // m/s, on vz
  double acceleration = 0.0;  // m/s², on az (and on fz/m when a force column is written)
};

// The projectile turns about a fixed lab axis at a rate proportional to its speed (as if it
// rolled along its path), so that orientation and angular velocity are known in closed form:
// θ = per_metre × distance, q = exp(θ axis / 2) ⊗ initial, ω = per_metre × speed × axis.
struct SyntheticSpin {
  double per_metre = 0.0;  // rad/m
  Vec3 axis = Vec3(1.0, 0.0, 0.0);
  Quat initial = Quat::Identity();  // at the entry
};

struct SyntheticImpact {
  double mass = 15.72e-3;               // kg (the paper's projectile)
  double diameter = 0.032;              // m
  double bulk_density = 30;             // kg/m³ (P9230)
  double gamma = 0.0;                   // kg/m; see gamma_from_cgd()
  double kappa = 0.0;                   // N/m
  double gravity = 0.0;                 // m/s²
  double v0 = 1.0;                      // m/s, downward, when the leading point touches the surface
  double sample_rate = 1600.0;          // Hz (MetaWear C)
  double lead_time = 0.02;              // s of free flight before entry (shortened so that v > 0)
  double rest_time = 0.02;              // s recorded at rest after stopping
  double max_time = 5.0;                // s after entry at most
  double surface_z = 0.15;              // m, bed surface height
  std::optional<double> floor_z = 0.0;  // m; the record ends when the projectile touches it
  bool write_surface_z = true;  // false: the sidecar leaves surface_z null (depth from onset)
  bool with_velocity = true;
  bool with_acceleration = true;
  bool with_force = false;     // fz = drag force of the bed (m (az + g))
  bool with_rotation = false;  // wx..wz and qw..qz from `spin`
  SyntheticSpin spin;
  SyntheticNoise noise;
  std::uint64_t seed = 1;
};

// γ = C_gd ρ_b π d²/4.
double gamma_from_cgd(double cgd, double bulk_density, double diameter);

// Samples on the grid k / sample_rate; the entry falls on a sample. The sidecar carries mass,
// diameter, bulk_density, gravity, surface_z, floor_z, v0 and, under "synthetic", the true γ, κ,
// entry time and seed.
io::Trajectory synthesize_drag_trajectory(const SyntheticImpact& spec);

}  // namespace gdrag::analysis
