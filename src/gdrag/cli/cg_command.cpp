#include <fmt/format.h>

#include "gdrag/cg/series.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::cli {

void add_cg_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "cg", "Coarse-grained fields (volume fraction, density, velocity, stresses) of snapshots");
  auto files = std::make_shared<std::vector<std::filesystem::path>>();
  auto options = std::make_shared<cg::FieldSeriesOptions>();
  auto out = std::make_shared<std::filesystem::path>();
  auto grid = std::make_shared<std::string>("3d");
  auto axis = std::make_shared<std::vector<double>>();
  auto box = std::make_shared<std::vector<double>>();
  auto z_range = std::make_shared<std::vector<double>>();
  auto formats = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"vti", "csv"});
  command->add_option("snapshots", *files, "Snapshot files (.vtp from the engine, particle .csv)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", *out, "Output folder")->required();
  command->add_option("--width", options->width,
                      "Kernel standard deviation w, m (default: half the mean grain radius)");
  command->add_option("--grid", *grid, "3d or axisymmetric (r, z about a vertical axis)")
      ->check(CLI::IsMember({"3d", "axisymmetric"}));
  command->add_option("--spacing", options->spacing, "Grid spacing, m (default: the width)");
  command->add_option("--axis", *axis, "Axis position X,Y of the axisymmetric grid, m (0,0)")
      ->delimiter(',')
      ->expected(2);
  command->add_option("--box", *box, "3D grid box XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX, m")
      ->delimiter(',')
      ->expected(6);
  command->add_option("--r-max", options->r_max, "Axisymmetric grid radius, m");
  command->add_option("--z-range", *z_range, "Axisymmetric grid levels ZMIN,ZMAX, m")
      ->delimiter(',')
      ->expected(2);
  command->add_flag("--include-projectile", options->include_projectile,
                    "Count the projectile as material (by default only grains)");
  command->add_option("--density", options->density,
                      "Grain density for particle CSVs without a mass column, kg/m^3");
  command->add_option("--format", *formats, "Outputs: vti, csv or both (vti,csv)")
      ->delimiter(',')
      ->check(CLI::IsMember({"vti", "csv"}));

  set_action(*command, [=] {
    options->geometry = *grid == "3d" ? cg::Geometry::cartesian : cg::Geometry::axisymmetric;
    if (!axis->empty()) {
      options->axis_x = (*axis)[0];
      options->axis_y = (*axis)[1];
    }
    if (!box->empty()) {
      options->box_lower = Vec3((*box)[0], (*box)[1], (*box)[2]);
      options->box_upper = Vec3((*box)[3], (*box)[4], (*box)[5]);
    }
    if (!z_range->empty()) options->z_range = std::pair((*z_range)[0], (*z_range)[1]);
    options->write_vti = std::ranges::find(*formats, "vti") != formats->end();
    options->write_csv = std::ranges::find(*formats, "csv") != formats->end();

    const cg::FieldSeriesResult result = cg::coarse_grain_series(*files, *options, *out);
    const auto& counts = result.grid.counts;
    fmt::print(
        "kernel: Gaussian, w = {:.4g} m (standard deviation), cut at 3w; grid: {}, "
        "spacing {:.4g} m, {} x {} x {} nodes\n",
        result.width, *grid, result.spacing, counts[0], counts[1], counts[2]);
    for (const auto& frame : result.frames) {
      if (!frame.has_mass)
        fmt::print(
            "note: {} has no mass column: volume fraction, velocity (volume-weighted) and contact "
            "stress only; --density gives the density and the kinetic stress too\n",
            frame.input.filename().string());
      fmt::print(
          "{}: t = {:.6g} s, {} particles, {} contacts, {} on the grid {:.6g} of {:.6g} {}, "
          "{:.2f} s\n",
          frame.input.filename().string(), frame.time, frame.particles, frame.contacts,
          frame.has_mass ? "mass" : "grain volume", frame.field_mass, frame.particle_mass,
          frame.has_mass ? "kg" : "m³", frame.seconds);
    }
    fmt::print("wrote {} frame(s) to {}\n", result.frames.size(), out->string());
  });
}

}  // namespace gdrag::cli
