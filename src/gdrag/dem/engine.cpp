#include "gdrag/dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <omp.h>

#include "gdrag/core/error.hpp"

namespace gdrag::dem {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// Below this many items a loop runs on one thread: a parallel region costs more than it saves.
constexpr std::int64_t kParallelMinimum = 2048;

// Threads for a loop over `items` grains: all of them, or one below kParallelMinimum.
int threads_for(std::int64_t items) {
  return items > kParallelMinimum ? std::max(1, omp_get_max_threads()) : 1;
}

// Runs body(b) for b in [0, blocks), one block per thread (a team smaller than asked for takes
// the remaining blocks in turn), so that a block's memory stays with one core.
template <class Body>
void for_each_block(int blocks, Body&& body) {
  if (blocks <= 1) {
    if (blocks == 1) body(0);
    return;
  }
#pragma omp parallel num_threads(blocks)
  for (int b = omp_get_thread_num(); b < blocks; b += omp_get_num_threads()) body(b);
}

// Index of `partner` in the sorted range [first, last) of `partners`, or kNone.
std::uint32_t find_sorted(const std::vector<std::uint32_t>& partners, std::uint32_t first,
                          std::uint32_t last, std::uint32_t partner) {
  const auto begin = partners.begin() + first;
  const auto end = partners.begin() + last;
  const auto it = std::lower_bound(begin, end, partner);
  if (it == end || *it != partner) return kNone;
  return static_cast<std::uint32_t>(it - partners.begin());
}

// The pair pass takes a block's pairs kChunk at a time (see block_pair_forces).
constexpr std::uint32_t kChunk = 64;
// Contacts per vector of the law's loop (AVX-512: eight doubles); kChunk is a multiple.
constexpr std::uint32_t kLanes = 8;
static_assert(kChunk % kLanes == 0);

// A 3-vector per contact of a chunk, one array per component, for the chunk's vector loops.
struct ChunkVectors {
  double x[kChunk], y[kChunk], z[kChunk];
};
template <class V>  // Vec3 or PlainVec3
[[gnu::always_inline]] inline void put(ChunkVectors& to, std::uint32_t n, const V& v) {
  to.x[n] = v.x();
  to.y[n] = v.y();
  to.z[n] = v.z();
}
[[gnu::always_inline]] inline PlainVec3 get(const ChunkVectors& from, std::uint32_t n) {
  return {from.x[n], from.y[n], from.z[n]};
}
[[gnu::always_inline]] inline Vec3 get_vec3(const ChunkVectors& from, std::uint32_t n) {
  return {from.x[n], from.y[n], from.z[n]};
}

// What the contact law reads of a chunk's contacts beyond the sieve's geometry.
struct ChunkInputs {
  ChunkVectors separation, relative_velocity, spin_i, spin_j, shear, rolling;
  double inverse_mass_sum[kChunk];
  // The pair's constants, per contact (filled once for the whole chunk when all grains share
  // one material).
  double e_star[kChunk], g_star[kChunk], friction[kChunk], rolling_friction[kChunk];
  double damping_factor[kChunk], tangential_ratio[kChunk], coulomb_damping_weight[kChunk];

  [[gnu::always_inline]] void put_constants(std::uint32_t n, const PairConstants& p) {
    e_star[n] = p.e_star;
    g_star[n] = p.g_star;
    friction[n] = p.friction;
    rolling_friction[n] = p.rolling_friction;
    damping_factor[n] = p.damping_factor;
    tangential_ratio[n] = p.tangential_ratio;
    coulomb_damping_weight[n] = p.coulomb_damping_weight;
  }
  // The constants hertz_mindlin reads (the others are left at their defaults).
  [[gnu::always_inline]] PairConstants constants(std::uint32_t n) const {
    PairConstants p;
    p.e_star = e_star[n];
    p.g_star = g_star[n];
    p.friction = friction[n];
    p.rolling_friction = rolling_friction[n];
    p.damping_factor = damping_factor[n];
    p.tangential_ratio = tangential_ratio[n];
    p.coulomb_damping_weight = coulomb_damping_weight[n];
    return p;
  }
};

// What the law gives for each contact of a chunk.
struct ChunkOutputs {
  ChunkVectors force, torque_i, torque_j, shear, rolling;
};

}  // namespace

Engine::Engine(ParticleStore particles, std::vector<Wall> walls, MaterialTable materials,
               EngineSettings settings)
    : p_(std::move(particles)),
      walls_(std::move(walls)),
      materials_(std::move(materials)),
      settings_(settings) {
  if (!(settings_.dt > 0)) fail("the time step must be positive (got {})", settings_.dt);
  const std::size_t n = p_.size();
  if (n >= kNone) fail("too many particles ({}): at most {}", n, kNone - 1);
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
  small_count_ = 0;
  max_small_radius_ = 0;
  for (std::size_t k = 0; k < n && p_.radius[k] <= large_radius; ++k) {
    ++small_count_;
    max_small_radius_ = std::max(max_small_radius_, p_.radius[k]);
  }
  if (settings_.skin <= 0) settings_.skin = 0.2 * smallest;
  for (std::uint32_t k = small_count_; k < n; ++k) {
    LargeList list;
    list.owner = k;
    large_lists_.push_back(list);
  }
  grain_material_ = shared_grain_material();
  wall_lists_.resize(walls_.size());
  pairs_.row_start.assign(small_count_ + 1, 0);
  awake_.assign(small_count_, 1);
  touched_.assign(small_count_, 0);
}

std::optional<MaterialId> Engine::shared_grain_material() const {
  if (small_count_ == 0) return std::nullopt;
  for (std::uint32_t k = 1; k < small_count_; ++k)
    if (p_.material[k] != p_.material[0]) return std::nullopt;
  return p_.material[0];
}

std::size_t Engine::index_of(std::int64_t id) const {
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.id[k] == id) return k;
  fail("no particle with id {}", id);
}

void Engine::set_gravity(const Vec3& gravity) {
  settings_.gravity = gravity;
  // A resting grain's force holds the old gravity: it must take the next step.
  std::fill(awake_.begin(), awake_.end(), 1);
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
  speed_bound_ = kUnknown;  // velocities may have been set
  std::fill(awake_.begin(), awake_.end(), 1);
  std::fill(touched_.begin(), touched_.end(), 0);
  rebuild();
  reset_large_forces();  // the grains' forces are set back by the pair pass (all are awake)
  compute_forces(false);
  std::fill(touched_.begin(), touched_.end(), 0);
  initialized_ = true;
}

void Engine::reset_large_forces() {
  for (std::size_t k = small_count_; k < p_.size(); ++k) {
    p_.force[k] = p_.mass[k] * settings_.gravity;
    p_.torque[k].setZero();
  }
}

void Engine::advance_to_forces(bool close_grains) {
  if (!initialized_) {
    initialize();
    close_grains = false;  // the forces are new; the grains' velocities are whole
  }
  // The large particles move first: they do not depend on the grains' drift, and the bound
  // for the grains' lists needs their new positions.
  drift_large();
  const bool drift_in_pass = drift_in_pair_pass_allowed_ && drift_fits_lists();
  if (drift_in_pass)
    ++drifts_in_pair_pass_;
  else
    kick_and_drift(close_grains);
  time_ += settings_.dt;
  ++steps_;
  if (!drift_in_pass && 2 * grain_drift_ > settings_.skin) {
    rebuild();
  } else {
    const std::vector<std::uint32_t> none;
    for (LargeList& list : large_lists_)
      if (large_list_stale(list)) refresh_large_list(list, none);
    // Moving grains wake resting ones between rebuilds: share the work anew now and then.
    constexpr std::uint64_t kBalanceInterval = 16;
    if (steps_ - balanced_at_step_ >= kBalanceInterval ||
        thread_blocks_.size() != static_cast<std::size_t>(threads_for(small_count_)) + 1)
      balance_threads();
  }
  compute_forces(true, {drift_in_pass, close_grains});
  kick_large();
}

