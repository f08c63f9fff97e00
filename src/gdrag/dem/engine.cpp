#include "gdrag/dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include "gdrag/core/error.hpp"
#include "gdrag/dem/contact_models.hpp"
#include "gdrag/dem/threads.hpp"
#include "gdrag/dem/wall_contacts.hpp"

namespace gdrag::dem {

Engine::Engine(ParticleStore particles, std::vector<Wall> walls, MaterialTable materials,
               EngineSettings settings)
    : p_(std::move(particles)),
      walls_(std::move(walls)),
      materials_(std::move(materials)),
      settings_(settings) {
  if (!(settings_.dt > 0)) fail("the time step must be positive (got {})", settings_.dt);
  with_contact_model(settings_.contact, [](const auto&) {});  // the model checks its parameters
  const std::size_t n = p_.size();
  if (n >= kNotFound) fail("too many particles ({}): at most {}", n, kNotFound - 1);
  double smallest = std::numeric_limits<double>::infinity();
  for (double r : p_.radius) smallest = std::min(smallest, r);
  if (n == 0) smallest = 1.0;
  const double large_radius = settings_.large_ratio * smallest;
  // Grains first, large particles after; both keep their input order.
  smallest_radius_ = smallest;
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_partition(order.begin(), order.end(),
                        [&](std::uint32_t k) { return p_.radius[k] <= large_radius; });
  p_.permute(order);
  grain_count_ = 0;
  largest_grain_radius_ = 0;
  for (std::size_t k = 0; k < n && p_.radius[k] <= large_radius; ++k) {
    ++grain_count_;
    largest_grain_radius_ = std::max(largest_grain_radius_, p_.radius[k]);
  }
  if (settings_.skin <= 0) settings_.skin = 0.2 * smallest;
  for (std::uint32_t k = grain_count_; k < n; ++k) {
    LargeList list;
    list.owner = k;
    large_lists_.push_back(list);
  }
  grain_material_ = shared_grain_material();
  wall_lists_.resize(walls_.size());
  pairs_.row_start.assign(grain_count_ + 1, 0);
  activity_.reset(grain_count_);
  set_activity(settings_.activity);  // checks the thresholds
}

std::optional<MaterialId> Engine::shared_grain_material() const {
  if (grain_count_ == 0) return std::nullopt;
  for (std::uint32_t k = 1; k < grain_count_; ++k)
    if (p_.material[k] != p_.material[0]) return std::nullopt;
  return p_.material[0];
}

std::vector<std::uint32_t> Engine::large_particle_indices() const {
  std::vector<std::uint32_t> large(p_.size() - grain_count_);
  std::iota(large.begin(), large.end(), grain_count_);
  return large;
}

std::size_t Engine::index_of(std::int64_t id) const {
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.id[k] == id) return k;
  fail("no particle with id {}", id);
}

void Engine::set_gravity(const Vec3& gravity) {
  settings_.gravity = gravity;
  // A resting grain's force holds the old gravity: it must take the next step. A frozen one
  // starts from rest under the new gravity, and the grains are classified again.
  wake_every_frozen_grain();
  activity_.wake_all();
  classified_ = false;
}

void Engine::set_time_step(double dt) {
  if (!(dt > 0)) fail("the time step must be positive (got {})", dt);
  settings_.dt = dt;
}

void Engine::set_skin(double skin) {
  if (!(skin > 0)) fail("the skin must be positive (got {} m)", skin);
  settings_.skin = skin;
  rebuild();
}

void Engine::zero_velocities() {
  for (std::size_t k = 0; k < p_.size(); ++k) {
    p_.velocity[k].setZero();
    p_.angular_velocity[k].setZero();
  }
  initialized_ = false;
}

void Engine::set_velocity(std::size_t index, const Vec3& velocity, const Vec3& angular_velocity) {
  p_.velocity[index] = velocity;
  p_.angular_velocity[index] = angular_velocity;
  initialized_ = false;
}

std::size_t Engine::add_particle(const Vec3& x, const Vec3& v, const Vec3& omega, double radius,
                                 double mass, MaterialId material, std::int64_t id) {
  for (std::int64_t existing : p_.id)
    if (existing == id) fail("a particle with id {} exists already", id);
  if (radius <= settings_.large_ratio * smallest_radius_)
    fail("an added particle must be large (radius > {} m): grains join only at construction",
         settings_.large_ratio * smallest_radius_);
  p_.add_with_mass(x, v, omega, radius, mass, material, id);
  LargeList list;
  list.owner = static_cast<std::uint32_t>(p_.size() - 1);
  large_lists_.push_back(list);
  initialized_ = false;
  return p_.size() - 1;
}

// Forces of the current state. As in LAMMPS' setup, the contact springs are not advanced: no
// time passes here.
void Engine::initialize() {
  bounds_.speed = DriftBounds::kUnknown;  // velocities may have been set
  activity_.wake_all();  // frozen grains too: they rest, and the forces are evaluated anew
  frozen_grains_ = 0;
  classified_ = false;
  activity_.forget_touches();
  rebuild();
  reset_large_forces();  // the grains' forces are set back by the pair pass (all are awake)
  compute_forces(false);
  activity_.forget_touches();
  initialized_ = true;
}

