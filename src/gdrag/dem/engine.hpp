#pragma once
// The DEM engine: owns the particles, walls and contact state and advances them one
// velocity-Verlet step at a time. It knows no files, configs or stages (scenario/ does).
//
// Neighbour search: grains ("small" particles, radius ≤ large_ratio × the smallest radius) are
// binned in a cell grid sized to the largest grain and kept in a half Verlet list with a skin;
// the list is rebuilt when a grain has moved half the skin. Large particles (a projectile ten
// times a grain) stay out of the grid: each has its own list of nearby grains, found by querying
// the grid and refreshed with its own skin, so the grid's cells stay small.
//
// Forces are evaluated per pair into per-pair buffers and then gathered per particle in a fixed
// order, so results do not depend on the number of threads.
#include <cstdint>
#include <iosfwd>
#include <map>
#include <utility>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/hertz_mindlin.hpp"
#include "gdrag/dem/material.hpp"
#include "gdrag/dem/particles.hpp"
#include "gdrag/dem/wall.hpp"

namespace gdrag::dem {

struct EngineSettings {
  double dt = 0.0;
  Vec3 gravity = Vec3::Zero();
  double skin = 0.0;         // Verlet skin of the grain list; 0: a tenth of the smallest diameter
  double large_skin = 0.0;   // skin of a large particle's list; 0: its radius / 4
  double large_ratio = 3.0;  // radius above large_ratio × the smallest radius: kept out of the grid
  RollingModel rolling = RollingModel::none;
  bool sort_particles = true;  // reorder grains by cell at each rebuild (memory locality)
};

// One active contact, for outputs and tests. j < 0: wall number (−1 − j).
struct ContactRecord {
  std::int64_t i = 0, j = 0;  // particle ids
  Vec3 point = Vec3::Zero();
  Vec3 force = Vec3::Zero();  // on i
  double overlap = 0.0;
  double normal_force = 0.0;
};

struct EnergyReport {
  double translational = 0.0;
  double rotational = 0.0;
  double gravitational = 0.0;  // −Σ m g·x
  double elastic = 0.0;        // Hertz normal springs + tangential springs
  double total() const { return translational + rotational + gravitational + elastic; }
};

struct NeighborStats {
  std::uint64_t rebuilds = 0;         // full rebuilds of the grain list
  std::uint64_t large_refreshes = 0;  // refreshes of large particles' lists alone
  std::size_t pairs = 0;              // grain pairs in the list now
};

class Engine {
 public:
  Engine(ParticleStore particles, std::vector<Wall> walls, MaterialTable materials,
         EngineSettings settings);

  void step();
  void run(std::uint64_t steps);
  // Rebuilds the neighbour lists now (they rebuild themselves when needed; for benchmarks).
  void rebuild_neighbors() { rebuild(); }

