// Adaptive activity: which grains freeze, when they wake, and where the pair pass then works
// (see grain_activity.hpp). Everything here is a function of the engine's state alone, taken
// in grain order, so the result is the same on any number of threads and after a resume.
//
// Spread over ranks, each rank decides for the grains it owns, whose neighbors it all holds
// (owned or ghosts), and the owners' flags reach the ghosts: the marks after each layer of a
// classification, the grains' states after it, and each row's swept flag. A wake's search
// hands each ghost it reaches to the ghost's owner, which goes on from it at the next layer. So
// every owned grain ends in the state one process gives it, and the ranks' lists hold the same
// swept rows for their owned grains.
#include <algorithm>
#include <utility>

#include "gdrag/core/error.hpp"
#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/threads.hpp"

namespace gdrag::dem {
namespace {

// Thread t's equal share of the grains [0, grains) in a loop over `threads`.
std::pair<std::uint32_t, std::uint32_t> thread_share(std::uint32_t grains, int t, int threads) {
  return {static_cast<std::uint32_t>(std::uint64_t{grains} * t / threads),
          static_cast<std::uint32_t>(std::uint64_t{grains} * (t + 1) / threads)};
}

}  // namespace

void Engine::set_activity(const ActivitySettings& activity) {
  if (activity.adaptive()) {
    if (!(activity.quiet_speed > 0))
      fail("adaptive activity needs a quiet speed > 0 (got {} m/s)", activity.quiet_speed);
    if (activity.interval == 0) fail("adaptive activity needs an interval of at least one step");
  }
  settings_.activity = activity;
  classified_ = false;
  if (!activity.adaptive()) {
    wake_every_frozen_grain();
    layout_.clear();
  }
}

void Engine::wake_every_frozen_grain() {
  for (std::uint32_t k = 0; k < grain_count_; ++k)
    if (activity_.frozen(k)) wake(k);
  frozen_grains_ = 0;
  // Every block has moving grains now; the next classification lays the blocks out anew.
  for (ActivityLayout::Block& block : layout_.blocks) block.dormant = false;
}

// A frozen grain rests where it is: no velocity, no spin.
void Engine::freeze(std::uint32_t k) {
  activity_.awake[k] = GrainActivity::kFrozen;
  p_.velocity[k].setZero();
  p_.angular_velocity[k].setZero();
}

// A woken grain starts from rest. Its force held gravity and the shares of its moving
// neighbors only; until the pass gives it all of them, it feels gravity alone.
void Engine::wake(std::uint32_t k) {
  activity_.awake[k] = GrainActivity::kAwake;
  p_.force[k] = p_.mass[k] * settings_.gravity;
  p_.torque[k].setZero();
  // The drift bound must allow for the kick that gravity now gives it.
  bounds_.acceleration = std::max(bounds_.acceleration, settings_.gravity.norm());
}

// Whether grain k is faster than the quiet speed once this step has kicked it (its spin's
// surface speed counts too): its velocity may still lack the last step's closing kick, merged
// into this step's opening one, and a grain pushed in the last step must count now, before it
// drifts. Under a steady load (a bed bearing its weight) the net force is next to nothing.
bool Engine::faster_than_quiet(std::uint32_t k) const {
  const double quiet2 = settings_.activity.quiet_speed * settings_.activity.quiet_speed;
  const double dt = settings_.dt;
  const Vec3 v = p_.velocity[k] + (dt * p_.inv_mass[k]) * p_.force[k];
  const Vec3 w = p_.angular_velocity[k] + (dt * p_.inv_inertia[k]) * p_.torque[k];
  const double spin_speed = w.norm() * p_.radius[k];
  return v.squaredNorm() > quiet2 || spin_speed * spin_speed > quiet2;
}

bool Engine::classification_due() const {
  return !classified_ || steps_ - classified_at_ >= settings_.activity.interval;
}

// Between classifications only wakes: around each frontier grain that has become faster than
// the quiet speed, and around a frozen grain that a large particle's list has taken in.
void Engine::update_activity() {
  if (!settings_.activity.adaptive()) return;
  if (classification_due()) {
    classify_activity();
    return;
  }
  std::vector<std::uint32_t> seeds;
  for (const ActivityLayout::Block& block : layout_.blocks)
    for (std::uint32_t k : block.frontier)
      if (faster_than_quiet(k)) seeds.push_back(k);
  for (const LargeList& list : large_lists_)  // spread, these hold owned grains only
    for (std::uint32_t j : list.grain)
      if (activity_.frozen(j)) seeds.push_back(j);
  bool any = !seeds.empty();
  if (distributed()) decomposition_.timed([&] { any = decomposition_.comm->any(any); });
  if (any) wake_around(seeds);
}

std::size_t Engine::frozen_count() const {
  return distributed() ? decomposition_.comm->sum(frozen_grains_) : frozen_grains_;
}

template <class Visit>
void Engine::for_each_neighbor(std::uint32_t k, Visit&& visit) const {
  for (std::uint32_t q = pairs_.row_start[k]; q < pairs_.row_start[k + 1]; ++q)
    visit(pairs_.partner[q]);
  for (std::uint32_t q = layout_.in_start[k]; q < layout_.in_start[k + 1]; ++q)
    visit(layout_.owner_of[q]);
}

// Every grain within buffer_layers neighbors of a seed moves from now on (the set, and so the
// result, does not depend on the seeds' order); the layout is redone for the blocks whose rows
// or grains the wakes touch.
void Engine::wake_around(const std::vector<std::uint32_t>& seeds) {
  ++wake_rounds_;
  std::vector<std::uint8_t>& seen = layout_.seen;
  seen.resize(grain_count_, 0);
  std::vector<std::uint32_t> visited, layer;
  for (std::uint32_t k : seeds)
    if (!seen[k]) {
      seen[k] = 1;
      layer.push_back(k);
    }
  visited = layer;
  // Spread, every rank takes every layer (each ends in a halo), whether it has grains in it or not.
  const bool spread = distributed();
  for (std::uint32_t hop = 0; hop < settings_.activity.buffer_layers && (spread || !layer.empty());
       ++hop) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t k : layer)
      for_each_neighbor(k, [&](std::uint32_t n) {
        if (!seen[n]) {
          seen[n] = 1;
          next.push_back(n);
        }
      });
    if (spread) hand_reached_ghosts_to_owners(next);
    visited.insert(visited.end(), next.begin(), next.end());
    layer = std::move(next);
  }
  // The owners wake their grains (a ghost's state comes from its owner).
  std::vector<std::uint32_t> woken;
  for (std::uint32_t k : visited) {
    seen[k] = 0;
    if (!activity_.frozen(k) || !owns(k)) continue;
    wake(k);
    --frozen_grains_;
    woken.push_back(k);
  }
  // The ghosts: [0, owned_begin()) and [owned_end(), grain_count_).
  auto for_each_ghost = [&](auto&& visit) {
    for (std::uint32_t k = 0; k < owned_begin(); ++k) visit(k);
    for (std::uint32_t k = owned_end(); k < grain_count_; ++k) visit(k);
  };
  if (spread) {
    std::vector<std::uint32_t> frozen_ghosts;
    for_each_ghost([&](std::uint32_t k) {
      if (activity_.frozen(k)) frozen_ghosts.push_back(k);
    });
    copy_to_ghosts(decomposition_, activity_.awake);
    for (std::uint32_t k : frozen_ghosts)
      if (!activity_.frozen(k)) woken.push_back(k);
  }
  // A woken grain's row is swept now, and so is the row of each neighbor i < k that holds it.
  std::vector<std::uint32_t> affected;
  for (std::uint32_t k : woken) {
    layout_.swept[k] = 1;
    for (std::uint32_t q = layout_.in_start[k]; q < layout_.in_start[k + 1]; ++q)
      layout_.swept[layout_.owner_of[q]] = 1;
    affected.push_back(blocks_.block_of(k));
    for_each_neighbor(k, [&](std::uint32_t n) { affected.push_back(blocks_.block_of(n)); });
  }
  if (spread) {  // a ghost's row is swept as its owner sweeps it (which holds all its partners)
    std::vector<std::uint8_t> before;
    for_each_ghost([&](std::uint32_t k) { before.push_back(layout_.swept[k]); });
    copy_to_ghosts(decomposition_, layout_.swept);
    std::size_t g = 0;
    for_each_ghost([&](std::uint32_t k) {
      if (layout_.swept[k] != before[g++]) affected.push_back(blocks_.block_of(k));
    });
  }
  std::sort(affected.begin(), affected.end());
  affected.erase(std::unique(affected.begin(), affected.end()), affected.end());
  const int threads = std::min<int>(threads_for(grain_count_), static_cast<int>(affected.size()));
  for_each_block(threads, [&](int t) {
    for (std::size_t a = t; a < affected.size(); a += threads) lay_out_block(affected[a]);
  });
}

