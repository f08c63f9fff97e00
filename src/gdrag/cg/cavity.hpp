#pragma once
// The cavity behind a projectile and the cone fitted to it (the paper's Fig. 4 insets: at g = 0
// the cavity stays open as a cone of opening angle α, with front speed v_f / v = tan(α/2)).
//
// Method: the grains' volume fraction φ on an (r, z) grid about the vertical axis through the
// projectile's centre; at each level z above the projectile (it moves down, −z) the cavity's
// radius R(z) is where φ, scanned outward from the axis, first reaches `threshold` (linear
// interpolation between nodes). Levels from `fit_start` above the projectile's centre to
// `fit_margin` below the bed surface are fitted with the line R = (z − z_apex) tan(α/2).
#include <optional>
#include <string>
#include <vector>

#include "gdrag/cg/fields.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/io/snapshot.hpp"

namespace gdrag::cg {

struct CavityOptions {
  std::optional<double> width;       // kernel width w, m; default default_width(snapshot)
  double spacing = 1e-3;             // (r, z) grid spacing, m
  double threshold = 0.3;            // φ below it is cavity (assumed: half the bed's φ ≈ 0.6)
  std::optional<double> fit_start;   // above the projectile's centre; default its radius
  std::optional<double> fit_margin;  // below the surface; default two mean grain diameters
  std::optional<double> surface_z;   // default: found from φ (see measure_cavity)
  std::optional<double> r_max;       // grid radius; default: the bed's reach
};

struct ConeFit {
  bool valid = false;
  std::string problem;  // why there is no fit, when !valid
  std::size_t levels = 0;
  double z_from = 0.0, z_to = 0.0;  // the fitted levels' range
  double apex_z = 0.0, apex_z_error = 0.0;
  double tan_half_angle = 0.0, tan_half_angle_error = 0.0;
  double opening_angle = 0.0, opening_angle_error = 0.0;  // α and its standard error, radians
  double rms_residual = 0.0;                              // of R, m
};

struct CavityBoundaryPoint {
  double z = 0.0, r = 0.0;
  bool fitted = false;
};

struct Cavity {
  double time = 0.0;
  Vec3 projectile_position = Vec3::Zero();
  Vec3 projectile_velocity = Vec3::Zero();
  double projectile_radius = 0.0;
  double surface_z = 0.0;
  double threshold = 0.0;
  std::vector<CavityBoundaryPoint> boundary;  // one per level with a cavity, bottom up
  ConeFit cone;
  Fields fields;  // the axisymmetric fields it was measured on
};

// Coarse-grains `snapshot` about its projectile (exactly one particle of kind projectile) and
// measures the cavity. Without `surface_z` the surface is the highest level where a quarter of the
// nodes reach the threshold. A cavity that has closed gives cone.valid = false, not an error.
Cavity measure_cavity(const io::Snapshot& snapshot, const CavityOptions& options);

// The speed of the cavity's wall at fixed height against the projectile's, between consecutive
// snapshots: v_f = mean over shared fitted levels of ΔR/Δt, v = |Δz_projectile|/Δt. In a steady
// cone v_f / v = tan(α/2).
struct FrontSpeed {
  double time = 0.0;  // midpoint of the interval
  double projectile_speed = 0.0, front_speed = 0.0, ratio = 0.0;
  std::size_t levels = 0;
};
std::vector<FrontSpeed> front_speeds(const std::vector<Cavity>& series);

io::Json to_json(const Cavity& cavity);
io::Json to_json(const FrontSpeed& speed);

}  // namespace gdrag::cg