// Every grain has moved at most drift_bound_ since the last rebuild; this step moves it by at
// most dt |v(n+½)| ≤ dt (|v(n−½)| + dt |a(n)|). When that cannot call for a rebuild or a large
// particle's refresh, the lists need not wait for the drift. (The margin covers rounding.)
bool Engine::drift_fits_lists() const {
  const double dt = settings_.dt;
  const double drift = (drift_bound_ + dt * (speed_bound_ + dt * acceleration_bound_)) * (1 + 1e-9);
  if (!(2 * drift <= settings_.skin)) return false;  // also when a bound is unknown
  for (const LargeList& list : large_lists_) {
    const double moved = (p_.position[list.owner] - list.built_at).norm();
    if (!(moved + drift + list.grain_drift_at_build < large_skin_of(list.owner) * (1 - 1e-9)))
      return false;
  }
  return true;
}

// Velocity Verlet's closing half kick of one particle: v(n+1) = v(n+½) + dt/2 a(n+1).
inline void Engine::kick_one(std::size_t k) {
  const double half = 0.5 * settings_.dt;
  p_.velocity[k] += (half * p_.inv_mass[k]) * p_.force[k];
  p_.angular_velocity[k] += (half * p_.inv_inertia[k]) * p_.torque[k];
}

// A grain's closing kick, unless it rests untouched. After it: at rest and free of contacts,
// the grain's next step changes nothing, so it is skipped until something touches it.
inline void Engine::close_grain(std::uint32_t k) {
  if (!awake_[k] && !touched_[k]) return;
  kick_one(k);
  awake_[k] = !settings_.skip_resting || touched_[k] || p_.velocity[k] != Vec3::Zero() ||
              p_.angular_velocity[k] != Vec3::Zero();
  touched_[k] = 0;
}

// The opening half of velocity Verlet: v(n+½) = v(n) + dt/2 a(n), x(n+1) = x(n) + dt v(n+½),
// after the grains' closing kick of the step before when it is still due (the same arithmetic
// as two passes, in one). Keeps track of how far grains have moved since the last rebuild and
// of how fast they go.
void Engine::kick_and_drift(bool close_grains) {
  const int threads = threads_for(small_count_);
  std::vector<double> farthest(threads, 0.0), fastest(threads, 0.0);  // squared, per thread
  for_grain_blocks([&](int thread, std::uint32_t begin, std::uint32_t end) {
    drift_grains(begin, end, close_grains, farthest[thread], fastest[thread]);
  });
  finish_drift(farthest, fastest);
}

void Engine::finish_drift(const std::vector<double>& farthest, const std::vector<double>& fastest) {
  grain_drift_ = std::sqrt(*std::max_element(farthest.begin(), farthest.end()));
  drift_bound_ = std::max(drift_bound_, grain_drift_);
  speed_bound_ = std::sqrt(*std::max_element(fastest.begin(), fastest.end()));
}

void Engine::drift_grains(std::uint32_t begin, std::uint32_t end, bool close_grains,
                          double& farthest_squared, double& fastest_squared) {
  const double dt = settings_.dt;
  // Locals: a store through a reference would alias the arrays.
  double far = farthest_squared, fast = fastest_squared;
  for (std::uint32_t k = begin; k < end; ++k) {
    if (close_grains) close_grain(k);
    if (!awake_[k]) continue;  // at rest, no force: nothing changes (its force is gravity, 0)
    kick_one(k);
    p_.position[k] += dt * p_.velocity[k];
    far = std::max(far, (p_.position[k] - position_at_build_[k]).squaredNorm());
    fast = std::max(fast, p_.velocity[k].squaredNorm());
  }
  farthest_squared = far;
  fastest_squared = fast;
}

// Large particles; their orientation follows q(n+1) = exp(½ ω dt) q(n), ω in the lab frame.
void Engine::drift_large() {
  const double dt = settings_.dt;
  for (std::size_t k = small_count_; k < p_.size(); ++k) {
    kick_one(k);
    p_.position[k] += dt * p_.velocity[k];
    const Vec3& w = p_.angular_velocity[k];
    const double angle = w.norm() * dt;
    if (angle > 0) {
      p_.orientation[k] = (Quat(Eigen::AngleAxisd(angle, w.normalized())) * p_.orientation[k]);
      p_.orientation[k].normalize();
    }
  }
  reset_large_forces();  // ready for the contacts to add to
}

void Engine::kick_grains() {
  for_grain_blocks([&](int, std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t k = begin; k < end; ++k) close_grain(k);
  });
}

void Engine::kick_large() {
  for (std::size_t k = small_count_; k < p_.size(); ++k) kick_one(k);
}

void Engine::split_force_blocks() {
  // About this many grains per block: enough blocks to share among threads and to follow where
  // the work is, few enough that a block's pairs rarely force a longer next block.
  constexpr std::uint32_t kGrainsPerBlock = 1024;
  constexpr std::uint32_t kMostBlocks = 256;
  const std::uint32_t small = small_count_;
  const std::vector<std::uint32_t>& row_start = pairs_.row_start;
  block_start_.assign(1, 0);
  const std::uint32_t wanted = std::clamp<std::uint32_t>(small / kGrainsPerBlock, 1, kMostBlocks);
  auto work_before = [&](std::uint32_t i) {
    return static_cast<std::uint64_t>(row_start[i]) + 4 * static_cast<std::uint64_t>(i);
  };
  const std::uint64_t total = work_before(small);
  std::uint32_t begin = 0;
  std::uint32_t reach = 0;  // one past the last partner of the rows so far
  for (std::uint32_t b = 1; begin < small; ++b) {
    // The end that gives equal work, or later: the block before must not reach past this one.
    std::uint32_t lo = begin + 1, hi = small;
    const std::uint64_t target = total * std::min(b, wanted) / wanted;
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      if (work_before(mid) < target)
        lo = mid + 1;
      else
        hi = mid;
    }
    const std::uint32_t end = std::max(lo, reach);
    for (std::uint32_t i = begin; i < end; ++i)
      if (row_start[i + 1] > row_start[i])
        reach = std::max(reach, pairs_.partner[row_start[i + 1] - 1] + 1);
    block_start_.push_back(end);
    begin = end;
  }
}

void Engine::balance_threads() {
  balanced_at_step_ = steps_;
  const std::uint32_t small = small_count_;
  const int threads = threads_for(small);
  const std::uint32_t blocks = static_cast<std::uint32_t>(block_start_.size() - 1);
  // Each block's cost: the time its loops took since the last balance when there is one (it
  // knows contacts, resting grains and caches), else a model: a moving grain costs its update and
  // its pairs, a resting one a glance at its partners.
  std::vector<double> cost_before(blocks + 1, 0.0);
  const bool measured = block_seconds_.size() == blocks &&
                        std::accumulate(block_seconds_.begin(), block_seconds_.end(), 0.0) > 0;
  for (std::uint32_t b = 0; b < blocks; ++b) {
    double cost = 0;
    if (measured) {
      cost = block_seconds_[b];
    } else {
      for (std::uint32_t i = block_start_[b]; i < block_start_[b + 1]; ++i) {
        const double pairs = pairs_.row_start[i + 1] - pairs_.row_start[i];
        cost += awake_[i] ? 16 + 4 * pairs : 1 + pairs / 4;
      }
    }
    cost_before[b + 1] = cost_before[b] + cost;
  }
  block_seconds_.assign(blocks, 0.0);
  // Runs of blocks with equal shares of the total: each run ends at the block boundary nearest
  // its share (the first boundary past it would leave the later threads up to a block short).
  thread_blocks_.assign(threads + 1, blocks);
  thread_blocks_[0] = 0;
  for (int t = 1; t < threads; ++t) {
    const double target = cost_before[blocks] * t / threads;
    std::uint32_t end = static_cast<std::uint32_t>(
        std::lower_bound(cost_before.begin() + thread_blocks_[t - 1], cost_before.end(), target) -
        cost_before.begin());
    end = std::min(end, blocks);
    if (end > thread_blocks_[t - 1] && target - cost_before[end - 1] < cost_before[end] - target)
      --end;
    thread_blocks_[t] = end;
  }
}

