#pragma once
// What `gdrag cg` and `gdrag cavity` do with a list of snapshot files: read each in turn (one in
// memory at a time), compute, and write the outputs into a folder, with a ParaView .pvd or a JSON
// summary for the series.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gdrag/cg/cavity.hpp"
#include "gdrag/cg/fields.hpp"

namespace gdrag::cg {

// Drops "STEM_contacts.vtp" entries whose "STEM.vtp" is also listed (a shell glob lists both).
std::vector<std::filesystem::path> particle_files(const std::vector<std::filesystem::path>& files);

struct FieldSeriesOptions {
  std::optional<double> width;    // default: half the mean grain radius of the first snapshot
  std::optional<double> spacing;  // default: the width
  Geometry geometry = Geometry::cartesian;
  double axis_x = 0.0, axis_y = 0.0;         // axisymmetric grid's axis
  std::optional<Vec3> box_lower, box_upper;  // 3D grid; default: the first snapshot's reach
  std::optional<double> r_max;               // axisymmetric; default: the first snapshot's reach
  std::optional<std::pair<double, double>> z_range;
  bool include_projectile = false;
  std::optional<double> density;  // for particle CSVs without mass
  bool write_vti = true, write_csv = true;
};

struct FieldSeriesFrame {
  std::filesystem::path input;
  double time = 0.0;
  std::size_t particles = 0, contacts = 0;
  // Without masses (a particle CSV without a mass column and no density) these two are the
  // grains' volume and ∫φ over the grid.
  bool has_mass = true;
  double particle_mass = 0.0;  // of the particles that enter the fields
  double field_mass = 0.0;     // ∫ρ over the grid
  double seconds = 0.0;        // coarse-graining wall time
};

struct FieldSeriesResult {
  double width = 0.0, spacing = 0.0;
  Grid grid;
  std::vector<FieldSeriesFrame> frames;
};

FieldSeriesResult coarse_grain_series(const std::vector<std::filesystem::path>& files,
                                      const FieldSeriesOptions& options,
                                      const std::filesystem::path& out_dir);

struct CavitySeriesResult {
  CavityOptions options;
  std::vector<Cavity> cavities;  // without their fields, to keep a long series small
  std::vector<FrontSpeed> speeds;
};

// Writes cavity.json, cavity.csv and, with `plot`, STEM_cavity.png per snapshot.
CavitySeriesResult measure_cavity_series(const std::vector<std::filesystem::path>& files,
                                         CavityOptions options, std::optional<double> density,
                                         const std::filesystem::path& out_dir, bool plot);

}  // namespace gdrag::cg
