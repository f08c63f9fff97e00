// Adaptive activity: which grains freeze, when they wake, and where the pair pass then works
// (see grain_activity.hpp). Everything here is a function of the engine's state alone, taken
// in grain order, so the result is the same on any number of threads and after a resume.
#include <algorithm>

#include "gdrag/core/error.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {

void Engine::set_activity(const ActivitySettings& activity) {
  if (activity.adaptive()) {
    if (!(activity.quiet_speed > 0))
      fail("adaptive activity needs a quiet speed > 0 (got {} m/s)", activity.quiet_speed);
    if (activity.interval == 0) fail("adaptive activity needs an interval of at least one step");
  }
  settings_.activity = activity;
  classified_ = false;
  if (!activity.adaptive()) {
    for (std::uint32_t k = 0; k < grain_count_; ++k)
      if (activity_.frozen(k)) wake(k);
    frozen_grains_ = 0;
    layout_.clear();
  }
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

bool Engine::activity_due() const {
  if (!classified_ || steps_ - classified_at_ >= settings_.activity.interval) return true;
  for (std::uint32_t k : layout_.frontier)
    if (faster_than_quiet(k)) return true;
  for (const LargeList& list : large_lists_)
    for (std::uint32_t j : list.grain)
      if (activity_.frozen(j)) return true;
  return false;
}

void Engine::update_activity() {
  if (settings_.activity.adaptive() && activity_due()) classify_activity();
}

// Mobile: faster than the quiet speed, or in a large particle's list. The marks spread over the
// pair list, a layer of neighbors at a time; what stays unmarked freezes, and a frozen grain
// that is marked wakes.
void Engine::classify_activity() {
  ++classifications_;
  classified_ = true;
  classified_at_ = steps_;
  std::vector<std::uint8_t> marked(grain_count_, 0);
  for (std::uint32_t k = 0; k < grain_count_; ++k)
    marked[k] = !activity_.frozen(k) && faster_than_quiet(k);
  for (const LargeList& list : large_lists_)
    for (std::uint32_t j : list.grain) marked[j] = 1;
  std::vector<std::uint8_t> spread;
  for (std::uint32_t layer = 0; layer < settings_.activity.buffer_layers; ++layer) {
    spread = marked;
    for (std::uint32_t i = 0; i < grain_count_; ++i)
      for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
        const std::uint32_t j = pairs_.partner[q];
        spread[j] |= marked[i];
        spread[i] |= marked[j];
      }
    std::swap(marked, spread);
  }
  for (std::uint32_t k = 0; k < grain_count_; ++k) {
    if (marked[k] && activity_.frozen(k))
      wake(k);
    else if (!marked[k] && !activity_.frozen(k))
      freeze(k);
  }
  frozen_grains_ = activity_.frozen_count();
  lay_out_activity();
}

// A row is swept when its grain moves or it pairs a frozen grain with a moving one; a block is
// dormant when none of its rows is swept and no swept pair reaches one of its grains (so no
// share of force is added to them).
void Engine::lay_out_activity() {
  layout_.clear();
  if (!settings_.activity.adaptive()) return;
  std::vector<std::uint8_t> live(grain_count_, 0), reached(grain_count_, 0);
  for (std::uint32_t i = 0; i < grain_count_; ++i) {
    const bool frozen_i = activity_.frozen(i);
    live[i] |= !frozen_i;
    for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q) {
      const std::uint32_t j = pairs_.partner[q];
      if (frozen_i == activity_.frozen(j)) continue;
      live[i] = 1;
      layout_.frontier.push_back(frozen_i ? j : i);
    }
    if (live[i])
      for (std::uint32_t q = pairs_.row_start[i]; q < pairs_.row_start[i + 1]; ++q)
        reached[pairs_.partner[q]] = 1;
  }
  std::sort(layout_.frontier.begin(), layout_.frontier.end());
  layout_.frontier.erase(std::unique(layout_.frontier.begin(), layout_.frontier.end()),
                         layout_.frontier.end());
  const std::uint32_t blocks = blocks_.count();
  layout_.segment_start.assign(1, 0);
  layout_.dormant.assign(blocks, 0);
  for (std::uint32_t b = 0; b < blocks; ++b) {
    bool touched = false;
    for (std::uint32_t i = blocks_.begin(b); i < blocks_.end(b); ++i) {
      touched |= live[i] | reached[i];
      if (!live[i] || pairs_.row_start[i] == pairs_.row_start[i + 1]) continue;
      const std::uint32_t first = pairs_.row_start[i], last = pairs_.row_start[i + 1];
      if (layout_.segments.size() > layout_.segment_start.back() &&
          layout_.segments.back().end == first)
        layout_.segments.back().end = last;  // the row before was swept too: one range
      else
        layout_.segments.push_back({first, last});
    }
    layout_.segment_start.push_back(static_cast<std::uint32_t>(layout_.segments.size()));
    layout_.dormant[b] = !touched;
  }
}

}  // namespace gdrag::dem