// Spreads the old blocks' measured times over the new blocks, by the grain indices they share
// (a rebuild moves grains little in the order), so that the first balance after it is measured.
void Engine::carry_block_times(const std::vector<std::uint32_t>& old_start,
                               const std::vector<double>& old_seconds) {
  const std::uint32_t blocks = static_cast<std::uint32_t>(block_start_.size() - 1);
  block_seconds_.assign(blocks, 0.0);
  if (old_seconds.size() + 1 != old_start.size()) return;
  std::uint32_t o = 0;
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const std::uint32_t begin = block_start_[b], end = block_start_[b + 1];
    while (o < old_seconds.size() && old_start[o + 1] <= begin) ++o;
    for (std::uint32_t q = o; q < old_seconds.size() && old_start[q] < end; ++q) {
      const std::uint32_t shared = std::min(end, old_start[q + 1]) - std::max(begin, old_start[q]);
      const std::uint32_t size = old_start[q + 1] - old_start[q];
      if (size > 0) block_seconds_[b] += old_seconds[q] * shared / size;
    }
  }
}

template <class Body>
void Engine::for_grain_blocks(Body&& body) {
  const int threads = threads_for(small_count_);
  if (thread_blocks_.size() != static_cast<std::size_t>(threads) + 1) balance_threads();
  for_each_block(threads, [&](int t) {
    for (std::uint32_t b = thread_blocks_[t]; b < thread_blocks_[t + 1]; ++b) {
      const double start = omp_get_wtime();
      body(t, block_start_[b], block_start_[b + 1]);
      block_seconds_[b] += omp_get_wtime() - start;
    }
  });
}

// ---------------------------------------------------------------------------------------------
// Neighbor search

std::array<std::int64_t, 3> Engine::cell_of_point(const Vec3& x) const {
  const double inv = 1.0 / cell_size_;
  const std::int64_t cells[3] = {nx_, ny_, nz_};
  std::array<std::int64_t, 3> c;
  for (int a = 0; a < 3; ++a) {
    const int axis = grid_axes_[a];
    c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>((x[axis] - grid_origin_[axis]) * inv),
                                    0, cells[a] - 1);
  }
  return c;
}

std::vector<std::uint32_t> Engine::bin_grains() {
  const std::uint32_t small = small_count_;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::uint32_t k = 0; k < small; ++k) {
    lo = lo.cwiseMin(p_.position[k]);
    hi = hi.cwiseMax(p_.position[k]);
  }
  if (small == 0) lo = hi = Vec3::Zero();
  // A cell holds any grain pair within reach: the largest grain diameter plus the skin. In a
  // dilute state the box can be huge; the cells then grow so that there are at most ~2 per grain.
  cell_size_ = 2 * max_small_radius_ + settings_.skin;
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-12));
  const double max_cells = 2.0 * small + 64.0;
  const double cells = (extent / cell_size_).array().floor().matrix().cwiseMax(Vec3::Zero()).prod();
  if (cells > max_cells) cell_size_ *= std::cbrt(cells / max_cells) * 1.01;
  grid_origin_ = lo;
  std::int64_t count[3];
  for (int a = 0; a < 3; ++a) count[a] = static_cast<std::int64_t>(extent[a] / cell_size_) + 1;
  // The axis with most cells varies slowest. A pair then reaches at most one layer of the other
  // two axes ahead in the order, and a layer's grains are what the pair loop must keep in cache
  // (in the paper's cylinder, 0.31 m wide and 0.2 m deep, the layer is two thirds of a
  // horizontal one). Ties keep z slowest.
  int slowest = 2;
  for (int a : {1, 0})
    if (count[a] > count[slowest]) slowest = a;
  grid_axes_ = slowest == 2   ? std::array{0, 1, 2}
               : slowest == 1 ? std::array{0, 2, 1}
                              : std::array{1, 2, 0};
  nx_ = count[grid_axes_[0]];
  ny_ = count[grid_axes_[1]];
  nz_ = count[grid_axes_[2]];
  const std::int64_t cell_count = nx_ * ny_ * nz_;

  std::vector<std::uint32_t> cell_of(small);
  for (std::uint32_t k = 0; k < small; ++k) {
    const auto [ix, iy, iz] = cell_of_point(p_.position[k]);
    cell_of[k] = static_cast<std::uint32_t>(ix + nx_ * (iy + ny_ * iz));
  }
  // Counting sort by cell: stable, so the order is reproducible.
  cell_start_.assign(cell_count + 1, 0);
  for (std::uint32_t k = 0; k < small; ++k) ++cell_start_[cell_of[k] + 1];
  for (std::int64_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<std::uint32_t> order(p_.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t k = 0; k < small; ++k) order[fill[cell_of[k]]++] = k;
  for (std::uint32_t k = small; k < p_.size(); ++k) order[k] = k;
  return order;
}

void Engine::rebuild() {
  ++stats_.rebuilds;
  std::vector<std::uint32_t> order = bin_grains();
  if (settings_.sort_particles) {
    p_.permute(order);
    std::vector<Flag> awake(small_count_);
    for (std::uint32_t k = 0; k < small_count_; ++k) awake[k] = awake_[order[k]];
    awake_ = std::move(awake);
    grid_order_.resize(small_count_);
    std::iota(grid_order_.begin(), grid_order_.end(), 0u);
  } else {
    grid_order_.assign(order.begin(), order.begin() + small_count_);
    std::iota(order.begin(), order.end(), 0u);
  }
  // `order` is now old_of_new: the index each particle had before this rebuild.
  position_at_build_.assign(p_.position.begin(), p_.position.begin() + small_count_);
  grain_drift_ = 0.0;
  drift_bound_ = 0.0;
  // The last list becomes the old one; the one before lends its buffers to the new list.
  std::swap(pairs_, spare_pairs_);
  build_grain_pairs(order, spare_pairs_);
  build_wall_lists(order);
  for (LargeList& list : large_lists_) refresh_large_list(list, order);
  stats_.pairs = pairs_.partner.size();
  const std::vector<std::uint32_t> old_blocks = block_start_;
  const std::vector<double> old_seconds = block_seconds_;
  split_force_blocks();
  carry_block_times(old_blocks, old_seconds);
  balance_threads();
}

