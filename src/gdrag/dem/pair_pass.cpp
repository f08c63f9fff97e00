// The grain pair pass: every grain pair's force once (half list), straight to both grains in
// the order of the force blocks, with each block's wall contacts as soon as its grains have all
// their pair forces.
#include <algorithm>
#include <cmath>
#include <vector>

#include <omp.h>

#include "gdrag/dem/contact_models.hpp"
#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/threads.hpp"
#include "gdrag/dem/wall_contacts.hpp"

namespace gdrag::dem {
namespace {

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
  double beta[kChunk];

  [[gnu::always_inline]] void put_constants(std::uint32_t n, const PairConstants& p) {
    e_star[n] = p.e_star;
    g_star[n] = p.g_star;
    friction[n] = p.friction;
    rolling_friction[n] = p.rolling_friction;
    damping_factor[n] = p.damping_factor;
    tangential_ratio[n] = p.tangential_ratio;
    coulomb_damping_weight[n] = p.coulomb_damping_weight;
    beta[n] = p.beta;
  }
  // The constants the contact models read (the others are left at their defaults).
  [[gnu::always_inline]] PairConstants constants(std::uint32_t n) const {
    PairConstants p;
    p.e_star = e_star[n];
    p.g_star = g_star[n];
    p.friction = friction[n];
    p.rolling_friction = rolling_friction[n];
    p.damping_factor = damping_factor[n];
    p.tangential_ratio = tangential_ratio[n];
    p.coulomb_damping_weight = coulomb_damping_weight[n];
    p.beta = beta[n];
    return p;
  }
};

// What the law gives for each contact of a chunk.
struct ChunkOutputs {
  ChunkVectors force, torque_i, torque_j, shear, rolling;
};

}  // namespace

void Engine::grain_pair_pass(bool advance_springs, DriftInPass drift, double& steepest) {
  with_contact_law(settings_.contact, settings_.rolling, [&](const auto& model, auto rolling) {
    grain_pair_forces<std::decay_t<decltype(model)>, decltype(rolling)::value>(
        model, advance_springs, drift, steepest);
  });
}

