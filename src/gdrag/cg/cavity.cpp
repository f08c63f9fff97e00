#include "gdrag/cg/cavity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"

namespace gdrag::cg {
namespace {

// Neighboring levels see overlapping kernels, so their radii are not independent: the fit's
// standard errors are inflated by √(ℓ/h), ℓ = 2√π w the correlation length of Gaussian-smoothed
// noise (the integral of its autocorrelation, a Gaussian of standard deviation √2 w).
double correlation_inflation(double width, double spacing) {
  const double correlation_length = 2.0 * std::sqrt(std::numbers::pi) * width;
  return std::sqrt(std::max(1.0, correlation_length / spacing));
}

std::size_t the_projectile(const io::Snapshot& snapshot) {
  std::size_t found = snapshot.kinds.size(), count = 0;
  for (std::size_t k = 0; k < snapshot.kinds.size(); ++k)
    if (snapshot.kinds[k] == io::ParticleKind::projectile) {
      found = k;
      ++count;
    }
  if (count != 1)
    fail(
        "the cavity is measured behind the projectile, and the snapshot has {} particles of "
        "kind projectile (expected one)",
        count);
  return found;
}

// φ along one level, from the axis outward.
std::vector<double> level_profile(const Fields& fields, std::size_t level) {
  const std::size_t nr = fields.grid.counts[0];
  return {fields.volume_fraction.begin() + level * nr,
          fields.volume_fraction.begin() + (level + 1) * nr};
}

// The highest level where at least a quarter of the nodes reach the threshold: robust against
// a wide cavity at the surface (which can take most of a level's radius) and against stray
// grains (an isolated grain's ring average stays far below any threshold).
double find_surface(const Fields& fields, double threshold) {
  const Grid& grid = fields.grid;
  for (std::size_t level = grid.counts[2]; level-- > 0;) {
    const std::vector<double> phi = level_profile(fields, level);
    const auto dense =
        std::count_if(phi.begin(), phi.end(), [&](double v) { return v >= threshold; });
    if (4 * static_cast<std::size_t>(dense) >= phi.size())
      return grid.origin.z() + grid.spacing * level;
  }
  fail("no level of the bed reaches the cavity threshold φ = {} (is the threshold too high?)",
       threshold);
}

ConeFit fit_cone(const std::vector<CavityBoundaryPoint>& boundary, double inflation) {
  ConeFit fit;
  std::vector<const CavityBoundaryPoint*> used;
  for (const auto& point : boundary)
    if (point.fitted) used.push_back(&point);
  fit.levels = used.size();
  if (used.size() < 3) {
    fit.problem = fmt::format(
        "only {} levels with an open cavity in the fit range (the cavity "
        "has closed, or the range is too short)",
        used.size());
    return fit;
  }
  const double n = static_cast<double>(used.size());
  double z_mean = 0.0, r_mean = 0.0;
  for (const auto* p : used) {
    z_mean += p->z / n;
    r_mean += p->r / n;
  }
  double szz = 0.0, szr = 0.0;
  for (const auto* p : used) {
    szz += (p->z - z_mean) * (p->z - z_mean);
    szr += (p->z - z_mean) * (p->r - r_mean);
  }
  const double slope = szr / szz;
  double residuals2 = 0.0;
  for (const auto* p : used) {
    const double residual = p->r - r_mean - slope * (p->z - z_mean);
    residuals2 += residual * residual;
  }
  fit.z_from = used.front()->z;
  fit.z_to = used.back()->z;
  fit.rms_residual = std::sqrt(residuals2 / n);
  if (!(slope > 0.0)) {
    fit.problem =
        fmt::format("the cavity does not widen behind the projectile (slope {:.3g})", slope);
    return fit;
  }
  const double variance = residuals2 / (n - 2.0) * inflation * inflation;
  const double slope_error = std::sqrt(variance / szz);
  fit.valid = true;
  fit.tan_half_angle = slope;
  fit.tan_half_angle_error = slope_error;
  fit.opening_angle = 2.0 * std::atan(slope);
  fit.opening_angle_error = 2.0 * slope_error / (1.0 + slope * slope);
  // R = R̄ + B (z − z̄) meets the axis at z̄ − R̄/B; R̄ and B are uncorrelated.
  fit.apex_z = z_mean - r_mean / slope;
  fit.apex_z_error =
      std::sqrt(variance / n / (slope * slope) +
                r_mean * r_mean * slope_error * slope_error / (slope * slope * slope * slope));
  return fit;
}

}  // namespace

Cavity measure_cavity(const io::Snapshot& snapshot, const CavityOptions& options) {
  if (!(options.threshold > 0.0 && options.threshold < 1.0))
    fail("the cavity threshold is a volume fraction between 0 and 1, got {}", options.threshold);
  const std::size_t projectile = the_projectile(snapshot);
  Cavity cavity;
  cavity.time = snapshot.time;
  cavity.threshold = options.threshold;
  cavity.projectile_position = snapshot.positions[projectile];
  cavity.projectile_velocity = snapshot.velocities[projectile];
  cavity.projectile_radius = snapshot.radii[projectile];
  const Vec3& centre = cavity.projectile_position;

  const double width = options.width.value_or(default_width(snapshot));
  CoarseGrainingOptions grains{width, false, false};
  const ParticleBounds bounds = particle_bounds(snapshot, grains, centre.x(), centre.y());
  const Grid grid = Grid::axisymmetric(centre.x(), centre.y(),
                                       options.r_max.value_or(bounds.largest_axis_distance),
                                       bounds.lower.z(), bounds.upper.z(), options.spacing);
  cavity.fields = coarse_grain(snapshot, grid, grains);
  cavity.surface_z = options.surface_z.value_or(find_surface(cavity.fields, options.threshold));

  const double fit_from = centre.z() + options.fit_start.value_or(cavity.projectile_radius);
  const double fit_to =
      cavity.surface_z - options.fit_margin.value_or(4.0 * mean_grain_radius(snapshot));
  for (std::size_t level = 0; level < grid.counts[2]; ++level) {
    const double z = grid.origin.z() + grid.spacing * level;
    if (z <= centre.z() || z > cavity.surface_z) continue;
    const std::vector<double> phi = level_profile(cavity.fields, level);
    if (phi.front() >= options.threshold) continue;  // grains on the axis: no cavity here
    const auto wall = std::find_if(phi.begin(), phi.end(),
                                   [&](double value) { return value >= options.threshold; });
    if (wall == phi.end()) continue;
    const std::size_t i = static_cast<std::size_t>(wall - phi.begin());
    const double fraction = (options.threshold - phi[i - 1]) / (phi[i] - phi[i - 1]);
    const double r = grid.origin.x() + grid.spacing * (static_cast<double>(i - 1) + fraction);
    cavity.boundary.push_back({z, r, z >= fit_from && z <= fit_to});
  }
  cavity.cone = fit_cone(cavity.boundary, correlation_inflation(width, options.spacing));
  return cavity;
}

std::vector<FrontSpeed> front_speeds(const std::vector<Cavity>& series) {
  std::vector<const Cavity*> ordered;
  for (const Cavity& cavity : series) ordered.push_back(&cavity);
  std::sort(ordered.begin(), ordered.end(),
            [](const Cavity* a, const Cavity* b) { return a->time < b->time; });
  std::vector<FrontSpeed> speeds;
  for (std::size_t k = 0; k + 1 < ordered.size(); ++k) {
    const Cavity& before = *ordered[k];
    const Cavity& after = *ordered[k + 1];
    const double dt = after.time - before.time;
    if (!(dt > 0.0)) continue;
    FrontSpeed speed;
    speed.time = 0.5 * (before.time + after.time);
    speed.projectile_speed =
        std::abs(after.projectile_position.z() - before.projectile_position.z()) / dt;
    const double h = before.fields.grid.spacing;
    double growth = 0.0;
    for (const auto& p : before.boundary) {
      if (!p.fitted) continue;
      for (const auto& q : after.boundary)
        if (q.fitted && std::lround(q.z / h) == std::lround(p.z / h)) {
          growth += (q.r - p.r) / dt;
          ++speed.levels;
        }
    }
    if (speed.levels == 0 || !(speed.projectile_speed > 0.0)) continue;
    speed.front_speed = growth / static_cast<double>(speed.levels);
    speed.ratio = speed.front_speed / speed.projectile_speed;
    speeds.push_back(speed);
  }
  return speeds;
}

io::Json to_json(const Cavity& cavity) {
  io::Json json;
  json["time"] = cavity.time;
  json["projectile_position"] = {cavity.projectile_position.x(), cavity.projectile_position.y(),
                                 cavity.projectile_position.z()};
  json["projectile_velocity"] = {cavity.projectile_velocity.x(), cavity.projectile_velocity.y(),
                                 cavity.projectile_velocity.z()};
  json["projectile_radius"] = cavity.projectile_radius;
  json["surface_z"] = cavity.surface_z;
  json["threshold"] = cavity.threshold;
  const ConeFit& cone = cavity.cone;
  io::Json fit;
  fit["valid"] = cone.valid;
  if (!cone.valid) fit["problem"] = cone.problem;
  fit["levels"] = cone.levels;
  fit["z_from"] = cone.z_from;
  fit["z_to"] = cone.z_to;
  if (cone.valid) {
    fit["opening_angle_deg"] = cone.opening_angle * 180.0 / std::numbers::pi;
    fit["opening_angle_error_deg"] = cone.opening_angle_error * 180.0 / std::numbers::pi;
    fit["tan_half_angle"] = cone.tan_half_angle;
    fit["tan_half_angle_error"] = cone.tan_half_angle_error;
    fit["apex_z"] = cone.apex_z;
    fit["apex_z_error"] = cone.apex_z_error;
    fit["rms_residual"] = cone.rms_residual;
  }
  json["cone"] = fit;
  io::Json boundary = io::Json::array();
  for (const auto& p : cavity.boundary) boundary.push_back({p.z, p.r, p.fitted});
  json["boundary_z_r_fitted"] = boundary;
  return json;
}

io::Json to_json(const FrontSpeed& speed) {
  return {{"time", speed.time},
          {"projectile_speed", speed.projectile_speed},
          {"front_speed", speed.front_speed},
          {"ratio", speed.ratio},
          {"levels", speed.levels}};
}

}  // namespace gdrag::cg