void Engine::build_grain_pairs(const std::vector<std::uint32_t>& old_of_new, const PairList& old) {
  const std::uint32_t small = small_count_;
  const double skin = settings_.skin;
  // Appends to found[0, count) the partners of grain i: the grains j > i within reach, in
  // increasing j. Sorted by cell, those are the later grains of i's own cell and the grains of
  // the 13 cells that follow it in the grid's order (a half stencil); unsorted, all 27 cells
  // around it are searched.
  const bool sorted = settings_.sort_particles;
  const Vec3* position = p_.position.data();
  const double* radius = p_.radius.data();
  auto append_partners = [&](std::uint32_t i, std::vector<std::uint32_t>& found,
                             std::size_t& count) {
    const auto [cx, cy, cz] = cell_of_point(position[i]);
    const Vec3 xi = position[i];
    const double ri_and_skin = radius[i] + skin;
    auto within_reach = [&](std::uint32_t j) {
      const double reach = ri_and_skin + radius[j];
      return (xi - position[j]).squaredNorm() < reach * reach;
    };
    const std::int64_t own = cx + nx_ * (cy + ny_ * cz);
    // (The check of i's own cell only guards the half stencil's assumption.)
    if (sorted && cell_start_[own] <= i && i < cell_start_[own + 1]) {
      // Cells x − 1 … x + 1 of a grid row are neighbors in the order: each row of the stencil
      // is one run of grains, scanned without a branch (about one candidate in four is kept,
      // which a branch would mispredict).
      auto scan = [&](std::uint32_t from, std::uint32_t to) {
        if (count + (to - from) > found.size())
          found.resize(std::max<std::size_t>(count + (to - from), 2 * found.size()));
        std::uint32_t* out = found.data();
        for (std::uint32_t j = from; j < to; ++j) {
          out[count] = j;
          count += within_reach(j);
        }
      };
      auto run_start = [&](std::int64_t y, std::int64_t z, std::int64_t x) {
        return cell_start_[x + nx_ * (y + ny_ * z)];
      };
      const std::int64_t x_lo = std::max<std::int64_t>(cx - 1, 0);
      const std::int64_t x_end = std::min(cx + 2, nx_);  // one past the run's last cell
      scan(i + 1, run_start(cy, cz, x_end));
      if (cy + 1 < ny_) scan(run_start(cy + 1, cz, x_lo), run_start(cy + 1, cz, x_end));
      if (cz + 1 < nz_)
        for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1);
             ++y)
          scan(run_start(y, cz + 1, x_lo), run_start(y, cz + 1, x_end));
      return;
    }
    auto keep = [&](std::uint32_t j) {
      if (count == found.size()) found.resize(std::max<std::size_t>(64, 2 * count));
      found[count++] = j;
    };
    const std::size_t first = count;
    for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz_ - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, nx_ - 1);
             ++x) {
          const std::int64_t c = x + nx_ * (y + ny_ * z);
          for (std::uint32_t m = cell_start_[c]; m < cell_start_[c + 1]; ++m)
            if (grid_order_[m] > i && within_reach(grid_order_[m])) keep(grid_order_[m]);
        }
    std::sort(found.begin() + static_cast<std::ptrdiff_t>(first),
              found.begin() + static_cast<std::ptrdiff_t>(count));
  };
  // One search: each block of rows collects its partners in its own buffer (rows sorted), and
  // the blocks are then laid end to end. The list is the same for any number of blocks.
  const int blocks = threads_for(small);
  search_buffers_.resize(blocks);
  pairs_.row_start.resize(small + 1);
  pairs_.row_start[0] = 0;
  auto block_begin = [&](int b) {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(small) * b / blocks);
  };
  for_each_block(blocks, [&](int b) {
    std::vector<std::uint32_t>& found = search_buffers_[b];
    std::size_t count = 0;
    for (std::uint32_t i = block_begin(b); i < block_begin(b + 1); ++i) {
      const std::size_t first = count;
      append_partners(i, found, count);
      pairs_.row_start[i + 1] = static_cast<std::uint32_t>(count - first);
    }
    found.resize(count);
  });
  for (std::uint32_t i = 0; i < small; ++i) pairs_.row_start[i + 1] += pairs_.row_start[i];
  const std::size_t total = pairs_.row_start[small];
  // Sized without clearing: every element is written below.
  pairs_.partner.resize(total);
  const bool epsd = settings_.rolling == RollingModel::epsd;
  pairs_.shear.resize(total);
  pairs_.rolling.resize(epsd ? total : 0);
  pairs_.force.resize(total);
  pairs_.overlap.resize(total);
  pairs_.owner.resize(total);
  for_each_block(blocks, [&](int b) {
    const std::uint32_t begin = block_begin(b), end = block_begin(b + 1);
    std::copy(search_buffers_[b].begin(), search_buffers_[b].end(),
              pairs_.partner.begin() + pairs_.row_start[begin]);
    pairs_.set_owners(begin, end);
    const std::ptrdiff_t from = pairs_.row_start[begin], to = pairs_.row_start[end];
    std::fill(pairs_.shear.begin() + from, pairs_.shear.begin() + to, Vec3::Zero());
    if (epsd) std::fill(pairs_.rolling.begin() + from, pairs_.rolling.begin() + to, Vec3::Zero());
    std::fill(pairs_.force.begin() + from, pairs_.force.begin() + to, Vec3::Zero());
    std::fill(pairs_.overlap.begin() + from, pairs_.overlap.begin() + to, 0.0);
  });
  if (old.partner.empty()) return;
  // The old contacts carry their history over (every other pair starts from zero): each is
  // within reach, so the new list holds it, under the lower of its grains' new indices.
  std::vector<std::uint32_t> new_of_old(small);
  for (std::uint32_t n = 0; n < small; ++n) new_of_old[old_of_new[n]] = n;
  const std::size_t old_total = old.partner.size();
  for_each_block(blocks, [&](int b) {
    for (std::size_t q = old_total * b / blocks; q < old_total * (b + 1) / blocks; ++q) {
      if (old.overlap[q] == 0) continue;
      const std::uint32_t a = new_of_old[old.owner[q]], c = new_of_old[old.partner[q]];
      const std::uint32_t owner = std::min(a, c);
      const std::uint32_t found = find_sorted(pairs_.partner, pairs_.row_start[owner],
                                              pairs_.row_start[owner + 1], std::max(a, c));
      if (found == kNone) continue;
      // Seen from the other grain, every displacement changes sign.
      const double sign = a < c ? 1.0 : -1.0;
      pairs_.shear[found] = sign * old.shear[q];
      if (epsd) pairs_.rolling[found] = sign * old.rolling[q];
      // The overlap comes along as the marker of a contact (see block_pair_forces).
      pairs_.overlap[found] = old.overlap[q];
    }
  });
}

void Engine::build_wall_lists(const std::vector<std::uint32_t>& old_of_new) {
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    WallList old = std::move(wall_lists_[w]);
    WallList& list = wall_lists_[w];
    list = WallList{};
    Vec3 normal;
    for (std::uint32_t k = 0; k < small_count_; ++k)
      if (walls_[w].gap(p_.position[k], normal) < p_.radius[k] + settings_.skin)
        list.particle.push_back(k);
    list.history.assign(list.particle.size(), ContactHistory{});
    list.force.assign(list.particle.size(), Vec3::Zero());
    list.overlap.assign(list.particle.size(), 0.0);
    if (old.particle.empty()) continue;
    // The old list is sorted by old index: look each particle's old index up.
    for (std::size_t e = 0; e < list.particle.size(); ++e) {
      const std::uint32_t before = old_of_new[list.particle[e]];
      const auto it = std::lower_bound(old.particle.begin(), old.particle.end(), before);
      if (it != old.particle.end() && *it == before)
        list.history[e] = old.history[it - old.particle.begin()];
    }
  }
}

double Engine::large_skin_of(std::uint32_t owner) const {
  return settings_.large_skin > 0 ? settings_.large_skin : 0.25 * p_.radius[owner];
}

bool Engine::large_list_stale(const LargeList& list) const {
  // The list holds every grain within R + r + skin when built; it stays complete while the
  // large particle's and the grains' displacements since then add up to less than the skin.
  const double moved = (p_.position[list.owner] - list.built_at).norm();
  return moved + grain_drift_ + list.grain_drift_at_build > large_skin_of(list.owner);
}