// Only grains the next step will kick count: a resting grain that nothing touched stays put
// (and its force lines stay out of the cache).
double Engine::largest_acceleration_squared(std::uint32_t begin, std::uint32_t end) const {
  double largest = 0.0;
  for (std::uint32_t k = begin; k < end; ++k)
    if (activity_.kicked_next(k)) largest = std::max(largest, acceleration_squared(k));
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
template <class Model, RollingModel kRolling>
void Engine::grain_pair_forces(const Model& model, bool advance_springs, DriftInPass drift,
                               double& steepest) {
  const int threads = blocks_.threads();
  carry_.resize(blocks_.count());
  held_.resize(threads);
  // Per thread, squared: displacement, speed (from those drifted before the pass), acceleration.
  std::vector<double> farthest(threads, drift.farthest_squared),
      fastest(threads, drift.fastest_squared), steepest_of(threads, 0.0);
  auto prepare_block = [&](int t, std::uint32_t b) {
    if (layout_.is_dormant(b)) return;  // nothing in it moves
    const std::uint32_t from = std::max(blocks_.begin(b), drift.begin);
    const std::uint32_t to = std::min(blocks_.end(b), drift.end);
    if (drift.wanted && from < to)
      drift_grains(from, to, drift.close_grains, farthest[t], fastest[t]);
    start_block_forces(b);
  };
  for_each_block(threads, [&](int t) {
    if (blocks_.first_of(t) < blocks_.first_of(t + 1)) prepare_block(t, blocks_.first_of(t));
  });
  for_each_block(threads, [&](int t) {
    const std::uint32_t first = blocks_.first_of(t), last = blocks_.first_of(t + 1);
    for (std::uint32_t b = first; b < last; ++b) {
      const double start = omp_get_wtime();
      const bool next_in_run = b + 1 < last;
      if (next_in_run) prepare_block(t, b + 1);
      // The first block of a run (but the very first) holds the shares for its own grains.
      ShareTargets direct{b == first && b > 0 ? blocks_.end(b) : blocks_.begin(b),
                          next_in_run ? blocks_.end(b + 1) : blocks_.end(b)};
      block_pair_forces<Model, kRolling>(model, b, advance_springs, direct, held_[t]);
      if (direct.begin == blocks_.begin(b))
        finish_block<Model, kRolling>(model, b, advance_springs, steepest_of[t]);
      blocks_.add_seconds(b, omp_get_wtime() - start);
    }
  });
  for_each_block(threads, [&](int t) {
    const std::uint32_t first = blocks_.first_of(t);
    if (first >= blocks_.first_of(t + 1) || first == 0) return;
    const double start = omp_get_wtime();
    add_shares(carry_[first - 1]);
    add_shares(held_[t]);
    finish_block<Model, kRolling>(model, first, advance_springs, steepest_of[t]);
    blocks_.add_seconds(first, omp_get_wtime() - start);  // its walls count as its work
  });
  steepest = std::max(steepest, *std::max_element(steepest_of.begin(), steepest_of.end()));
  if (drift.wanted) bounds_.record_drift(farthest, fastest);
}

// The block's moving grains start from gravity alone (a resting grain's force is gravity
// already); done here rather than in the drift, so that these lines are written once a step.
void Engine::start_block_forces(std::uint32_t block) {
  const Vec3 gravity = settings_.gravity;
  for (std::uint32_t k = blocks_.begin(block); k < blocks_.end(block); ++k)
    if (activity_.awake[k]) {
      p_.force[k] = p_.mass[k] * gravity;
      p_.torque[k].setZero();
    }
}

void Engine::add_shares(const std::vector<HeldShare>& shares) {
  for (const HeldShare& share : shares) {
    p_.force[share.grain] += share.force;
    p_.torque[share.grain] += share.torque;
    activity_.touched[share.grain] = 1;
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
template <class Model, RollingModel kRolling>
void Engine::block_pair_forces(const Model& model, std::uint32_t block, bool advance_springs,
                               ShareTargets direct, std::vector<HeldShare>& own) {
  const double dt = settings_.dt;
  GrainPairList& pl = pairs_;
  const std::uint32_t begin = blocks_.begin(block), end = blocks_.end(block);
  std::vector<HeldShare>& carry = carry_[block];
  carry.clear();
  if (direct.begin != begin) own.clear();
  if (layout_.is_dormant(block)) return;
  auto add_share = [&](std::uint32_t grain, Vec3 force, Vec3 torque) {
    if (grain >= direct.begin && grain < direct.end) {
      p_.force[grain] += force;
      p_.torque[grain] += torque;
      activity_.touched[grain] = 1;
    } else {
      (grain < end ? own : carry).push_back({grain, force, torque});
    }
  };
  auto separate = [&](std::uint32_t k) { pl.separate<kRolling == RollingModel::epsd>(k); };
  const std::uint32_t* owner = pl.owner.data();
  const std::uint32_t* partner = pl.partner.data();
  const std::size_t list_size = pl.partner.size();
  // The ranges of pairs to sweep: the block's whole list, or in adaptive mode the rows that
  // hold a moving grain.
  const ActivityLayout::PairRange whole{pl.row_start[begin], pl.row_start[end]};
  const ActivityLayout::PairRange* ranges = &whole;
  std::uint32_t range_count = 1;
  if (!layout_.empty()) {
    const std::vector<ActivityLayout::PairRange>& segments = layout_.blocks[block].segments;
    ranges = segments.data();
    range_count = static_cast<std::uint32_t>(segments.size());
  }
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
  for (std::uint32_t r = 0; r < range_count; ++r)
    for (std::uint32_t chunk = ranges[r].begin; chunk < ranges[r].end; chunk += kChunk) {
      const std::uint32_t chunk_end = std::min(ranges[r].end, chunk + kChunk);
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
        const double lever_i = lever_arm(near_ri[n], overlap);
        const double lever_j = lever_arm(near_rj[n], overlap);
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
            model.template force<kRolling>(in.constants(n), g, dt, history, true);
        const ContactTorques<PlainVec3> torques = contact_torques(c, lever_i, lever_j);
        put(out.force, n, c.force);
        put(out.torque_i, n, torques.on_i);
        put(out.torque_j, n, torques.on_j);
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
template <class Model, RollingModel kRolling>
void Engine::finish_block(const Model& model, std::uint32_t block, bool advance_springs,
                          double& steepest) {
  if (layout_.is_dormant(block)) return;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    wall_forces<Model, kRolling>(model, walls_[w], wall_lists_[w], blocks_.begin(block),
                                 blocks_.end(block), p_, activity_, materials_, settings_.dt,
                                 advance_springs);
  // A ghost's force holds only the shares of the pairs held here: its owner counts it.
  const std::uint32_t first = std::max(blocks_.begin(block), owned_begin());
  const std::uint32_t last = std::min(blocks_.end(block), owned_end());
  if (first < last) steepest = std::max(steepest, largest_acceleration_squared(first, last));
}

}  // namespace gdrag::dem
