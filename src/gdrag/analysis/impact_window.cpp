#include "gdrag/analysis/impact_window.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gdrag/analysis/statistics.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::analysis {
namespace {

std::vector<double> derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = y.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == n ? n - 1 : i + 1;
    d[i] = (y[b] - y[a]) / (t[b] - t[a]);
  }
  return d;
}

std::size_t reference_count(std::size_t n) {
  return std::max<std::size_t>(8, n / 20);
}

// The largest force a simulation's contact column holds without a contact. The engine gives the
// contact force as the total force less m g (Engine::contact_force_on), and the total starts
// from m g computed in another order, so a projectile in free flight carries the difference of
// two roundings of m g: at most a few units in the last place of |m g|, that is a few ε |m g|
// (1.6e-18 N at 1 g for 15.7 g, below ε |m g| = 3.4e-17 N). 16 ε |m g| leaves room for any
// order of those sums and is still 13 orders of magnitude below the first contact's force
// (≈ 0.02 N in the committed runs); at g = 0 it is 0, and only an exact zero means no contact.
double contact_round_off(double mass, double gravity) {
  return 16.0 * std::numeric_limits<double>::epsilon() * std::abs(mass * gravity);
}

}  // namespace

const char* to_string(ForceSource source) {
  switch (source) {
    case ForceSource::force_column:
      return "force column";
    case ForceSource::acceleration_column:
      return "acceleration column";
    case ForceSource::velocity_derivative:
      return "velocity derivative";
  }
  return "?";
}

VerticalMotion vertical_motion(const io::Trajectory& trajectory, double mass, double gravity) {
  VerticalMotion motion;
  motion.mass = mass;
  std::vector<double> vz, az, fz;
  for (const io::TrajectorySample& s : trajectory.samples) {
    motion.time.push_back(s.time);
    motion.height.push_back(s.position.z());
    vz.push_back(s.velocity.z());
    az.push_back(s.acceleration.z());
    fz.push_back(s.force.z());
  }
  if (!trajectory.fields.velocity) vz = derivative(motion.time, motion.height);
  for (double v : vz) motion.speed.push_back(-v);
  if (trajectory.fields.force) {
    motion.force_source = ForceSource::force_column;
    motion.drag_force = fz;
    return motion;
  }
  motion.force_source = trajectory.fields.acceleration ? ForceSource::acceleration_column
                                                       : ForceSource::velocity_derivative;
  if (!trajectory.fields.acceleration) az = derivative(motion.time, vz);
  for (double a : az) motion.drag_force.push_back(mass * (a + gravity));
  return motion;
}