void Engine::refresh_large_list(LargeList& list, const std::vector<std::uint32_t>& old_of_new) {
  ++stats_.large_refreshes;
  const std::uint32_t o = list.owner;
  const Vec3 x = p_.position[o];
  const double skin = large_skin_of(o);
  // Grains have moved up to grain_drift_ since they were binned: widen the search by that much.
  const double reach = p_.radius[o] + max_small_radius_ + skin + grain_drift_;
  std::vector<std::uint32_t> partner;
  const double inv = 1.0 / cell_size_;
  std::int64_t lo[3], hi[3];
  const std::int64_t dims[3] = {nx_, ny_, nz_};
  bool empty = small_count_ == 0;
  for (int a = 0; a < 3; ++a) {
    const int axis = grid_axes_[a];
    lo[a] = static_cast<std::int64_t>(std::floor((x[axis] - reach - grid_origin_[axis]) * inv));
    hi[a] = static_cast<std::int64_t>(std::floor((x[axis] + reach - grid_origin_[axis]) * inv));
    // Grains beyond the grid's edge are binned in its outer cells.
    if (hi[a] < 0 || lo[a] > dims[a] - 1) {
      lo[a] = std::clamp<std::int64_t>(lo[a], 0, dims[a] - 1);
      hi[a] = std::clamp<std::int64_t>(hi[a], 0, dims[a] - 1);
    } else {
      lo[a] = std::max<std::int64_t>(lo[a], 0);
      hi[a] = std::min(hi[a], dims[a] - 1);
    }
  }
  if (!empty) {
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
        for (std::int64_t xx = lo[0]; xx <= hi[0]; ++xx) {
          const std::int64_t c = xx + nx_ * (y + ny_ * z);
          for (std::uint32_t m = cell_start_[c]; m < cell_start_[c + 1]; ++m) {
            const std::uint32_t j = grid_order_[m];
            const double cutoff = p_.radius[o] + p_.radius[j] + skin;
            if ((x - p_.position[j]).squaredNorm() < cutoff * cutoff) partner.push_back(j);
          }
        }
  }
  std::sort(partner.begin(), partner.end());
  std::vector<ContactHistory> history(partner.size());
  for (std::size_t e = 0; e < partner.size(); ++e) {
    const std::uint32_t before = old_of_new.empty() ? partner[e] : old_of_new[partner[e]];
    const auto it = std::lower_bound(list.partner.begin(), list.partner.end(), before);
    if (it != list.partner.end() && *it == before)
      history[e] = list.history[it - list.partner.begin()];
  }
  list.partner = std::move(partner);
  list.history = std::move(history);
  list.force.assign(list.partner.size(), Vec3::Zero());
  list.owner_torque.assign(list.partner.size(), Vec3::Zero());
  list.partner_torque.assign(list.partner.size(), Vec3::Zero());
  list.overlap.assign(list.partner.size(), 0.0);
  list.built_at = x;
  list.grain_drift_at_build = grain_drift_;
}

// ---------------------------------------------------------------------------------------------
// Forces

// The contact point lies mid-way through the overlap: the lever arms R − δ/2 add up to the
// distance of the centres, so contact torques conserve angular momentum exactly.
inline ContactGeometry Engine::pair_geometry(std::uint32_t i, std::uint32_t j, const Vec3& normal,
                                             double overlap) const {
  const double ri = p_.radius[i];
  const double rj = p_.radius[j];
  ContactGeometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.relative_velocity = p_.velocity[i] - p_.velocity[j];
  g.surface_spin =
      (ri - 0.5 * overlap) * p_.angular_velocity[i] + (rj - 0.5 * overlap) * p_.angular_velocity[j];
  g.relative_spin = p_.angular_velocity[i] - p_.angular_velocity[j];
  // R* = ri rj / (ri + rj), m* = 1 / (1/mi + 1/mj). Callers exclude two fixed particles.
  g.effective_radius = ri * rj / (ri + rj);
  g.effective_mass = 1.0 / (p_.inv_mass[i] + p_.inv_mass[j]);
  g.stiffness_root = std::sqrt(g.effective_radius * overlap);
  return g;
}

inline ContactGeometry Engine::wall_geometry(std::uint32_t i, const Vec3& normal,
                                             double overlap) const {
  ContactGeometry g;
  g.normal = normal;
  g.overlap = overlap;
  g.relative_velocity = p_.velocity[i];
  // Lever arm R as in LIGGGHTS: the wall absorbs any angular momentum, and the rigid-body laws of
  // the Chung–Ooi oblique tests assume it (R − δ would cost 2 % of the spin at δ/R = 2.7 %).
  g.surface_spin = p_.radius[i] * p_.angular_velocity[i];
  g.relative_spin = p_.angular_velocity[i];
  g.effective_radius = p_.radius[i];
  g.effective_mass = 1.0 / p_.inv_mass[i];
  g.stiffness_root = std::sqrt(g.effective_radius * overlap);
  return g;
}

void Engine::compute_forces(bool advance_springs, DriftInPass drift) {
  switch (settings_.rolling) {
    case RollingModel::none:
      return compute_forces_with<RollingModel::none>(advance_springs, drift);
    case RollingModel::cdt:
      return compute_forces_with<RollingModel::cdt>(advance_springs, drift);
    case RollingModel::epsd:
      return compute_forces_with<RollingModel::epsd>(advance_springs, drift);
  }
}

// The force passes in order: grain pairs and walls, large particles. Each adds to forces and
// torques that start from gravity alone (the pair pass sets the moving grains back to it, the
// drift the large particles). Each also raises steepest, the largest |F|²/m² among the grains
// whose force it leaves final: the bound on the next step's drift.
template <RollingModel kRolling>
void Engine::compute_forces_with(bool advance_springs, DriftInPass drift) {
  double steepest = 0.0;
  grain_pair_forces<kRolling>(advance_springs, drift, steepest);
  large_forces<kRolling>(advance_springs, steepest);
  large_extra_forces<kRolling>(advance_springs);
  acceleration_bound_ = std::sqrt(steepest);
}

// Only grains the next step will kick count: a resting grain that nothing touched stays put
// (and its force lines stay out of the cache).
double Engine::largest_acceleration_squared(std::uint32_t begin, std::uint32_t end) const {
  double largest = 0.0;
  for (std::uint32_t k = begin; k < end; ++k)
    if (awake_[k] | touched_[k]) largest = std::max(largest, acceleration_squared(k));
  return largest;
}

// Each thread sweeps its run of blocks in order, and every grain sums its shares in the order
// of the blocks: gravity, then the shares of the block before, then those of its own block,
// then its walls' (evaluated as soon as the pairs are in, while the grains are in cache).
// Within a run that is the order of the sweep, and a block's pairs add to the next block's
// grains directly (that block's forces are set back to gravity before). Where two runs meet,
// the last block of a run holds its shares for the next block's grains in its carry list, and
// the first block of the next run holds the shares for its own grains; both lists are added,
// in that order, once all threads are done. So the sums are the same on any number of threads.
// With the drift in the pass, a block is kicked and drifted just before the pairs of the block
// before it, the first block of each run before any pairs (the run before reads it).
template <RollingModel kRolling>
void Engine::grain_pair_forces(bool advance_springs, DriftInPass drift, double& steepest) {
  const int threads = static_cast<int>(thread_blocks_.size()) - 1;
  carry_.resize(block_start_.size() - 1);
  held_.resize(threads);
  // Per thread, squared: displacement, speed, acceleration.
  std::vector<double> farthest(threads, 0.0), fastest(threads, 0.0), steepest_of(threads, 0.0);
  auto prepare_block = [&](int t, std::uint32_t b) {
    if (drift.wanted)
      drift_grains(block_start_[b], block_start_[b + 1], drift.close_grains, farthest[t],
                   fastest[t]);
    start_block_forces(b);
  };
  for_each_block(threads, [&](int t) {
    if (thread_blocks_[t] < thread_blocks_[t + 1]) prepare_block(t, thread_blocks_[t]);
  });
  for_each_block(threads, [&](int t) {
    const std::uint32_t first = thread_blocks_[t], last = thread_blocks_[t + 1];
    for (std::uint32_t b = first; b < last; ++b) {
      const double start = omp_get_wtime();
      const bool next_in_run = b + 1 < last;
      if (next_in_run) prepare_block(t, b + 1);
      // The first block of a run (but the very first) holds the shares for its own grains.
      ShareTargets direct{b == first && b > 0 ? block_start_[b + 1] : block_start_[b],
                          block_start_[next_in_run ? b + 2 : b + 1]};
      block_pair_forces<kRolling>(b, advance_springs, direct, held_[t]);
      if (direct.begin == block_start_[b])
        finish_block<kRolling>(b, advance_springs, steepest_of[t]);
      block_seconds_[b] += omp_get_wtime() - start;
    }
  });
  for_each_block(threads, [&](int t) {
    const std::uint32_t first = thread_blocks_[t];
    if (first >= thread_blocks_[t + 1] || first == 0) return;
    const double start = omp_get_wtime();
    add_shares(carry_[first - 1]);
    add_shares(held_[t]);
    finish_block<kRolling>(first, advance_springs, steepest_of[t]);
    block_seconds_[first] += omp_get_wtime() - start;  // its walls count as its work
  });
  steepest = std::max(steepest, *std::max_element(steepest_of.begin(), steepest_of.end()));
  if (drift.wanted) finish_drift(farthest, fastest);
}

