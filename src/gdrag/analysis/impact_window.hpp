#pragma once
// From a trajectory to the part of it the drag law describes: the vertical motion (downward
// speed, drag force of the bed), the impact onset and the analysis window (onset to rest, or to
// d/2 above the floor).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gdrag/io/trajectory.hpp"

namespace gdrag::analysis {

enum class ForceSource { force_column, acceleration_column, velocity_derivative };
const char* to_string(ForceSource source);

struct VerticalMotion {
  std::vector<double> time;        // s
  std::vector<double> height;      // z of the centre, m (z up)
  std::vector<double> speed;       // downward speed, m/s: −vz, or −dz/dt without a vz column
  std::vector<double> drag_force;  // upward force of the bed, N: fz, m (az + g) or m (dvz/dt + g)
  ForceSource force_source = ForceSource::velocity_derivative;
  double mass = 0.0;  // kg
};

// Central differences where a column is missing (one-sided at the ends).
VerticalMotion vertical_motion(const io::Trajectory& trajectory, double mass, double gravity);

struct OnsetOptions {
  std::optional<double> time;     // given onset (s): skips detection
  double threshold_sigmas = 5.0;  // departure that counts, in units of the free-flight noise
  std::size_t sustain = 3;        // samples in a row beyond the threshold
};

struct Onset {
  std::size_t index = 0;
  double time = 0.0;
  std::string method;      // "contact", "acceleration", "velocity" or "given"
  double noise = 0.0;      // free-flight noise of the signal (m/s² or m/s)
  double threshold = 0.0;  // the departure that counted (contact: the most force taken as none)
};

// z = 0 where the drag first shows. A force column that starts at zero (a simulation's contact
// force) gives the first sample with a force no free flight can give ("contact": beyond the
// round-off of subtracting m g, 16 ε |m g|; an exact zero at g = 0). Otherwise, with a force or
// acceleration column, where the drag
// deceleration (az + g; 0 in free flight) first exceeds the threshold for `sustain` samples, then
// back to the last sample within 2σ of free flight; without one, the same on the speed deficit
// against free flight (v0 + g t − v), whose level is fixed by the first samples. The noise comes
// from successive differences of the first 5 % of samples (at least 8). UserError when there is
// no such departure: the projectile never reaches the bed.
Onset detect_onset(const VerticalMotion& motion, double gravity, const OnsetOptions& options,
                   const std::string& source);

struct WindowOptions {
  double skip_time = 0.0;                      // s after onset left out of the fit
  std::optional<double> depth_min, depth_max;  // m, keep only depths inside
  double rest_fraction = 0.01;  // "at rest" below this fraction of the entry speed (or 3σ noise)
  std::size_t min_points = 10;
};

struct AnalysisWindow {
  std::vector<double> depth;    // leading-point depth of every sample, m (negative above the bed)
  std::string depth_reference;  // "surface_z" (sidecar/option) or "onset"
  std::size_t first = 0;        // samples [first, last] are analysed (after depth filtering:
  std::size_t last = 0;         // `indices`)
  std::vector<std::size_t> indices;
  std::string end_reason;  // "rest", "floor" or "end of record"
};

// depth = surface_z − (z − d/2): the depth of the projectile's leading point, so that both
// references put the contact at depth 0. Without surface_z, the surface is the onset height.
AnalysisWindow select_window(const VerticalMotion& motion, const Onset& onset, double diameter,
                             std::optional<double> surface_z, std::optional<double> floor_z,
                             const WindowOptions& options, const std::string& source);

}  // namespace gdrag::analysis