Onset detect_onset(const VerticalMotion& motion, double gravity, const OnsetOptions& options,
                   const std::string& source) {
  const std::size_t n = motion.time.size();
  Onset onset;
  if (options.time) {
    const auto it = std::lower_bound(motion.time.begin(), motion.time.end(), *options.time);
    if (it == motion.time.end())
      fail("{}: --onset {} s is after the last sample ({} s)", source, *options.time,
           motion.time.back());
    onset.index = static_cast<std::size_t>(it - motion.time.begin());
    onset.time = *it;
    onset.method = "given";
    return onset;
  }
  // A simulation's contact force is zero until the first grain touches: that sample is the
  // onset, whatever the flow's noise after it (a light bed's drag can stay below 5σ of the
  // collisions' spikes). A measured force is never zero, and goes to the test below.
  if (motion.force_source == ForceSource::force_column && n > 1) {
    const double no_contact = contact_round_off(motion.mass, gravity);
    const auto touched = [no_contact](double f) { return std::abs(f) > no_contact; };
    const auto touch = std::find_if(motion.drag_force.begin(), motion.drag_force.end(), touched);
    if (!touched(motion.drag_force[0]) && touch != motion.drag_force.end()) {
      onset.index = static_cast<std::size_t>(touch - motion.drag_force.begin());
      onset.time = motion.time[onset.index];
      onset.method = "contact";
      onset.threshold = no_contact;
      return onset;
    }
  }
  const std::size_t reference = std::min(reference_count(n), n);
  std::vector<double> signal(n);
  if (motion.force_source != ForceSource::velocity_derivative) {
    // Drag deceleration az + g: 0 in free flight whatever the gravity.
    onset.method = "acceleration";
    for (std::size_t i = 0; i < n; ++i) signal[i] = motion.drag_force[i] / motion.mass;
  } else {
    onset.method = "velocity";
    std::vector<double> level;
    for (std::size_t i = 0; i < reference; ++i)
      level.push_back(motion.speed[i] - gravity * (motion.time[i] - motion.time[0]));
    std::nth_element(level.begin(), level.begin() + static_cast<std::ptrdiff_t>(level.size() / 2),
                     level.end());
    const double free_flight = level[level.size() / 2];
    for (std::size_t i = 0; i < n; ++i)
      signal[i] = free_flight + gravity * (motion.time[i] - motion.time[0]) - motion.speed[i];
  }
  const std::vector<double> head(signal.begin(),
                                 signal.begin() + static_cast<std::ptrdiff_t>(reference));
  const double peak = *std::max_element(signal.begin(), signal.end());
  onset.noise = difference_noise(head);
  onset.threshold = std::max(options.threshold_sigmas * onset.noise, 1e-6 * std::abs(peak));
  std::size_t run = 0;
  for (std::size_t i = 0; i < n; ++i) {
    run = signal[i] > onset.threshold ? run + 1 : 0;
    if (run < options.sustain) continue;
    std::size_t first = i + 1 - run;
    while (first > 0 && signal[first - 1] > 2.0 * onset.noise) --first;
    onset.index = first;
    onset.time = motion.time[first];
    return onset;
  }
  fail(
      "{}: the projectile never reaches the bed: the {} never departs from free flight by more "
      "than {:.3g} ({}σ of its noise) for {} samples; give --onset if the impact is there",
      source, onset.method == "velocity" ? "speed" : "vertical acceleration", onset.threshold,
      options.threshold_sigmas, options.sustain);
}

AnalysisWindow select_window(const VerticalMotion& motion, const Onset& onset, double diameter,
                             std::optional<double> surface_z, std::optional<double> floor_z,
                             const WindowOptions& options, const std::string& source) {
  const std::size_t n = motion.time.size();
  const double radius = diameter / 2.0;
  AnalysisWindow window;
  window.depth_reference = surface_z ? "surface_z" : "onset";
  const double surface = surface_z ? *surface_z : motion.height[onset.index] - radius;
  for (double z : motion.height) window.depth.push_back(surface - (z - radius));

  const double start_time = onset.time + options.skip_time;
  std::size_t first = onset.index;
  while (first < n && motion.time[first] < start_time) ++first;
  if (first >= n)
    fail("{}: --skip-time {} s leaves no samples after the onset", source, options.skip_time);

  const std::vector<double> head(
      motion.speed.begin(), motion.speed.begin() + static_cast<std::ptrdiff_t>(onset.index + 1));
  const double rest_speed =
      std::max(options.rest_fraction * motion.speed[onset.index], 3.0 * difference_noise(head));
  window.end_reason = "end of record";
  std::size_t last = n - 1;
  for (std::size_t i = onset.index + 1; i < n; ++i) {
    if (floor_z && motion.height[i] <= *floor_z + diameter) {
      window.end_reason = "floor";
      last = i - 1;
      break;
    }
    if (motion.speed[i] <= rest_speed) {
      window.end_reason = "rest";
      last = i;
      break;
    }
  }
  window.first = first;
  window.last = std::max(first, last);
  for (std::size_t i = window.first; i <= window.last && last >= first; ++i) {
    const double z = window.depth[i];
    if (options.depth_min && z < *options.depth_min) continue;
    if (options.depth_max && z > *options.depth_max) continue;
    window.indices.push_back(i);
  }
  if (window.indices.size() < options.min_points)
    fail(
        "{}: too few points in the analysis window: {} between t = {:.6g} s and {:.6g} s (ends "
        "at {}), at least {} needed; widen --depth-range or --skip-time, or check --onset",
        source, window.indices.size(), motion.time[window.first], motion.time[window.last],
        window.end_reason, options.min_points);
  return window;
}

}  // namespace gdrag::analysis
