#include "gdrag/analysis/drag_law.hpp"

#include <algorithm>

namespace gdrag::analysis {
namespace {

struct State {
  double depth;
  double speed;
};

State rk4_step(const DragLaw& law, State s, double h) {
  auto derivative = [&](const State& x) {
    return State{x.speed, drag_acceleration(law, x.depth, x.speed)};
  };
  const State k1 = derivative(s);
  const State k2 = derivative({s.depth + 0.5 * h * k1.depth, s.speed + 0.5 * h * k1.speed});
  const State k3 = derivative({s.depth + 0.5 * h * k2.depth, s.speed + 0.5 * h * k2.speed});
  const State k4 = derivative({s.depth + h * k3.depth, s.speed + h * k3.speed});
  return {s.depth + h / 6.0 * (k1.depth + 2.0 * k2.depth + 2.0 * k3.depth + k4.depth),
          s.speed + h / 6.0 * (k1.speed + 2.0 * k2.speed + 2.0 * k3.speed + k4.speed)};
}

}  // namespace

double drag_speed(const DragLaw& law, double entry_speed, double entry_depth, double depth) {
  const double u = drag_speed_squared(depth, entry_depth, entry_speed, law.gamma, law.kappa,
                                      law.mass, law.gravity);
  return u > 0.0 ? std::sqrt(u) : 0.0;
}

double drag_acceleration(const DragLaw& law, double depth, double speed) {
  return law.gravity - (law.gamma * speed * speed + law.kappa * depth) / law.mass;
}

std::optional<double> stopping_depth(const DragLaw& law, double entry_speed, double entry_depth) {
  if (law.kappa <= 0.0) return std::nullopt;
  auto u = [&](double z) {
    return drag_speed_squared(z, entry_depth, entry_speed, law.gamma, law.kappa, law.mass,
                              law.gravity);
  };
  // u falls to its linear asymptote within a few m/(2γ); step finely enough not to jump a root.
  const double step = std::min(law.mass / (2.0 * law.gamma),
                               entry_speed * entry_speed * law.mass / (law.kappa + 1e-300)) /
                      64.0;
  double lo = entry_depth;
  double hi = entry_depth + step;
  while (u(hi) > 0.0) {
    lo = hi;
    hi += step;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (u(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

DragMotion integrate_drag_motion(const DragLaw& law, double entry_speed, double entry_depth,
                                 double interval, double max_time, double max_depth) {
  constexpr int kSubsteps = 16;
  const double h = interval / kSubsteps;
  DragMotion motion;
  State state{entry_depth, entry_speed};
  double time = 0.0;
  auto record = [&](double t, const State& s) {
    motion.samples.push_back({t, s.depth, s.speed, drag_acceleration(law, s.depth, s.speed)});
  };
  record(time, state);
  for (std::size_t k = 1; time < max_time && state.depth < max_depth; ++k) {
    for (int i = 0; i < kSubsteps; ++i) {
      const State next = rk4_step(law, state, h);
      if (next.speed <= 0.0) {
        double lo = 0.0, hi = h;  // step lengths that keep v > 0, make it ≤ 0
        for (int j = 0; j < 60; ++j) {
          const double mid = 0.5 * (lo + hi);
          (rk4_step(law, state, mid).speed > 0.0 ? lo : hi) = mid;
        }
        motion.stop_time = time + i * h + hi;
        motion.stop_depth = rk4_step(law, state, hi).depth;
        return motion;
      }
      state = next;
    }
    time = static_cast<double>(k) * interval;
    record(time, state);
  }
  return motion;
}

}  // namespace gdrag::analysis