// The block's moving grains start from gravity alone (a resting grain's force is gravity
// already); done here rather than in the drift, so that these lines are written once a step.
void Engine::start_block_forces(std::uint32_t block) {
  const Vec3 gravity = settings_.gravity;
  for (std::uint32_t k = block_start_[block]; k < block_start_[block + 1]; ++k)
    if (awake_[k]) {
      p_.force[k] = p_.mass[k] * gravity;
      p_.torque[k].setZero();
    }
}

void Engine::add_shares(const std::vector<HeldShare>& shares) {
  for (const HeldShare& share : shares) {
    p_.force[share.grain] += share.force;
    p_.torque[share.grain] += share.torque;
    touched_[share.grain] = 1;
  }
}

// The pairs of one block: each pair's force and torques go to both of its grains, directly for
// the grains in `direct`, else to a list: the block's carry for the next block's grains, `own`
// for its own.
//
// The block's rows are swept as one flat list of pairs (each knows its row's grain), in chunks,
// each in four sweeps. The first sorts the pairs without a branch (which way a pair goes is a
// coin toss to the predictor): those within reach, with their separation and radii, and those
// that were touching and have come apart. The second gathers what the law reads of the contacts
// found into one array per component. The third runs the whole law over them as one vector
// loop, a contact per lane (its square roots and divisions were the longest chain of latency
// when contacts went one at a time). The fourth takes the contacts in list order and adds each
// share to its grain at once. Sweeps per row, with sums per row, took 15 % longer: a row holds
// about four pairs and one contact, and every loop over so few ends in a mispredicted exit.
// Pairs of two resting grains fall among the apart ones: they were apart and have not moved.
// The first sweep also asks the cache for what comes next: the velocities and inverse mass of
// every partner and the pair's spring (the gather reads those of the contacts), and the
// position and radius of the partner kAhead pairs on. The partners of the next layer of cells are
// otherwise fetched one miss at a time.
template <RollingModel kRolling>
void Engine::block_pair_forces(std::uint32_t block, bool advance_springs, ShareTargets direct,
                               std::vector<HeldShare>& own) {
  const double dt = settings_.dt;
  PairList& pl = pairs_;
  const std::uint32_t begin = block_start_[block], end = block_start_[block + 1];
  std::vector<HeldShare>& carry = carry_[block];
  carry.clear();
  if (direct.begin != begin) own.clear();
  auto add_share = [&](std::uint32_t grain, Vec3 force, Vec3 torque) {
    if (grain >= direct.begin && grain < direct.end) {
      p_.force[grain] += force;
      p_.torque[grain] += torque;
      touched_[grain] = 1;
    } else {
      (grain < end ? own : carry).push_back({grain, force, torque});
    }
  };
  auto separate = [&](std::uint32_t k) {
    pl.shear[k].setZero();
    if constexpr (kRolling == RollingModel::epsd) pl.rolling[k].setZero();
    pl.force[k].setZero();
    pl.overlap[k] = 0;
  };
  const std::uint32_t* owner = pl.owner.data();
  const std::uint32_t* partner = pl.partner.data();
  const std::size_t list_size = pl.partner.size();
  const std::uint32_t pairs_end = pl.row_start[end];
  constexpr std::uint32_t kAhead = 32;
  // The vector loops below run over whole vectors of kLanes contacts; the lanes past a chunk's
  // last contact compute on stale but set entries (hence the zeros here), and are dropped.
  ChunkInputs in{};
  ChunkOutputs out;
  std::uint32_t near[kChunk], parted[kChunk];
  double near_dist2[kChunk] = {}, near_ri[kChunk] = {}, near_rj[kChunk] = {};
  const bool uniform_pairs = grain_material_.has_value();
  if (uniform_pairs) {
    const PairConstants& pair = materials_.pair(*grain_material_, *grain_material_);
    for (std::uint32_t n = 0; n < kChunk; ++n) in.put_constants(n, pair);
  }
  for (std::uint32_t chunk = pl.row_start[begin]; chunk < pairs_end; chunk += kChunk) {
    const std::uint32_t chunk_end = std::min(pairs_end, chunk + kChunk);
    // The pairs within reach, with their separation, distance squared and radii, and those come
    // apart.
    std::uint32_t near_count = 0, parted_count = 0;
    for (std::uint32_t k = chunk; k < chunk_end; ++k) {
      const std::uint32_t i = owner[k], j = partner[k];
      const double ri = p_.radius[i], rj = p_.radius[j];
      const double reach = ri + rj;
      const Vec3 separation = p_.position[i] - p_.position[j];
      const double dist2 = separation.squaredNorm();
      const bool within = dist2 < reach * reach;
      __builtin_prefetch(&p_.velocity[j]);
      __builtin_prefetch(&p_.angular_velocity[j]);
      __builtin_prefetch(&p_.inv_mass[j]);
      __builtin_prefetch(&pl.shear[k]);
      if (k + kAhead < list_size) {
        __builtin_prefetch(&p_.position[partner[k + kAhead]]);
        __builtin_prefetch(&p_.radius[partner[k + kAhead]]);
      }
      near[near_count] = k;
      put(in.separation, near_count, separation);
      near_dist2[near_count] = dist2;
      near_ri[near_count] = ri;
      near_rj[near_count] = rj;
      near_count += within;
      parted[parted_count] = k;
      parted_count += !within & (pl.overlap[k] != 0);
    }
    for (std::uint32_t n = 0; n < parted_count; ++n) separate(parted[n]);
    const std::uint32_t lanes = (near_count + kLanes - 1) / kLanes * kLanes;
    // The contacts' inputs, gathered into one array per component, so that the law runs over
    // them as one vector loop. Entries that are no contact (rounding put the root at the reach,
    // or both grains are fixed) are evaluated too, harmlessly, and dropped below.
    for (std::uint32_t n = 0; n < near_count; ++n) {
      const std::uint32_t k = near[n];
      const std::uint32_t i = owner[k], j = partner[k];
      put(in.relative_velocity, n, p_.velocity[i] - p_.velocity[j]);
      put(in.spin_i, n, p_.angular_velocity[i]);
      put(in.spin_j, n, p_.angular_velocity[j]);
      put(in.shear, n, pl.shear[k]);
      if constexpr (kRolling == RollingModel::epsd) put(in.rolling, n, pl.rolling[k]);
      in.inverse_mass_sum[n] = p_.inv_mass[i] + p_.inv_mass[j];
      if (!uniform_pairs) in.put_constants(n, materials_.pair(p_.material[i], p_.material[j]));
    }
    // One contact per vector lane (GCC vectorises this loop by itself: -fopt-info-vec). The law
    // always advances the springs here and the loop below keeps them only when asked (the forces
    // are the same either way), so that this loop has no branch on it.
    double overlap_of[kChunk];
    for (std::uint32_t n = 0; n < lanes; ++n) {
      // pair_geometry's work, in plain doubles, from what the sieve and the gather hold (the
      // radii are not loaded again: loading them measured 4 % slower on the 50k bed).
      const double reach = near_ri[n] + near_rj[n];
      const double dist = std::sqrt(near_dist2[n]);
      const double overlap = reach - dist;
      const double effective_radius = near_ri[n] * near_rj[n] / reach;
      const double lever_i = near_ri[n] - 0.5 * overlap;
      const double lever_j = near_rj[n] - 0.5 * overlap;
      const PlainVec3 spin_i = get(in.spin_i, n), spin_j = get(in.spin_j, n);
      BasicContactGeometry<PlainVec3> g;
      g.normal = get(in.separation, n) * (1.0 / dist);
      g.overlap = overlap;
      g.relative_velocity = get(in.relative_velocity, n);
      g.surface_spin = lever_i * spin_i + lever_j * spin_j;
      g.relative_spin = spin_i - spin_j;
      g.effective_radius = effective_radius;
      g.effective_mass = 1.0 / in.inverse_mass_sum[n];
      g.stiffness_root = std::sqrt(effective_radius * std::max(overlap, 0.0));
      BasicContactHistory<PlainVec3> history{get(in.shear, n), PlainVec3::Zero()};
      if constexpr (kRolling == RollingModel::epsd) history.rolling = get(in.rolling, n);
      const BasicContactForce<PlainVec3> c =
          hertz_mindlin<kRolling>(in.constants(n), g, dt, history, true);
      put(out.force, n, c.force);
      put(out.torque_i, n, c.rolling_torque - lever_i * c.lever_torque);
      put(out.torque_j, n, -lever_j * c.lever_torque - c.rolling_torque);
      put(out.shear, n, history.shear);
      if constexpr (kRolling == RollingModel::epsd) put(out.rolling, n, history.rolling);
      overlap_of[n] = overlap;
    }
    for (std::uint32_t n = 0; n < near_count; ++n) {
      const std::uint32_t k = near[n];
      const std::uint32_t i = owner[k], j = partner[k];
      // Rounding can put the root at the reach; two fixed grains never interact.
      if (overlap_of[n] <= 0 || in.inverse_mass_sum[n] == 0) {
        if (pl.overlap[k] != 0) separate(k);
        continue;
      }
      const Vec3 force = get_vec3(out.force, n);
      if (advance_springs) {
        pl.shear[k] = get_vec3(out.shear, n);
        if constexpr (kRolling == RollingModel::epsd) pl.rolling[k] = get_vec3(out.rolling, n);
      }
      pl.force[k] = force;
      pl.overlap[k] = overlap_of[n];
      add_share(i, force, get_vec3(out.torque_i, n));
      add_share(j, -force, get_vec3(out.torque_j, n));
    }
  }
}

