// Velocity Verlet for translation and rotation (forces at x(n+1) and v(n+½), as LIGGGHTS'
// nve/sphere); large particles' orientation follows q(n+1) = exp(½ ω dt) q(n), ω in the lab
// frame. Within run(n) a step's closing half kick of the grains is merged into the next step's
// opening one (one pass over the grains, the same arithmetic).
#include <algorithm>
#include <cmath>

#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/threads.hpp"

namespace gdrag::dem {

template <class Body>
void Engine::for_grain_blocks(Body&& body) {
  if (blocks_.threads() != threads_for(grain_count_)) balance_threads();
  blocks_.for_each_run(std::forward<Body>(body));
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
  if (!activity_.awake[k] && !activity_.touched[k]) return;
  if (activity_.frozen(k)) {  // held where it is; its moving neighbors' shares are dropped
    activity_.touched[k] = 0;
    return;
  }
  kick_one(k);
  activity_.awake[k] = !settings_.skip_resting || activity_.touched[k] ||
                       p_.velocity[k] != Vec3::Zero() || p_.angular_velocity[k] != Vec3::Zero();
  activity_.touched[k] = 0;
}

// The opening half of velocity Verlet: v(n+½) = v(n) + dt/2 a(n), x(n+1) = x(n) + dt v(n+½),
// after the grains' closing kick of the step before when it is still due (the same arithmetic
// as two passes, in one). Keeps track of how far grains have moved since the last rebuild and
// of how fast they go.
void Engine::kick_and_drift(bool close_grains) {
  const auto [farthest, fastest] = drift_owned_grains(close_grains, owned_end(), owned_end());
  bounds_.record_drift({farthest}, {fastest});
}

std::pair<double, double> Engine::drift_owned_grains(bool close_grains, std::uint32_t skip_begin,
                                                     std::uint32_t skip_end) {
  const int threads = threads_for(grain_count_);
  std::vector<double> farthest(threads, 0.0), fastest(threads, 0.0);  // squared, per thread
  for_grain_blocks([&](int thread, std::uint32_t b) {
    // A dormant block holds frozen grains that no pair has touched: nothing of theirs changes.
    if (layout_.is_dormant(b)) return;
    // Ghosts (spread over ranks) move with their owners' updates, not here.
    const std::uint32_t begin = std::max(blocks_.begin(b), owned_begin());
    const std::uint32_t end = std::min(blocks_.end(b), owned_end());
    for (const auto [from, to] :
         {std::pair{begin, std::min(end, skip_begin)}, std::pair{std::max(begin, skip_end), end}})
      if (from < to) drift_grains(from, to, close_grains, farthest[thread], fastest[thread]);
  });
  return {*std::max_element(farthest.begin(), farthest.end()),
          *std::max_element(fastest.begin(), fastest.end())};
}

void Engine::drift_grains(std::uint32_t begin, std::uint32_t end, bool close_grains,
                          double& farthest_squared, double& fastest_squared) {
  const double dt = settings_.dt;
  const Vec3* const at_build = bounds_.position_at_build.data();
  // Locals: a store through a reference would alias the arrays.
  double far = farthest_squared, fast = fastest_squared;
  for (std::uint32_t k = begin; k < end; ++k) {
    if (close_grains) close_grain(k);
    // At rest with no force (its force is 0), or frozen: nothing changes.
    if (activity_.awake[k] != GrainActivity::kAwake) continue;
    kick_one(k);
    p_.position[k] += dt * p_.velocity[k];
    far = std::max(far, (p_.position[k] - at_build[k]).squaredNorm());
    fast = std::max(fast, p_.velocity[k].squaredNorm());
  }
  farthest_squared = far;
  fastest_squared = fast;
}

void Engine::drift_large() {
  const double dt = settings_.dt;
  for (std::size_t k = grain_count_; k < p_.size(); ++k) {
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

void Engine::reset_large_forces() {
  for (std::size_t k = grain_count_; k < p_.size(); ++k) {
    p_.force[k] = p_.mass[k] * settings_.gravity;
    p_.torque[k].setZero();
  }
}

void Engine::kick_grains() {
  for_grain_blocks([&](int, std::uint32_t b) {
    const std::uint32_t end = std::min(blocks_.end(b), owned_end());
    for (std::uint32_t k = std::max(blocks_.begin(b), owned_begin()); k < end; ++k) close_grain(k);
  });
}

void Engine::kick_large() {
  for (std::size_t k = grain_count_; k < p_.size(); ++k) kick_one(k);
}

}  // namespace gdrag::dem
