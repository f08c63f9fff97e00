#include "gdrag/cg/series.hpp"

#include <chrono>
#include <numbers>
#include <set>

#include "gdrag/cg/cavity_plot.hpp"
#include "gdrag/cg/field_output.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::cg {
namespace {

double total_mass(const io::Snapshot& snapshot, bool include_projectile) {
  double mass = 0.0;
  for (std::size_t k = 0; k < snapshot.masses.size(); ++k)
    if (include_projectile || snapshot.kinds[k] != io::ParticleKind::projectile)
      mass += snapshot.masses[k];
  return mass;
}

Grid series_grid(const io::Snapshot& first, const FieldSeriesOptions& options,
                 const CoarseGrainingOptions& cg, double spacing) {
  const ParticleBounds bounds = particle_bounds(first, cg, options.axis_x, options.axis_y);
  if (options.geometry == Geometry::cartesian)
    return Grid::cartesian(options.box_lower.value_or(bounds.lower),
                           options.box_upper.value_or(bounds.upper), spacing);
  const auto [z_lower, z_upper] =
      options.z_range.value_or(std::pair(bounds.lower.z(), bounds.upper.z()));
  return Grid::axisymmetric(options.axis_x, options.axis_y,
                            options.r_max.value_or(bounds.largest_axis_distance), z_lower, z_upper,
                            spacing);
}

}  // namespace

std::vector<std::filesystem::path> particle_files(const std::vector<std::filesystem::path>& files) {
  std::set<std::filesystem::path> listed(files.begin(), files.end());
  std::vector<std::filesystem::path> kept;
  for (const auto& file : files) {
    const std::string stem = file.stem().string();
    const bool is_contacts = file.extension() == ".vtp" && stem.ends_with("_contacts");
    if (is_contacts) {
      std::filesystem::path partner = file;
      partner.replace_filename(stem.substr(0, stem.size() - 9) + ".vtp");
      if (listed.contains(partner)) continue;
    }
    kept.push_back(file);
  }
  if (kept.empty()) fail("no snapshot files given");
  return kept;
}

FieldSeriesResult coarse_grain_series(const std::vector<std::filesystem::path>& files,
                                      const FieldSeriesOptions& options,
                                      const std::filesystem::path& out_dir) {
  const std::vector<std::filesystem::path> inputs = particle_files(files);
  io::ensure_directory(out_dir);
  FieldSeriesResult result;
  std::vector<std::pair<double, std::string>> frames;
  for (std::size_t n = 0; n < inputs.size(); ++n) {
    const io::Snapshot snapshot = io::read_snapshot(inputs[n], options.density);
    if (n == 0) {
      result.width = options.width.value_or(default_width(snapshot));
      result.spacing = options.spacing.value_or(result.width);
    }
    const CoarseGrainingOptions cg{result.width, options.include_projectile, true};
    if (n == 0) result.grid = series_grid(snapshot, options, cg, result.spacing);

    const auto start = std::chrono::steady_clock::now();
    const Fields fields = coarse_grain(snapshot, result.grid, cg);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string stem = inputs[n].stem().string();
    if (options.write_vti) write_fields_vti(out_dir / (stem + ".vti"), fields);
    if (options.write_csv) write_fields_csv(out_dir / (stem + ".csv"), fields);
    frames.emplace_back(snapshot.time, stem + ".vti");
    result.frames.push_back({inputs[n], snapshot.time, snapshot.positions.size(),
                             snapshot.contacts.size(), snapshot.has_masses,
                             total_mass(snapshot, options.include_projectile),
                             integrate(result.grid, fields.density), seconds});
  }
  if (options.write_vti) io::write_pvd(out_dir / "fields.pvd", frames);
  return result;
}

CavitySeriesResult measure_cavity_series(const std::vector<std::filesystem::path>& files,
                                         CavityOptions options, std::optional<double> density,
                                         const std::filesystem::path& out_dir, bool plot) {
  const std::vector<std::filesystem::path> inputs = particle_files(files);
  io::ensure_directory(out_dir);
  CavitySeriesResult result;
  for (std::size_t n = 0; n < inputs.size(); ++n) {
    const io::Snapshot snapshot = io::read_snapshot(inputs[n], density);
    if (n == 0) options.width = options.width.value_or(default_width(snapshot));
    Cavity cavity = measure_cavity(snapshot, options);
    if (plot) plot_cavity(cavity, {out_dir / (inputs[n].stem().string() + "_cavity.png")});
    cavity.fields = Fields{};
    result.cavities.push_back(std::move(cavity));
  }
  result.options = options;
  result.speeds = front_speeds(result.cavities);
  if (plot && result.cavities.size() > 1)
    plot_cone_series(result.cavities, result.speeds, {out_dir / "cone.png"});

  const double degrees = 180.0 / std::numbers::pi;
  io::write_file_atomically(out_dir / "cavity.csv", [&](std::ostream& out) {
    io::CsvWriter csv(out, {"time", "projectile_z", "projectile_vz", "opening_angle_deg",
                            "opening_angle_error_deg", "tan_half_angle", "apex_z", "levels"});
    for (std::size_t n = 0; n < result.cavities.size(); ++n) {
      const Cavity& c = result.cavities[n];
      const double nan = std::numeric_limits<double>::quiet_NaN();
      csv.row(c.time, c.projectile_position.z(), c.projectile_velocity.z(),
              c.cone.valid ? c.cone.opening_angle * degrees : nan,
              c.cone.valid ? c.cone.opening_angle_error * degrees : nan,
              c.cone.valid ? c.cone.tan_half_angle : nan, c.cone.valid ? c.cone.apex_z : nan,
              c.cone.levels);
    }
  });
  io::Json json;
  json["method"] = {{"width", *options.width},
                    {"spacing", options.spacing},
                    {"threshold", options.threshold},
                    {"grid", "axisymmetric about the projectile's vertical axis"}};
  io::Json snapshots = io::Json::array();
  for (std::size_t n = 0; n < result.cavities.size(); ++n) {
    io::Json entry = to_json(result.cavities[n]);
    entry["file"] = inputs[n].string();
    snapshots.push_back(entry);
  }
  json["snapshots"] = snapshots;
  io::Json speeds = io::Json::array();
  for (const FrontSpeed& speed : result.speeds) speeds.push_back(to_json(speed));
  json["front_speeds"] = speeds;
  io::write_json(out_dir / "cavity.json", json);
  return result;
}

}  // namespace gdrag::cg