void Engine::advance_to_forces(bool close_grains) {
  if (!initialized_) {
    initialize();
    close_grains = false;  // the forces are new; the grains' velocities are whole
  }
  // The large particles move first: they do not depend on the grains' drift, and the bound
  // for the grains' lists needs their new positions.
  drift_large();
  // When no list can go stale in this step's drift, the grains drift inside the pair pass, each
  // block just before its pairs are needed. Spread over ranks, the owned grains that neighbors
  // hold as ghosts drift before the pass, and their ghosts are updated between. Adaptive
  // activity is decided at the same point of the step either way: before the drift when the
  // lists fit it, after the drift (and a rebuild) when they may not. So the bits are the same
  // whichever way, and every rank decides alike (the bounds are maxima over the ranks).
  const bool fits = drift_fits_lists();
  const bool drift_in_pass = fits && drift_in_pair_pass_allowed_;
  time_ += settings_.dt;
  ++steps_;
  if (fits) update_activity();
  DriftInPass drift{drift_in_pass, close_grains, 0, grain_count_, 0.0, 0.0};
  if (drift_in_pass) {
    ++drifts_in_pair_pass_;
    if (distributed()) {
      std::tie(drift.begin, drift.end) = unsent_grains();
      std::tie(drift.farthest_squared, drift.fastest_squared) =
          drift_owned_grains(close_grains, drift.begin, drift.end);
    }
  } else {
    kick_and_drift(close_grains);
    if (distributed()) reduce_drift_bounds(false);  // they decide the rebuild
  }
  if (!drift_in_pass && 2 * bounds_.grain_drift > settings_.skin) {
    rebuild();
  } else {
    if (distributed()) update_ghosts();
    for (LargeList& list : large_lists_)
      if (list.stale(p_, large_skin_of(list.owner), bounds_.grain_drift)) {
        ++stats_.large_refreshes;
        list.refresh(grid_, p_, largest_grain_radius_, large_skin_of(list.owner),
                     bounds_.grain_drift, {}, owned_begin(), owned_end());
      }
    // Moving grains wake resting ones between rebuilds: share the work anew now and then.
    constexpr std::uint64_t kBalanceInterval = 16;
    if (steps_ - blocks_.balanced_at_step() >= kBalanceInterval ||
        blocks_.threads() != threads_for(grain_count_))
      balance_threads();
  }
  if (!fits) update_activity();
  compute_forces(true, drift);
  kick_large();
}

// The force passes in order: grain pairs with their walls, then large particles. Each adds to
// forces and torques that start from gravity alone (the pair pass sets the moving grains back
// to it, the drift the large particles), and raises steepest, the largest |F|²/m² among the
// grains whose force it leaves final: the bound on the next step's drift.
void Engine::compute_forces(bool advance_springs, DriftInPass drift) {
  double steepest = 0.0;
  grain_pair_pass(advance_springs, drift, steepest);
  large_particle_pass(advance_springs, steepest);
  bounds_.acceleration = std::sqrt(steepest);
  // Over the owned grains of all ranks, so that every rank decides alike whether the next drift
  // fits the lists (with the drift's bounds when the pass drifted).
  if (distributed()) {
    if (drift.wanted)
      reduce_drift_bounds(true);
    else
      reduce_acceleration_bound();
  }
}

// When this step's drift cannot call for a rebuild or a large particle's refresh, the lists
// need not wait for the drift.
bool Engine::drift_fits_lists() const {
  const double drift = bounds_.after_step(settings_.dt);
  if (!(2 * drift <= settings_.skin)) return false;  // also when a bound is unknown
  for (const LargeList& list : large_lists_) {
    const double moved = (p_.position[list.owner] - list.built_at).norm();
    if (!(moved + drift + list.grain_drift_at_build < large_skin_of(list.owner) * (1 - 1e-9)))
      return false;
  }
  return true;
}

double Engine::large_skin_of(std::uint32_t owner) const {
  return settings_.large_skin > 0 ? settings_.large_skin : 0.25 * p_.radius[owner];
}

void Engine::balance_threads() {
  blocks_.balance(steps_, threads_for(grain_count_), pairs_, activity_);
}

void Engine::rebuild() {
  ++stats_.rebuilds;
  if (distributed()) migrate_grains();  // the grid shaped over all ranks' grains
  std::vector<std::uint32_t> order =
      distributed() ? grid_.bin_shaped(p_.position, grain_count_)
                    : grid_.bin(p_.position, grain_count_, largest_grain_radius_, settings_.skin);
  if (settings_.sort_particles) {
    p_.permute(order);
    activity_.permute(order);
    std::vector<std::uint32_t> identity(grain_count_);
    std::iota(identity.begin(), identity.end(), 0u);
    grid_.set_order(std::move(identity));
  } else {
    grid_.set_order({order.begin(), order.begin() + grain_count_});
    std::iota(order.begin(), order.end(), 0u);
  }
  // `order` is now old_of_new: the index each particle had before this rebuild.
  bounds_.start(p_.position, grain_count_);
  if (distributed()) find_owned_and_neighbors();  // which grains are this rank's now
  // The last list becomes the old one; the one before lends its buffers to the new list.
  std::swap(pairs_, spare_pairs_);
  build_grain_pairs(pairs_, grid_, p_.position, p_.radius, grain_count_, settings_.skin,
                    settings_.sort_particles, settings_.rolling == RollingModel::epsd,
                    search_buffers_);
  with_contact_model(settings_.contact, [&](const auto& model) {
    carry_pair_history<std::decay_t<decltype(model)>>(pairs_, spare_pairs_, order, grain_count_);
  });
  build_wall_lists(wall_lists_, walls_, p_, grain_count_, settings_.skin, order);
  for (LargeList& list : large_lists_) {
    ++stats_.large_refreshes;
    list.refresh(grid_, p_, largest_grain_radius_, large_skin_of(list.owner), bounds_.grain_drift,
                 order, owned_begin(), owned_end());
  }
  stats_.pairs = pairs_.size();
  blocks_.split(pairs_, grain_count_);
  lay_out_activity();
  balance_threads();
}

}  // namespace gdrag::dem