// The ghosts a wake's layer has reached go to their owners, and the owned grains that other
// ranks' layers reached as ghosts join this rank's layer (their owner holds all their neighbors).
void Engine::hand_reached_ghosts_to_owners(std::vector<std::uint32_t>& layer) {
  std::vector<std::uint8_t> reached(grain_count_, 0);
  for (std::uint32_t k : layer)
    if (!owns(k)) reached[k] = 1;
  or_into_owners(decomposition_, reached);
  std::vector<std::uint8_t>& seen = layout_.seen;
  for (const Decomposition::Neighbor& nb : decomposition_.neighbors)  // what it sends as ghosts
    for (std::uint32_t k = nb.send_begin; k < nb.send_end; ++k)
      if (reached[k] && !seen[k]) {
        seen[k] = 1;
        layer.push_back(k);
      }
}

// Mobile: faster than the quiet speed, or in a large particle's list. The marks spread over the
// neighbors, a layer at a time; what stays unmarked freezes, and a frozen grain that is marked
// wakes.
void Engine::classify_activity() {
  ++classifications_;
  classified_ = true;
  classified_at_ = steps_;
  transpose_pairs();
  const int threads = threads_for(grain_count_);
  // Spread, only the owned grains are decided here (a ghost's force is not all there); the
  // ghosts take their owners' marks after each layer.
  const std::uint32_t first = owned_begin(), end = owned_end();
  std::vector<std::uint8_t> marked(grain_count_, 0), spread(grain_count_, 0);
  for_each_block(threads, [&](int t) {
    const auto [begin, stop] = thread_share(end - first, t, threads);
    for (std::uint32_t k = first + begin; k < first + stop; ++k)
      marked[k] = !activity_.frozen(k) && faster_than_quiet(k);
  });
  for (const LargeList& list : large_lists_)  // spread, these hold owned grains only
    for (std::uint32_t j : list.grain) marked[j] = 1;
  if (distributed()) copy_to_ghosts(decomposition_, marked);
  for (std::uint32_t layer = 0; layer < settings_.activity.buffer_layers; ++layer) {
    for_each_block(threads, [&](int t) {
      const auto [begin, stop] = thread_share(end - first, t, threads);
      for (std::uint32_t k = first + begin; k < first + stop; ++k) {
        std::uint8_t m = marked[k];
        for_each_neighbor(k, [&](std::uint32_t n) { m |= marked[n]; });
        spread[k] = m;
      }
    });
    std::swap(marked, spread);
    if (distributed()) copy_to_ghosts(decomposition_, marked);
  }
  frozen_grains_ = 0;
  for (std::uint32_t k = first; k < end; ++k) {
    if (marked[k] && activity_.frozen(k))
      wake(k);
    else if (!marked[k] && !activity_.frozen(k))
      freeze(k);
    frozen_grains_ += activity_.frozen(k);
  }
  if (distributed()) {
    // The ghosts' states, and their velocities: a grain frozen now has none in this step's forces.
    copy_to_ghosts(decomposition_, activity_.awake);
    update_ghosts();
  }
  lay_out_activity();
}

