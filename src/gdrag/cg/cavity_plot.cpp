#include "gdrag/cg/cavity_plot.hpp"

#include <numbers>

#include <fmt/format.h>

#include "gdrag/io/gnuplot.hpp"

namespace gdrag::cg {
namespace {

constexpr double kMillimetre = 1e3;

// φ on the mirrored (r, z) plane in mm, one scan line per level, as gnuplot's `with image` wants.
std::string volume_fraction_block(const Fields& fields) {
  const Grid& grid = fields.grid;
  std::string block = "$phi << EOD\n";
  for (std::size_t k = 0; k < grid.counts[2]; ++k) {
    const double z = kMillimetre * (grid.origin.z() + grid.spacing * k);
    for (std::size_t i = grid.counts[0]; i-- > 0;)
      block += fmt::format("{} {} {}\n", -kMillimetre * grid.node(i).x(), z,
                           fields.volume_fraction[grid.index(i, 0, k)]);
    for (std::size_t i = 0; i < grid.counts[0]; ++i)
      block += fmt::format("{} {} {}\n", kMillimetre * grid.node(i).x(), z,
                           fields.volume_fraction[grid.index(i, 0, k)]);
    block += "\n";
  }
  return block + "EOD\n";
}

}  // namespace

void plot_cavity(const Cavity& cavity, const std::vector<std::filesystem::path>& outputs) {
  const Grid& grid = cavity.fields.grid;
  const double r_max = kMillimetre * grid.node(grid.counts[0] - 1).x();
  const double z_low = kMillimetre * grid.origin.z();
  const double z_high = kMillimetre * (grid.origin.z() + grid.spacing * (grid.counts[2] - 1));
  std::string script = volume_fraction_block(cavity.fields);

  std::vector<std::vector<double>> boundary;
  for (const auto& p : cavity.boundary) {
    boundary.push_back({kMillimetre * p.r, kMillimetre * p.z});
    boundary.push_back({-kMillimetre * p.r, kMillimetre * p.z});
  }
  if (boundary.empty()) boundary.push_back({NAN, NAN});
  script += io::gnuplot_datablock("boundary", boundary);

  // The colour scale stops at φ = 0.7, above any random packing of spheres: the few nodes
  // beside the axis of an (r, z) grid average over rings holding a grain or two and scatter
  // to φ > 1, which would otherwise squeeze the bed's φ ≈ 0.55 into the pale half of the scale.
  constexpr double kColourTop = 0.7;
  const ConeFit& cone = cavity.cone;
  std::string title =
      fmt::format("t = {:.4g} s, cavity where φ < {:g}", cavity.time, cavity.threshold);
  std::string cone_plot;
  if (cone.valid) {
    // The cone's two sides, from the projectile's centre (or the apex, if higher) to the surface.
    const double top = kMillimetre * cavity.surface_z;
    const double apex = kMillimetre * cone.apex_z;
    const double bottom = std::max(apex, kMillimetre * cavity.projectile_position.z());
    const double r_top = cone.tan_half_angle * (top - apex);
    const double r_bottom = cone.tan_half_angle * (bottom - apex);
    script += io::gnuplot_datablock(
        "cone", {{-r_top, top}, {-r_bottom, bottom}, {}, {r_bottom, bottom}, {r_top, top}});
    cone_plot = ", $cone using 1:2 with lines lw 2 lc rgb '#d62728' title 'fitted cone'";
    title += fmt::format(": α = {:.1f} ± {:.1f}°", cone.opening_angle * 180.0 / std::numbers::pi,
                         cone.opening_angle_error * 180.0 / std::numbers::pi);
  } else {
    title += ": no cone (" + cone.problem + ")";
  }
  script += fmt::format(
      "set title \"{}\" noenhanced\n"
      "set xlabel 'r (mm)'\nset ylabel 'z (mm)'\nset cblabel 'volume fraction'\n"
      "set size ratio -1\nset xrange [{}:{}]\nset yrange [{}:{}]\nset cbrange [0:{}]\n"
      "set palette defined (0 '#ffffff', 1 '#6baed6', 2 '#08306b')\n"
      "set key top right box opaque\n"
      "set object 1 circle at 0,{} size {} front fillstyle empty border lc rgb '#ff7f0e' lw 2\n"
      "plot $phi using 1:2:3 with image notitle, "
      "$boundary using 1:2 with points pt 7 ps 0.5 lc rgb '#2ca02c' title 'cavity boundary'{}\n",
      title, -r_max, r_max, z_low, z_high, kColourTop, kMillimetre * cavity.projectile_position.z(),
      kMillimetre * cavity.projectile_radius, cone_plot);
  const double aspect = (z_high - z_low) / std::max(2.0 * r_max, 1e-9);
  io::render_gnuplot(script, outputs, 900,
                     static_cast<int>(std::clamp(900 * aspect, 400.0, 1400.0)));
}

void plot_cone_series(const std::vector<Cavity>& series, const std::vector<FrontSpeed>& speeds,
                      const std::vector<std::filesystem::path>& outputs, std::size_t min_levels) {
  std::vector<std::vector<double>> cones, fronts;
  for (const Cavity& c : series)
    if (c.cone.valid && c.cone.levels >= min_levels)
      cones.push_back({c.time, c.cone.tan_half_angle, c.cone.tan_half_angle_error});
  for (const FrontSpeed& f : speeds)
    if (f.levels >= min_levels) fronts.push_back({f.time, f.ratio});
  if (cones.empty()) cones.push_back({NAN, NAN, NAN});
  if (fronts.empty()) fronts.push_back({NAN, NAN});
  const std::string script =
      io::gnuplot_datablock("cones", cones) + io::gnuplot_datablock("fronts", fronts) +
      fmt::format(
          "set grid\nset key below\nset xlabel 't (s)'\n"
          "set ylabel 'tan(α/2), v_f/v'\nset yrange [0:0.4]\n"
          "plot $cones using 1:2:3 with yerrorbars pt 7 lc rgb '#0072B2' "
          "title 'tan(α/2) of the fitted cone (≥ {} levels)', "
          "$fronts using 1:2 with linespoints pt 5 lc rgb '#D55E00' "
          "title 'front speed over projectile speed, v_f/v', "
          "0.2 dt 2 lc rgb '#303030' title 'paper: v_f/v = tan(α/2) ≈ 0.2'\n",
          min_levels);
  io::render_gnuplot(script, outputs, 800, 550);
}

}  // namespace gdrag::cg
