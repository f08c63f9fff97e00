#include <numbers>

#include <fmt/format.h>

#include "gdrag/cg/series.hpp"
#include "gdrag/cli/cli_support.hpp"

namespace gdrag::cli {

void add_cavity_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "cavity", "The cavity behind the projectile: boundary, fitted cone (apex, opening angle)");
  auto files = std::make_shared<std::vector<std::filesystem::path>>();
  auto options = std::make_shared<cg::CavityOptions>();
  auto density = std::make_shared<std::optional<double>>();
  auto out = std::make_shared<std::filesystem::path>();
  auto no_plot = std::make_shared<bool>(false);
  command->add_option("snapshots", *files, "Snapshot files with the projectile (kind 1)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", *out, "Output folder")->required();
  command->add_option("--width", options->width,
                      "Kernel standard deviation w, m (default: half the mean grain radius)");
  command->add_option("--spacing", options->spacing, "(r, z) grid spacing, m")->default_val(1e-3);
  command
      ->add_option("--threshold", options->threshold,
                   "Volume fraction below which a node is cavity")
      ->default_val(0.3);
  command->add_option("--fit-start", options->fit_start,
                      "Fit from this height above the projectile's centre, m (its radius)");
  command->add_option("--fit-margin", options->fit_margin,
                      "Stop the fit this far below the surface, m (two grain diameters)");
  command->add_option("--surface-z", options->surface_z, "Bed surface height, m (from the field)");
  command->add_option("--r-max", options->r_max, "Grid radius, m (the bed's reach)");
  command->add_option("--density", *density,
                      "Grain density for particle CSVs without a mass column, kg/m^3");
  command->add_flag("--no-plot", *no_plot, "Skip the PNG pictures");

  set_action(*command, [=] {
    const cg::CavitySeriesResult result =
        cg::measure_cavity_series(*files, *options, *density, *out, !*no_plot);
    const double degrees = 180.0 / std::numbers::pi;
    for (const cg::Cavity& c : result.cavities) {
      if (c.cone.valid)
        fmt::print(
            "t = {:.6g} s: alpha = {:.2f} +- {:.2f} deg, tan(alpha/2) = {:.3f}, apex z = "
            "{:.4g} m ({} levels)\n",
            c.time, c.cone.opening_angle * degrees, c.cone.opening_angle_error * degrees,
            c.cone.tan_half_angle, c.cone.apex_z, c.cone.levels);
      else
        fmt::print("t = {:.6g} s: no cone: {}\n", c.time, c.cone.problem);
    }
    for (const cg::FrontSpeed& s : result.speeds)
      fmt::print("t = {:.6g} s: front {:.3g} m/s, projectile {:.3g} m/s, v_f/v = {:.3f}\n", s.time,
                 s.front_speed, s.projectile_speed, s.ratio);
    fmt::print("threshold phi = {}, w = {:.4g} m; wrote cavity.json, cavity.csv{} to {}\n",
               result.options.threshold, *result.options.width, *no_plot ? "" : " and pictures",
               out->string());
  });
}

}  // namespace gdrag::cli
