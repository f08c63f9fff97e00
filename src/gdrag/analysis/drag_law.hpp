#pragma once
// The paper's empirical drag law for a projectile moving down into a bed,
//     m v̇ = m g − γ v² − κ z     (v downward speed, z depth of the leading point),
// its exact solution for v²(z) and its motion in time. Everything that needs the model (the fit,
// the prediction, the synthetic trajectories) evaluates it here.
#include <cmath>
#include <optional>
#include <vector>

namespace gdrag::analysis {

struct DragLaw {
  double mass = 0.0;     // kg
  double gamma = 0.0;    // inertial drag coefficient, kg/m
  double kappa = 0.0;    // depth-proportional ("hydrostatic") drag, N/m
  double gravity = 0.0;  // m/s², pulling the projectile down
};

// v²(z) for v(entry_depth) = entry_speed. With u = v², (m/2) du/dz = m g − γ u − κ z is linear:
//     u(z) = c0 + c1 z + (v0² − c0 − c1 z0) exp(−2γ (z − z0) / m),
//     c1 = −κ/γ,  c0 = m g/γ + m κ/(2γ²).
// At g = κ = 0 this is v = v0 exp(−γ (z − z0)/m). Templated so that Ceres can differentiate it.
template <class T>
T drag_speed_squared(const T& depth, double entry_depth, const T& entry_speed, const T& gamma,
                     const T& kappa, double mass, double gravity) {
  using std::exp;
  const T slope = -kappa / gamma;
  const T level = mass * gravity / gamma + mass * kappa / (2.0 * gamma * gamma);
  const T steady_at_entry = level + slope * entry_depth;
  return level + slope * depth +
         (entry_speed * entry_speed - steady_at_entry) *
             exp(-2.0 * gamma / mass * (depth - entry_depth));
}

// The model's speed at `depth`: √u, or 0 beyond the depth where it stops.
double drag_speed(const DragLaw& law, double entry_speed, double entry_depth, double depth);

// Downward acceleration g − γv²/m − κz/m.
double drag_acceleration(const DragLaw& law, double depth, double speed);

// Depth where v²(z) first reaches 0, or none: without κ the projectile never stops (at g = 0 it
// slows exponentially, at g > 0 it tends to the terminal speed √(m g/γ)).
std::optional<double> stopping_depth(const DragLaw& law, double entry_speed, double entry_depth);

struct MotionSample {
  double time = 0.0;          // s since entry
  double depth = 0.0;         // m
  double speed = 0.0;         // m/s, downward
  double acceleration = 0.0;  // m/s², downward
};

struct DragMotion {
  std::vector<MotionSample> samples;  // every `interval` from t = 0, while moving
  std::optional<double> stop_time;    // when v reached 0 (it then rests: κz ≥ m g there)
  std::optional<double> stop_depth;
};

// Integrates the law in time from (entry_depth, entry_speed) with classical Runge–Kutta (16 steps
// per interval, so the error is far below any measurement) until it stops, passes `max_depth`
// or `max_time`. The stop is located to 1e-12 of an interval by bisection.
DragMotion integrate_drag_motion(const DragLaw& law, double entry_speed, double entry_depth,
                                 double interval, double max_time, double max_depth);

}  // namespace gdrag::analysis