// Once all pair shares of a block's grains are in: their wall contacts, then the block's
// largest acceleration.
template <RollingModel kRolling>
void Engine::finish_block(std::uint32_t block, bool advance_springs, double& steepest) {
  block_wall_forces<kRolling>(block, advance_springs);
  steepest = std::max(steepest,
                      largest_acceleration_squared(block_start_[block], block_start_[block + 1]));
}

// The wall contacts of one block's grains, wall by wall (each list is sorted by grain).
template <RollingModel kRolling>
void Engine::block_wall_forces(std::uint32_t block, bool advance_springs) {
  const double dt = settings_.dt;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Wall& wall = walls_[w];
    WallList& list = wall_lists_[w];
    const std::vector<std::uint32_t>& grains = list.particle;
    const auto first = std::lower_bound(grains.begin(), grains.end(), block_start_[block]);
    const auto last = std::lower_bound(first, grains.end(), block_start_[block + 1]);
    for (auto e = first - grains.begin(); e < last - grains.begin(); ++e) {
      const std::uint32_t k = list.particle[e];
      if (!awake_[k]) continue;  // at rest and apart from the wall since the last step
      Vec3 normal;
      const double overlap = p_.radius[k] - wall.gap(p_.position[k], normal);
      if (overlap <= 0 || p_.inv_mass[k] == 0) {
        list.history[e] = ContactHistory{};
        list.force[e].setZero();
        list.overlap[e] = 0;
        continue;
      }
      const ContactGeometry g = wall_geometry(k, normal, overlap);
      const ContactForce c = hertz_mindlin<kRolling>(materials_.pair(p_.material[k], wall.material),
                                                     g, dt, list.history[e], advance_springs);
      p_.force[k] += c.force;
      p_.torque[k] += c.rolling_torque - p_.radius[k] * c.lever_torque;
      touched_[k] = 1;
      list.force[e] = c.force;
      list.overlap[e] = overlap;
    }
  }
}

// A large particle's contacts are evaluated in parallel, then applied in list order.
template <RollingModel kRolling>
void Engine::large_forces(bool advance_springs, double& steepest) {
  const double dt = settings_.dt;
  for (LargeList& list : large_lists_) {
    const std::uint32_t o = list.owner;
    const std::int64_t count = static_cast<std::int64_t>(list.partner.size());
#pragma omp parallel for schedule(static, 64) if (count > kParallelMinimum / 8)
    for (std::int64_t e = 0; e < count; ++e) {
      const std::uint32_t j = list.partner[e];
      const Vec3 d = p_.position[o] - p_.position[j];
      const double reach = p_.radius[o] + p_.radius[j];
      const double dist2 = d.squaredNorm();
      if (dist2 >= reach * reach || p_.inv_mass[o] + p_.inv_mass[j] == 0) {
        list.history[e] = ContactHistory{};
        list.force[e].setZero();
        list.owner_torque[e].setZero();
        list.partner_torque[e].setZero();
        list.overlap[e] = 0;
        continue;
      }
      const double dist = std::sqrt(dist2);
      const ContactGeometry g = pair_geometry(o, j, d * (1.0 / dist), reach - dist);
      const ContactForce c = hertz_mindlin<kRolling>(
          materials_.pair(p_.material[o], p_.material[j]), g, dt, list.history[e], advance_springs);
      list.force[e] = c.force;
      list.owner_torque[e] = c.rolling_torque - (p_.radius[o] - 0.5 * g.overlap) * c.lever_torque;
      list.partner_torque[e] =
          -(p_.radius[j] - 0.5 * g.overlap) * c.lever_torque - c.rolling_torque;
      list.overlap[e] = g.overlap;
    }
    for (std::int64_t e = 0; e < count; ++e) {
      if (list.overlap[e] <= 0) continue;
      const std::uint32_t j = list.partner[e];
      p_.force[o] += list.force[e];
      p_.torque[o] += list.owner_torque[e];
      p_.force[j] -= list.force[e];
      p_.torque[j] += list.partner_torque[e];
      touched_[j] = 1;
      steepest = std::max(steepest, acceleration_squared(j));
    }
  }
}

