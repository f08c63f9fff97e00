#pragma once
// The DEM engine: owns the particles, walls and contact state and advances them one
// velocity-Verlet step at a time. It knows no files, configs or stages (scenario/ does).
//
// Neighbor search: grains ("small" particles, radius ≤ large_ratio × the smallest radius) are
// binned in a cell grid sized to the largest grain and kept in a half Verlet list with a skin;
// the list is rebuilt when a grain has moved half the skin. Large particles (a projectile ten
// times a grain) stay out of the grid: each has its own list of nearby grains, found by querying
// the grid and refreshed with its own skin, so the grid's cells stay small.
//
// Forces: the grains are cut into force blocks, contiguous in the cell order, so that a block's
// pairs reach no further than the next block. Each pair's force goes straight to both grains
// (no per-pair buffers, no gather), in the order of the blocks; only where two threads' runs of
// blocks meet do shares wait in short lists. A block's pairs are swept as one flat list, not row
// by row (rows are too short for loops). The order of additions depends on the blocks alone, so
// results do not depend on the number of threads.
//
// Resting grains: a grain without velocity, spin or contacts stays exactly where it is while
// nothing touches it (gravity zero). Such grains are skipped until a moving grain reaches them;
// skipping changes no bit of the result. A relaxed, quenched bed hit in microgravity is mostly
// at rest for much of the impact.
//
// The grains' kick and drift: a step that can rebuild no list (bounded from the last drift's
// fastest grain and the last forces' largest acceleration) kicks and drifts the grains inside
// the pair pass, each block just before the pairs that read it, instead of in a pass of its own
// over all grains. The arithmetic and its order are the same either way.
#include <algorithm>
#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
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
  bool skip_resting = true;    // skip grains at rest without contacts (exact; see above)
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

  void step() { run(1); }
  void run(std::uint64_t steps) { run_watching(steps, nullptr); }
  // Runs up to `steps` steps and calls after_step() after each; it returns true to stop there.
  // Returns the steps taken. Inside after_step() the large particles (a projectile), the clock
  // and all forces are up to date, but the grains' velocities still lack the step's closing half
  // kick: it is merged into the next step's opening one (one pass over the grains, not two) and
  // applied when the run returns.
  template <class AfterStep>
  std::uint64_t run_watching(std::uint64_t steps, AfterStep&& after_step);
  // Rebuilds the neighbor lists now (they rebuild themselves when needed; for benchmarks).
  void rebuild_neighbors() { rebuild(); }
  // Whether a step may kick and drift the grains inside the pair pass (see the top of this
  // file; on by default). Either way gives the same bits: the switch is for tests and timings.
  void allow_drift_in_pair_pass(bool allowed) { drift_in_pair_pass_allowed_ = allowed; }

  double time() const { return time_; }
  std::uint64_t steps_done() const { return steps_; }
  const ParticleStore& particles() const { return p_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  const EngineSettings& settings() const { return settings_; }
  // A new gravity from the next step on; wakes every resting grain.
  void set_gravity(const Vec3& gravity);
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
  // Steps since construction or loading whose grain drift ran inside the pair pass.
  std::uint64_t drifts_in_pair_pass() const { return drifts_in_pair_pass_; }
  // Grains skipped by the last step: at rest and free of contacts (see the top of this file).
  std::size_t resting_count() const;
  // Force on a particle from the last force evaluation: all of it, or its contacts' share only.
  Vec3 force_on(std::size_t index) const { return p_.force[index]; }
  Vec3 contact_force_on(std::size_t index) const {
    return p_.force[index] - p_.mass[index] * settings_.gravity;
  }

  // Checkpoints: the whole state (particles in their current order, neighbor lists, contact
  // history, clocks), so that a loaded engine continues bit-identically to the saved one.
  void save(std::ostream& out) const;
  // Throws UserError when the data is damaged or not an engine state of this version.
  static Engine load(std::istream& in);

 private:
  struct PairList {  // half list in compressed rows: pairs (i, partner[k] > i) for k in row i
    std::vector<std::uint32_t> row_start, partner;
    std::vector<std::uint32_t> owner;  // the grain of each pair's row (follows from row_start)
    // Sets owner for the rows [begin, end) (owner sized already).
    void set_owners(std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t i = begin; i < end; ++i)
        std::fill(owner.begin() + row_start[i], owner.begin() + row_start[i + 1], i);
    }
    // Contact history, split so that a step streams only what its law uses: the tangential
    // springs always, the rolling springs only with EPSD rolling (else empty).
    std::vector<Vec3> shear, rolling;
    std::vector<Vec3> force;      // on i, from the last evaluation (written for contacts only)
    std::vector<double> overlap;  // 0: apart (then shear and force are zero too)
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
  // One step up to the forces at its end; the closing half kick is done for the large particles
  // only. close_grains: first give the grains the previous step's closing half kick.
  void advance_to_forces(bool close_grains);
  void kick_and_drift(bool close_grains);
  // The kick and drift of grains [begin, end) (with the closing kick of the step before when
  // close_grains); raises the running maxima of displacement² and speed².
  void drift_grains(std::uint32_t begin, std::uint32_t end, bool close_grains,
                    double& farthest_squared, double& fastest_squared);
  // The drift's maxima (squared, per thread) into grain_drift_, drift_bound_ and speed_bound_.
  void finish_drift(const std::vector<double>& farthest, const std::vector<double>& fastest);
  void drift_large();
  // Whether no neighbor list can go stale in this step's drift (see the top of this file).
  bool drift_fits_lists() const;
  void kick_grains();
  void kick_large();
  void kick_one(std::size_t k);
  void close_grain(std::uint32_t k);
  void rebuild();
  // Bins the grains; returns the new order of all particles (grains by cell, then large ones).
  std::vector<std::uint32_t> bin_grains();
  void build_grain_pairs(const std::vector<std::uint32_t>& old_of_new, const PairList& old);
  void build_wall_lists(const std::vector<std::uint32_t>& old_of_new);
  void refresh_large_list(LargeList& list, const std::vector<std::uint32_t>& old_of_new);
  bool large_list_stale(const LargeList& list) const;
  double large_skin_of(std::uint32_t owner) const;
  // Cuts the grains into force blocks (see the top of this file) from the pair list.
  void split_force_blocks();
  // Shares the blocks among the threads: each thread gets a run of blocks with equal work
  // (moving grains weigh much more than resting ones). Every loop over grains gives a thread the
  // same blocks, so that their data stays in its core's cache. Changes no result.
  void balance_threads();
  void carry_block_times(const std::vector<std::uint32_t>& old_start,
                         const std::vector<double>& old_seconds);
  // Runs body(thread, begin, end) on the grains of each thread's blocks, threads in parallel.
  template <class Body>
  void for_grain_blocks(Body&& body);
  // The large particles' forces and torques back to their start: gravity alone.
  void reset_large_forces();
  // With drift.wanted, the grains are kicked and drifted inside the pair pass.
  struct DriftInPass {  // {} (no drift) by default
    bool wanted;
    bool close_grains;
  };
  void compute_forces(bool advance_springs = true, DriftInPass drift = {});
  template <RollingModel kRolling>
  void compute_forces_with(bool advance_springs, DriftInPass drift);
  // |F|²/m² of grain k from the forces now.
  double acceleration_squared(std::uint32_t k) const {
    return p_.force[k].squaredNorm() * (p_.inv_mass[k] * p_.inv_mass[k]);
  }
  // Largest |F|/m over the grains in [begin, end) that the next step kicks, squared.
  double largest_acceleration_squared(std::uint32_t begin, std::uint32_t end) const;
  template <RollingModel kRolling>
  void grain_pair_forces(bool advance_springs, DriftInPass drift, double& steepest);
  // A contact's share of force and torque for one grain, held to be added later.
  struct HeldShare {
    std::uint32_t grain;
    Vec3 force, torque;
  };
  // The grains [begin, end) that a block's pairs add their shares to directly.
  struct ShareTargets {
    std::uint32_t begin, end;
  };
  void start_block_forces(std::uint32_t block);
  template <RollingModel kRolling>
  void block_pair_forces(std::uint32_t block, bool advance_springs, ShareTargets direct,
                         std::vector<HeldShare>& own);
  void add_shares(const std::vector<HeldShare>& shares);
  template <RollingModel kRolling>
  void finish_block(std::uint32_t block, bool advance_springs, double& steepest);
  template <RollingModel kRolling>
  void block_wall_forces(std::uint32_t block, bool advance_springs);
  template <RollingModel kRolling>
  void large_forces(bool advance_springs, double& steepest);
  template <RollingModel kRolling>
  void large_extra_forces(bool advance_springs);
  // The cell of a point along the grid's axes (points outside go to the outer cells).
  std::array<std::int64_t, 3> cell_of_point(const Vec3& x) const;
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
  // The material of every grain when they all share one (the pair pass then reads one pair's
  // constants for all its contacts); grains keep their materials.
  std::optional<MaterialId> grain_material_;
  std::optional<MaterialId> shared_grain_material() const;
  std::vector<Vec3> position_at_build_;
  // The largest displacement since the last rebuild among the grains that moved in the last step.
  double grain_drift_ = 0.0;
  // Bounds for drift_fits_lists() (infinite: unknown, as after loading or a change of state):
  // every grain's displacement since the last rebuild, the grains' speeds after the last drift,
  // and their accelerations in the last force evaluation.
  static constexpr double kUnknown = std::numeric_limits<double>::infinity();
  double drift_bound_ = kUnknown;
  double speed_bound_ = kUnknown;
  double acceleration_bound_ = kUnknown;
  bool drift_in_pair_pass_allowed_ = true;
  std::uint64_t drifts_in_pair_pass_ = 0;

  // Cell grid over the grains (valid since the last rebuild; grains are sorted by cell). Its
  // axes, fastest-varying first, are the box's axes grid_axes_; nx_, ny_, nz_ count the cells
  // along them (the slowest axis is the one with most cells, see bin_grains).
  Vec3 grid_origin_ = Vec3::Zero();
  double cell_size_ = 0.0;
  std::array<int, 3> grid_axes_ = {0, 1, 2};
  std::int64_t nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> grid_order_;  // grain indices by cell (identity when sorted)

  PairList pairs_;
  // Buffers kept between neighbor-list builds (the previous list, the search's partners), so
  // that a build reuses memory instead of touching fresh pages.
  PairList spare_pairs_;
  std::vector<std::vector<std::uint32_t>> search_buffers_;
  std::vector<std::uint32_t> block_start_;    // force block b: grains [start[b], start[b+1])
  std::vector<std::uint32_t> thread_blocks_;  // thread t runs blocks [blocks[t], blocks[t+1])
  std::vector<double> block_seconds_;         // time each block's loops took since the last balance
  // Shares held where two threads' runs of blocks meet (see grain_pair_forces): per block, those
  // for the next block's grains; per thread, those of its first block for that block's grains.
  std::vector<std::vector<HeldShare>> carry_, held_;
  std::uint64_t balanced_at_step_ = 0;
  // Per grain: moving or touching something at the last step's end (else at rest and skipped),
  // and touched by a contact in the force evaluation under way.
  // (Not bytes: a store through a char type may alias anything, and would make the compiler
  // reload every array's address in the pair loop after each contact.)
  using Flag = std::uint16_t;
  std::vector<Flag> awake_, touched_;
  std::vector<LargeList> large_lists_;
  std::vector<WallList> wall_lists_;
  // Contacts of large particles with walls and with each other, keyed by (id, id or −1 − wall).
  std::map<std::pair<std::int64_t, std::int64_t>, ContactHistory> large_extra_history_;
  NeighborStats stats_;
};

template <class AfterStep>
std::uint64_t Engine::run_watching(std::uint64_t steps, AfterStep&& after_step) {
  std::uint64_t done = 0;
  bool stop = false;
  while (done < steps && !stop) {
    advance_to_forces(done > 0);
    ++done;
    if constexpr (!std::is_same_v<std::decay_t<AfterStep>, std::nullptr_t>) stop = after_step();
  }
  if (done > 0) kick_grains();
  return done;
}

}  // namespace gdrag::dem