  double time() const { return time_; }
  std::uint64_t steps_done() const { return steps_; }
  const ParticleStore& particles() const { return p_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  const EngineSettings& settings() const { return settings_; }
  void set_gravity(const Vec3& gravity) { settings_.gravity = gravity; }
  // A new time step from the next step on (velocity Verlet needs nothing recomputed).
  void set_time_step(double dt);
  // A new skin for the grains' list; the list is rebuilt with it now.
  void set_skin(double skin);
  // Sets every velocity and spin to zero (quenching a bed).
  void zero_velocities();
  // Replaces one particle's velocity and spin (launching a projectile).
  void set_velocity(std::size_t index, const Vec3& velocity, const Vec3& angular_velocity);
  // Adds a particle (a projectile into a prepared bed); returns its index. Contact history of
  // the others is kept. Ids must stay unique.
  std::size_t add_particle(const Vec3& x, const Vec3& v, const Vec3& omega, double radius,
                           double mass, MaterialId material, std::int64_t id);
  // After any of the three above, the next step re-evaluates forces (without advancing the
  // contact springs) before it moves anything.

  // The current index of the particle with `id` (indices change when grains are sorted).
  std::size_t index_of(std::int64_t id) const;
  std::vector<ContactRecord> contacts() const;
  std::size_t contact_count() const;
  EnergyReport energy() const;
  Vec3 momentum() const;
  const NeighborStats& neighbor_stats() const { return stats_; }
  // Force on a particle from the last force evaluation: all of it, or its contacts' share only.
  Vec3 force_on(std::size_t index) const { return p_.force[index]; }
  Vec3 contact_force_on(std::size_t index) const {
    return p_.force[index] - p_.mass[index] * settings_.gravity;
  }

  // Checkpoints: the whole state (particles in their current order, neighbour lists, contact
  // history, clocks), so that a loaded engine continues bit-identically to the saved one.
  void save(std::ostream& out) const;
  // Throws UserError when the data is damaged or not an engine state of this version.
  static Engine load(std::istream& in);

 private:
  struct PairList {  // half list in compressed rows: pairs (i, partner[k]) for k in row i
    std::vector<std::uint32_t> row_start, partner;
    // Contact history, split so that a step streams only what its law uses: the tangential
    // springs always, the rolling springs only with EPSD rolling (else empty).
    std::vector<Vec3> shear, rolling;
    std::vector<Vec3> force, partner_torque;  // per pair, from the last evaluation
    std::vector<double> overlap;
    std::vector<std::uint32_t> reverse_start, reverse_pair;  // pairs where a particle is partner
  };
  struct LargeList {  // one large particle's nearby grains
    std::uint32_t owner = 0;
    std::vector<std::uint32_t> partner;
    std::vector<ContactHistory> history;
    std::vector<Vec3> force, owner_torque, partner_torque;
    std::vector<double> overlap;
    Vec3 built_at = Vec3::Zero();
    double grain_drift_at_build = 0.0;
  };
  struct WallList {  // grains near one wall
    std::vector<std::uint32_t> particle;
    std::vector<ContactHistory> history;
    std::vector<Vec3> force;
    std::vector<double> overlap;
  };

  Engine() = default;
  void initialize();
  void kick_and_drift();
  void kick();
  void rebuild();
  // Bins the grains; returns the new order of all particles (grains by cell, then large ones).
  std::vector<std::uint32_t> bin_grains();
  void build_grain_pairs(const std::vector<std::uint32_t>& old_of_new, const PairList& old);
  void build_wall_lists(const std::vector<std::uint32_t>& old_of_new);
  void refresh_large_list(LargeList& list, const std::vector<std::uint32_t>& old_of_new);
  bool large_list_stale(const LargeList& list) const;
  double large_skin_of(std::uint32_t owner) const;
  // Splits the grains into one contiguous range per thread with equal work (pairs, partner
  // shares, one update each), and runs body(begin, end) on each range in parallel. Every loop
  // over grains uses the same ranges, so a thread keeps working on data in its own core's cache.
  void split_grains_for_threads();
  template <class Body>
  void for_grain_ranges(Body&& body);
  void compute_forces(bool advance_springs = true);
  template <RollingModel kRolling>
  void compute_forces_with(bool advance_springs);
  template <RollingModel kRolling>
  void grain_pair_forces(bool advance_springs);
  void gather_partner_forces();
  template <RollingModel kRolling>
  void wall_forces(bool advance_springs);
  template <RollingModel kRolling>
  void large_forces(bool advance_springs);
  template <RollingModel kRolling>
  void large_extra_forces(bool advance_springs);
  [[gnu::always_inline]] ContactGeometry pair_geometry(std::uint32_t i, std::uint32_t j,
                                                       const Vec3& normal, double overlap) const;
  [[gnu::always_inline]] ContactGeometry wall_geometry(std::uint32_t i, const Vec3& normal,
                                                       double overlap) const;

  ParticleStore p_;
  std::vector<Wall> walls_;
  MaterialTable materials_;
  EngineSettings settings_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  bool initialized_ = false;

  std::uint32_t small_count_ = 0;  // grains are [0, small_count_), large particles after
  double smallest_radius_ = 0.0;
  double max_small_radius_ = 0.0;
  std::vector<Vec3> position_at_build_;
  double grain_drift_ = 0.0;  // largest grain displacement since the last rebuild

  // Cell grid over the grains (valid since the last rebuild; grains are sorted by cell).
  Vec3 grid_origin_ = Vec3::Zero();
  double cell_size_ = 0.0;
  std::int64_t nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> grid_order_;  // grain indices by cell (identity when sorted)

  PairList pairs_;
  // Buffers kept between neighbour-list builds (the previous list, the search's partners, the
  // reverse index's fill), so that a build reuses memory instead of touching fresh pages.
  PairList spare_pairs_;
  std::vector<std::vector<std::uint32_t>> search_buffers_;
  std::vector<std::uint32_t> reverse_fill_;
  std::vector<std::uint32_t> thread_split_;  // grains [split[t], split[t+1]) go to thread t
  std::vector<LargeList> large_lists_;
  std::vector<WallList> wall_lists_;
  // Contacts of large particles with walls and with each other, keyed by (id, id or −1 − wall).
  std::map<std::pair<std::int64_t, std::int64_t>, ContactHistory> large_extra_history_;
  NeighborStats stats_;
};

}  // namespace gdrag::dem