// Large particles against walls and against each other: few contacts, looked at every step.
template <RollingModel kRolling>
void Engine::large_extra_forces(bool advance_springs) {
  const double dt = settings_.dt;
  const std::uint32_t n = static_cast<std::uint32_t>(p_.size());
  auto apply = [&](std::pair<std::int64_t, std::int64_t> key, bool touching, auto&& evaluate) {
    auto it = large_extra_history_.find(key);
    if (!touching) {
      if (it != large_extra_history_.end()) large_extra_history_.erase(it);
      return;
    }
    if (it == large_extra_history_.end())
      it = large_extra_history_.emplace(key, ContactHistory{}).first;
    evaluate(it->second);
  };
  for (std::uint32_t o = small_count_; o < n; ++o) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      Vec3 normal;
      const double overlap = p_.radius[o] - walls_[w].gap(p_.position[o], normal);
      const bool touching = overlap > 0 && p_.inv_mass[o] > 0;
      apply({p_.id[o], -1 - static_cast<std::int64_t>(w)}, touching, [&](ContactHistory& h) {
        const ContactForce c =
            hertz_mindlin<kRolling>(materials_.pair(p_.material[o], walls_[w].material),
                                    wall_geometry(o, normal, overlap), dt, h, advance_springs);
        p_.force[o] += c.force;
        p_.torque[o] += c.rolling_torque - p_.radius[o] * c.lever_torque;
      });
    }
    for (std::uint32_t j = o + 1; j < n; ++j) {
      const Vec3 d = p_.position[o] - p_.position[j];
      const double reach = p_.radius[o] + p_.radius[j];
      const double dist = d.norm();
      const bool touching = dist < reach && p_.inv_mass[o] + p_.inv_mass[j] > 0;
      apply({p_.id[o], p_.id[j]}, touching, [&](ContactHistory& h) {
        const double overlap = reach - dist;
        const ContactForce c =
            hertz_mindlin<kRolling>(materials_.pair(p_.material[o], p_.material[j]),
                                    pair_geometry(o, j, d / dist, overlap), dt, h, advance_springs);
        p_.force[o] += c.force;
        p_.torque[o] += c.rolling_torque - (p_.radius[o] - 0.5 * overlap) * c.lever_torque;
        p_.force[j] -= c.force;
        p_.torque[j] += -(p_.radius[j] - 0.5 * overlap) * c.lever_torque - c.rolling_torque;
      });
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Diagnostics

std::vector<ContactRecord> Engine::contacts() const {
  std::vector<ContactRecord> out;
  auto pair_record = [&](std::uint32_t i, std::uint32_t j, const Vec3& force, double overlap) {
    const Vec3 d = p_.position[i] - p_.position[j];
    const Vec3 n = d.normalized();
    ContactRecord r;
    r.i = p_.id[i];
    r.j = p_.id[j];
    r.point = p_.position[i] - (p_.radius[i] - 0.5 * overlap) * n;
    r.force = force;
    r.overlap = overlap;
    r.normal_force = force.dot(n);
    out.push_back(r);
  };
  for (std::uint32_t i = 0; i < small_count_; ++i)
    for (std::uint32_t k = pairs_.row_start[i]; k < pairs_.row_start[i + 1]; ++k)
      if (pairs_.overlap[k] > 0)
        pair_record(i, pairs_.partner[k], pairs_.force[k], pairs_.overlap[k]);
  for (const LargeList& list : large_lists_)
    for (std::size_t e = 0; e < list.partner.size(); ++e)
      if (list.overlap[e] > 0)
        pair_record(list.owner, list.partner[e], list.force[e], list.overlap[e]);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const WallList& list = wall_lists_[w];
    for (std::size_t e = 0; e < list.particle.size(); ++e) {
      if (list.overlap[e] <= 0) continue;
      const std::uint32_t k = list.particle[e];
      Vec3 normal;
      const double gap = walls_[w].gap(p_.position[k], normal);
      ContactRecord r;
      r.i = p_.id[k];
      r.j = -1 - static_cast<std::int64_t>(w);
      r.point = p_.position[k] - gap * normal;
      r.force = list.force[e];
      r.overlap = list.overlap[e];
      r.normal_force = list.force[e].dot(normal);
      out.push_back(r);
    }
  }
  // Large particles against walls or each other: recomputed geometry, force not kept.
  for (const auto& [key, history] : large_extra_history_) {
    (void)history;
    ContactRecord r;
    r.i = key.first;
    r.j = key.second;
    const std::size_t i = index_of(key.first);
    Vec3 normal;
    if (key.second < 0) {
      const double gap = walls_[-1 - key.second].gap(p_.position[i], normal);
      r.overlap = p_.radius[i] - gap;
      r.point = p_.position[i] - gap * normal;
    } else {
      const std::size_t j = index_of(key.second);
      const Vec3 d = p_.position[i] - p_.position[j];
      r.overlap = p_.radius[i] + p_.radius[j] - d.norm();
      r.point = p_.position[i] - (p_.radius[i] - 0.5 * r.overlap) * d.normalized();
    }
    out.push_back(r);
  }
  return out;
}

std::size_t Engine::contact_count() const {
  std::size_t count = large_extra_history_.size();
  for (double d : pairs_.overlap) count += d > 0;
  for (const LargeList& list : large_lists_)
    for (double d : list.overlap) count += d > 0;
  for (const WallList& list : wall_lists_)
    for (double d : list.overlap) count += d > 0;
  return count;
}

std::size_t Engine::resting_count() const {
  return static_cast<std::size_t>(std::count(awake_.begin(), awake_.end(), 0));
}

EnergyReport Engine::energy() const {
  EnergyReport e;
  for (std::size_t k = 0; k < p_.size(); ++k) {
    if (p_.inv_mass[k] == 0) continue;
    e.translational += 0.5 * p_.mass[k] * p_.velocity[k].squaredNorm();
    e.rotational += 0.5 / p_.inv_inertia[k] * p_.angular_velocity[k].squaredNorm();
    e.gravitational -= p_.mass[k] * settings_.gravity.dot(p_.position[k]);
  }
  // Stored elastic energy: (8/15) E* sqrt(R*) δ^(5/2) in the normal spring plus ½ k_t |ξ|².
  auto spring = [&](const PairConstants& c, double r_eff, double overlap, const ContactHistory& h) {
    const double sqrt_rd = std::sqrt(r_eff * overlap);
    return (8.0 / 15.0) * c.e_star * sqrt_rd * overlap * overlap +
           0.5 * 8.0 * c.g_star * sqrt_rd * h.shear.squaredNorm();
  };
  for (std::uint32_t i = 0; i < small_count_; ++i)
    for (std::uint32_t k = pairs_.row_start[i]; k < pairs_.row_start[i + 1]; ++k) {
      const std::uint32_t j = pairs_.partner[k];
      const double overlap = p_.radius[i] + p_.radius[j] - (p_.position[i] - p_.position[j]).norm();
      if (overlap <= 0) continue;
      const double r_eff = p_.radius[i] * p_.radius[j] / (p_.radius[i] + p_.radius[j]);
      e.elastic += spring(materials_.pair(p_.material[i], p_.material[j]), r_eff, overlap,
                          ContactHistory{pairs_.shear[k], Vec3::Zero()});
    }
  for (const LargeList& list : large_lists_)
    for (std::size_t q = 0; q < list.partner.size(); ++q) {
      const std::uint32_t i = list.owner, j = list.partner[q];
      const double overlap = p_.radius[i] + p_.radius[j] - (p_.position[i] - p_.position[j]).norm();
      if (overlap <= 0) continue;
      const double r_eff = p_.radius[i] * p_.radius[j] / (p_.radius[i] + p_.radius[j]);
      e.elastic +=
          spring(materials_.pair(p_.material[i], p_.material[j]), r_eff, overlap, list.history[q]);
    }
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (std::size_t q = 0; q < wall_lists_[w].particle.size(); ++q) {
      const std::uint32_t k = wall_lists_[w].particle[q];
      Vec3 normal;
      const double overlap = p_.radius[k] - walls_[w].gap(p_.position[k], normal);
      if (overlap <= 0) continue;
      e.elastic += spring(materials_.pair(p_.material[k], walls_[w].material), p_.radius[k],
                          overlap, wall_lists_[w].history[q]);
    }
  return e;
}

Vec3 Engine::momentum() const {
  Vec3 total = Vec3::Zero();
  for (std::size_t k = 0; k < p_.size(); ++k)
    if (p_.inv_mass[k] > 0) total += p_.mass[k] * p_.velocity[k];
  return total;
}

}  // namespace gdrag::dem
