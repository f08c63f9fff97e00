#pragma once
// The DEM engine: owns the particles, walls and contact state and advances them one
// velocity-Verlet step at a time. It knows no files, configs or stages (scenario/ does). It
// orchestrates the step; each concern lives in its own file:
//
//   cell_grid.*         the cell grid the neighbor lists are built from
//   grain_pairs.*       the half list of grain pairs and the carrying of contact history
//   list_validity.hpp   when the lists go stale (bounds on the grains' drift)
//   force_blocks.*      force blocks and the threads' runs of them
//   grain_activity.hpp  resting grains, skipped exactly; frozen grains (adaptive mode)
//   adaptive_activity.cpp  which grains freeze and when they wake (adaptive mode)
//   integration.cpp     kick and drift
//   pair_pass.cpp       the grain pair pass (with each block's wall contacts)
//   wall_contacts.*     grains against walls
//   large_particles.*, large_particle_forces.cpp   projectiles, kept out of the grid
//   contact_models.hpp  the contact laws (hertz_mindlin.hpp, hooke.hpp), chosen at run time
//   diagnostics.cpp     contacts, energy, momentum
//   engine_state.cpp    save() and load()
//
// Grains are the particles of radius ≤ large_ratio × the smallest radius; larger ones (a
// projectile ten times a grain) are large particles. The order of every sum depends on the
// force blocks alone, so results do not depend on the number of threads; grains at rest are
// skipped without changing a bit; a step that can rebuild no list kicks and drifts the grains
// inside the pair pass, each block just before the pairs that read it, with the same arithmetic.
#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "gdrag/core/vec.hpp"
#include "gdrag/dem/cell_grid.hpp"
#include "gdrag/dem/contact.hpp"
#include "gdrag/dem/contact_list.hpp"
#include "gdrag/dem/decomposition.hpp"
#include "gdrag/dem/force_blocks.hpp"
#include "gdrag/dem/grain_activity.hpp"
#include "gdrag/dem/grain_pairs.hpp"
#include "gdrag/dem/large_particles.hpp"
#include "gdrag/dem/list_validity.hpp"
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
  bool sort_particles = true;    // reorder grains by cell at each rebuild (memory locality)
  bool skip_resting = true;      // skip grains at rest without contacts (exact; see above)
  ActivitySettings activity;     // exact unless chosen otherwise (grain_activity.hpp)
  ContactModelSettings contact;  // Hertz–Mindlin unless chosen otherwise (contact_models.hpp)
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
  double elastic = 0.0;        // the contact model's springs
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
  // Force blocks of about `grains` grains from the next rebuild on (ForceBlocks::kGrainsPerBlock
  // by default). Where the blocks are cut gives the same bits, as a split of the grains over
  // processes must: the switch is for the tests that check it.
  void set_grains_per_block(std::uint32_t grains) { blocks_.set_grains_per_block(grains); }
  std::uint32_t force_block_count() const { return blocks_.count(); }

  // Spreads the grains over the ranks of `comm` (slabs of the cell grid, decomposition.hpp),
  // with the bits of one process. Every rank calls it on the same engine: one just constructed
  // (spread at its first step) or one loaded from a checkpoint, on any number of ranks (split
  // as its last rebuild left it). Large particles are on every rank.
  void distribute(const parallel::Communicator& comm);
  // An engine built spread: rank 0 passes every particle (`whole`, in the input order), the
  // other ranks an empty store. Each rank is sent its piece of the grains (consecutive in that
  // order, rank by rank) and holds that alone; the first step's rebuild sends each grain to the
  // rank that owns it, as for an engine spread by distribute(), with the same bits. So a bed of
  // millions of grains never sits whole in every rank's memory. Particles too large to be
  // grains (large_ratio) would be on every rank: with any of them, every rank builds the whole
  // engine and distribute()s it. One process: the engine of `whole`.
  static Engine spread_from(ParticleStore whole, std::vector<Wall> walls, MaterialTable materials,
                            EngineSettings settings, const parallel::Communicator& comm);
  bool distributed() const { return decomposition_.active(); }
  // The grains this rank owns are [owned_begin(), owned_end()); the others here are ghosts
  // (copies of a neighbor's). One process owns every grain.
  std::uint32_t owned_begin() const { return distributed() ? decomposition_.owned_begin : 0; }
  std::uint32_t owned_end() const {
    return distributed() ? decomposition_.owned_end : grain_count_;
  }
  bool owns(std::uint32_t grain) const { return grain >= owned_begin() && grain < owned_end(); }
  const Decomposition& decomposition() const { return decomposition_; }
  // Whether this rank is the one that writes the run's files (rank 0; one process always).
  bool writes_files() const { return !distributed() || decomposition_.comm->root(); }
  // At rank 0: every grain of the run in the global order (one process's order), with the
  // large particles after them; elsewhere empty. One process: its particles.
  ParticleStore gather_particles() const;
  // At rank 0: the one-process engine this spread one stands for (its save() gives the bytes
  // one process would have saved); elsewhere nothing. Every rank calls it.
  std::optional<Engine> assembled() const;

  double time() const { return time_; }
  std::uint64_t steps_done() const { return steps_; }
  const ParticleStore& particles() const { return p_; }
  // Grains are the particles [0, grain_count()); large particles follow.
  std::uint32_t grain_count() const { return grain_count_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  const EngineSettings& settings() const { return settings_; }
  // A new gravity from the next step on; wakes every resting grain.
  void set_gravity(const Vec3& gravity);
  // A new time step from the next step on (velocity Verlet needs nothing recomputed).
  void set_time_step(double dt);
  // A new skin for the grains' list; the list is rebuilt with it now.
  void set_skin(double skin);
  // Exact or adaptive from the next step on (grain_activity.hpp); back to exact wakes every
  // frozen grain.
  void set_activity(const ActivitySettings& activity);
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
  // Spread over ranks, contacts() is collective and rank 0 gets every contact of the run in one
  // process's order (the others get none).
  std::vector<ContactRecord> contacts() const;
  // Spread over ranks, these are collective: every rank calls them and gets the same value,
  // one process's bits (see diagnostics.cpp).
  std::size_t contact_count() const;
  // The particles of the whole run: every rank's grains, the large particles once.
  std::uint64_t total_particles() const;
  // Σ term(particles(), k) over the run's particles in one process's order: the grains in the
  // global order, then the large particles.
  using ParticleTerm = std::function<double(const ParticleStore&, std::size_t)>;
  double ordered_sum(const ParticleTerm& term) const;
  EnergyReport energy() const;
  Vec3 momentum() const;
  const NeighborStats& neighbor_stats() const { return stats_; }
  // Steps since construction or loading whose grain drift ran inside the pair pass.
  std::uint64_t drifts_in_pair_pass() const { return drifts_in_pair_pass_; }
  // Grains skipped by the last step: at rest and free of contacts (see the top of this file).
  std::size_t resting_count() const;
  // Grains frozen in adaptive mode now (over all ranks: every rank calls it), how often they
  // were classified, and how often frozen grains were woken between classifications.
  std::size_t frozen_count() const;
  bool frozen(std::uint32_t grain) const { return activity_.frozen(grain); }
  std::uint64_t classifications() const { return classifications_; }
  std::uint64_t wake_rounds() const { return wake_rounds_; }
  // Force on a particle from the last force evaluation: all of it, or its contacts' share only.
  Vec3 force_on(std::size_t index) const { return p_.force[index]; }
  Vec3 contact_force_on(std::size_t index) const {
    return p_.force[index] - p_.mass[index] * settings_.gravity;
  }

  // Checkpoints: the whole state (particles in their current order, neighbor lists, contact
  // history, clocks), so that a loaded engine continues bit-identically to the saved one.
  void save(std::ostream& out) const;
  // The same bytes appended to `out`, with no copy in between (a checkpoint of a large bed holds
  // hundreds of MB: each copy is the bed's size again at the peak).
  void save_to(std::string& out) const;
  // Throws UserError when the data is damaged or not an engine state of this version.
  static Engine load(std::istream& in);
  // The same from bytes in memory, read in place.
  static Engine load_from(std::string_view bytes);

 private:
  Engine() = default;
  void initialize();
  void rebuild();
  // Spread over ranks (decomposition.cpp): the first half of a rebuild (the grid over all
  // grains, the grains and their contact history to the ranks that own or hold them), the
  // owned range and the ghost exchange after the sort, and each step's ghost update.
  void migrate_grains();
  void find_owned_and_neighbors();
  // The checks and the empty decomposition of both ways to spread; false on one process.
  bool begin_spread(const parallel::Communicator& comm);
  // distribute() of an engine that has its lists: each rank keeps its slab's piece of them.
  void keep_own_slab();
  void update_ghosts();
  // The drift bounds as maxima over all ranks (with the acceleration's, or that alone).
  void reduce_drift_bounds(bool with_acceleration);
  void reduce_acceleration_bound();
  // One step up to the forces at its end; the closing half kick is done for the large particles
  // only. close_grains: first give the grains the previous step's closing half kick.
  void advance_to_forces(bool close_grains);
  // Whether no neighbor list can go stale in this step's drift (see list_validity.hpp).
  bool drift_fits_lists() const;
  double large_skin_of(std::uint32_t owner) const;

  // Adaptive activity (adaptive_activity.cpp), before the forces of each step: a classification
  // when it is due, else wakes around the grains that have left the quiet.
  void update_activity();
  bool classification_due() const;
  bool faster_than_quiet(std::uint32_t k) const;
  void classify_activity();
  void wake_around(const std::vector<std::uint32_t>& seeds);
  void hand_reached_ghosts_to_owners(std::vector<std::uint32_t>& layer);
  // The layout of the pair pass (all blocks, or one) from the frozen flags and the pair list.
  void lay_out_activity();
  void lay_out_block(std::uint32_t block);
  void transpose_pairs();
  template <class Visit>
  void for_each_neighbor(std::uint32_t k, Visit&& visit) const;
  void wake_every_frozen_grain();
  void freeze(std::uint32_t k);
  void wake(std::uint32_t k);
  std::optional<MaterialId> shared_grain_material() const;
  // energy()'s terms, each kind in the order one process adds it (diagnostics.cpp).
  struct EnergyTerms {
    std::vector<double> particles;  // translational, rotational, gravitational of each
    std::vector<double> pairs;
    std::vector<std::vector<double>> large, walls;  // by large particle, by wall
    EnergyReport sum() const;
  };
  EnergyTerms energy_terms(std::uint32_t begin, std::uint32_t end, bool large) const;
  // Runs body(thread, block) on each thread's force blocks, threads in parallel.
  template <class Body>
  void for_grain_blocks(Body&& body);
  void balance_threads();

  // Integration (integration.cpp): velocity Verlet, the grains block by block.
  void kick_and_drift(bool close_grains);
  // The kick and drift of the owned grains outside [skip_begin, skip_end), block by block in
  // threads; the squared maxima of their displacement since the last rebuild and of their speed.
  std::pair<double, double> drift_owned_grains(bool close_grains, std::uint32_t skip_begin,
                                               std::uint32_t skip_end);
  // Spread over ranks: the owned grains that no neighbor holds as ghosts, [begin, end) (empty
  // when every owned grain is some neighbor's ghost).
  std::pair<std::uint32_t, std::uint32_t> unsent_grains() const;
  // The kick and drift of grains [begin, end) (with the closing kick of the step before when
  // close_grains); raises the running maxima of displacement² and speed².
  void drift_grains(std::uint32_t begin, std::uint32_t end, bool close_grains,
                    double& farthest_squared, double& fastest_squared);
  void drift_large();
  void kick_grains();
  void kick_large();
  void kick_one(std::size_t k);
  void close_grain(std::uint32_t k);
  // The large particles' forces and torques back to their start: gravity alone.
  void reset_large_forces();

  // Forces. With drift.wanted, the grains are kicked and drifted inside the pair pass.
  struct DriftInPass {  // {} (no drift) by default
    bool wanted;
    bool close_grains;
    // The grains the pass drifts, [begin, end) (spread: the owned grains that no neighbor holds
    // as ghosts, the others drifted before it), and the squared maxima of displacement and
    // speed of those drifted before.
    std::uint32_t begin, end;
    double farthest_squared, fastest_squared;
  };
  void compute_forces(bool advance_springs = true, DriftInPass drift = {});
  // |F|²/m² of grain k from the forces now.
  double acceleration_squared(std::uint32_t k) const {
    return p_.force[k].squaredNorm() * (p_.inv_mass[k] * p_.inv_mass[k]);
  }
  // Largest |F|/m over the grains in [begin, end) that the next step kicks, squared.
  double largest_acceleration_squared(std::uint32_t begin, std::uint32_t end) const;

  // The grain pair pass with the grains' wall contacts (pair_pass.cpp); raises steepest, the
  // largest |F|²/m² among the grains whose force it leaves final.
  void grain_pair_pass(bool advance_springs, DriftInPass drift, double& steepest);
  // A contact's share of force and torque for one grain, held to be added later.
  struct HeldShare {
    std::uint32_t grain;
    Vec3 force, torque;
  };
  // The grains [begin, end) that a block's pairs add their shares to directly.
  struct ShareTargets {
    std::uint32_t begin, end;
  };
  template <class Model, RollingModel kRolling>
  void grain_pair_forces(const Model& model, bool advance_springs, DriftInPass drift,
                         double& steepest);
  void start_block_forces(std::uint32_t block);
  template <class Model, RollingModel kRolling>
  void block_pair_forces(const Model& model, std::uint32_t block, bool advance_springs,
                         ShareTargets direct, std::vector<HeldShare>& own);
  void add_shares(const std::vector<HeldShare>& shares);
  template <class Model, RollingModel kRolling>
  void finish_block(const Model& model, std::uint32_t block, bool advance_springs,
                    double& steepest);

  // Large particles' contacts (large_particle_forces.cpp): with grains, walls and each other.
  void large_particle_pass(bool advance_springs, double& steepest);
  template <class Model, RollingModel kRolling>
  void large_grain_forces(const Model& model, bool advance_springs, double& steepest);
  template <class Model, RollingModel kRolling>
  void large_extra_forces(const Model& model, bool advance_springs);
  void add_spread_contacts(const LargeList& list);
  // The large particles' indices, [grain_count(), particles().size()).
  std::vector<std::uint32_t> large_particle_indices() const;

  ParticleStore p_;
  std::vector<Wall> walls_;
  MaterialTable materials_;
  EngineSettings settings_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  bool initialized_ = false;

  std::uint32_t grain_count_ = 0;  // grains are [0, grain_count_), large particles after
  double smallest_radius_ = 0.0;
  double largest_grain_radius_ = 0.0;
  // The material of every grain when they all share one (the pair pass then reads one pair's
  // constants for all its contacts); grains keep their materials.
  std::optional<MaterialId> grain_material_;
  DriftBounds bounds_;
  bool drift_in_pair_pass_allowed_ = true;
  std::uint64_t drifts_in_pair_pass_ = 0;

  CellGrid grid_;
  GrainPairList pairs_;
  // Kept between neighbor-list builds (the previous list, the search's partners), so that a
  // build reuses memory instead of touching fresh pages.
  GrainPairList spare_pairs_;
  std::vector<std::vector<std::uint32_t>> search_buffers_;
  ForceBlocks blocks_;
  // Shares held where two threads' runs of blocks meet (see grain_pair_forces): per block, those
  // for the next block's grains; per thread, those of its first block for that block's grains.
  std::vector<std::vector<HeldShare>> carry_, held_;
  GrainActivity activity_;
  ActivityLayout layout_;
  std::uint64_t classified_at_ = 0;  // the step of the last classification
  bool classified_ = false;          // since the mode was set, the engine loaded or initialised
  std::uint64_t classifications_ = 0;
  std::uint64_t wake_rounds_ = 0;
  // Counted at each classification (only then grains freeze); spread, this rank's owned ones.
  std::size_t frozen_grains_ = 0;
  std::vector<LargeList> large_lists_;
  std::vector<ContactList> wall_lists_;
  // Contacts of large particles with walls and with each other, keyed by (id, id or −1 − wall).
  std::map<std::pair<std::int64_t, std::int64_t>, ContactHistory> large_extra_history_;
  NeighborStats stats_;
  Decomposition decomposition_;
};

// Every particle of the run at rank 0, in one process's order (grains, then the large
// particles): the engine's own in one process, a gathered copy when it is spread over ranks,
// nothing at the other ranks. Collective.
class AllParticles {
 public:
  explicit AllParticles(const Engine& engine) : engine_(engine) {
    if (engine.distributed()) gathered_ = engine.gather_particles();
  }
  // Whether this rank holds them (rank 0 or one process).
  bool here() const { return engine_.writes_files(); }
  const ParticleStore& operator*() const { return gathered_ ? *gathered_ : engine_.particles(); }
  const ParticleStore* operator->() const { return &**this; }

 private:
  const Engine& engine_;
  std::optional<ParticleStore> gathered_;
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