// The pair list seen from the partner, for the neighbors i < j of each grain j; made again only
// after a rebuild.
void Engine::transpose_pairs() {
  if (layout_.transposed_at_rebuild == stats_.rebuilds && !layout_.in_start.empty()) return;
  layout_.transposed_at_rebuild = stats_.rebuilds;
  std::vector<std::uint32_t>& start = layout_.in_start;
  start.assign(grain_count_ + 1, 0);
  for (std::uint32_t j : pairs_.partner) ++start[j + 1];
  for (std::uint32_t k = 0; k < grain_count_; ++k) start[k + 1] += start[k];
  layout_.owner_of.resize(pairs_.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::uint32_t i = 0; i < grain_count_; ++i)
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q)
      layout_.owner_of[fill[pairs_.partner[q]]++] = i;
}

void Engine::lay_out_activity() {
  if (!settings_.activity.adaptive()) {
    layout_.clear();
    return;
  }
  transpose_pairs();
  layout_.blocks.assign(blocks_.count(), {});
  layout_.swept.resize(grain_count_);
  const int threads = threads_for(grain_count_);
  for_each_block(threads, [&](int t) {
    const auto [begin, end] = thread_share(grain_count_, t, threads);
    for (std::uint32_t i = begin; i < end; ++i) {
      std::uint8_t swept = !activity_.frozen(i);
      for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1] && !swept; ++q)
        swept = !activity_.frozen(pairs_.partner[q]);
      layout_.swept[i] = swept;
    }
  });
  // A ghost's row as its owner sweeps it: the owner holds all its partners.
  if (distributed()) copy_to_ghosts(decomposition_, layout_.swept);
  for_each_block(threads, [&](int t) {
    for (std::uint32_t b = t; b < blocks_.count(); b += threads) lay_out_block(b);
  });
}

// A row is swept when its grain moves or it pairs a frozen grain with a moving one; a block is
// dormant when none of its rows is swept and no swept row reaches one of its grains (so no
// share of force is added to them).
void Engine::lay_out_block(std::uint32_t b) {
  ActivityLayout::Block& out = layout_.blocks[b];
  out.segments.clear();
  out.frontier.clear();
  bool reached = false;
  for (std::uint32_t i = blocks_.begin(b); i < blocks_.end(b); ++i) {
    const bool swept = layout_.swept[i];
    if (!activity_.frozen(i) && owns(i)) {  // a ghost's frontier is its owner's to watch
      bool by_frozen = false;
      for_each_neighbor(i, [&](std::uint32_t n) { by_frozen |= activity_.frozen(n); });
      if (by_frozen) out.frontier.push_back(i);
    } else if (!reached) {
      for (std::uint32_t q = layout_.in_start[i]; q < layout_.in_start[i + 1] && !reached; ++q)
        reached = layout_.swept[layout_.owner_of[q]];
    }
    reached |= swept;
    const std::uint32_t first = pairs_.row_start[i], last = pairs_.row_start[i + 1];
    if (!swept || first == last) continue;
    if (!out.segments.empty() && out.segments.back().end == first)
      out.segments.back().end = last;  // the row before was swept too: one range
    else
      out.segments.push_back({first, last});
  }
  out.dormant = !reached;
}

}  // namespace gdrag::dem
