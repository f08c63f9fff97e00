#include "gdrag/analysis/figures.hpp"

#include <fmt/format.h>

#include "gdrag/io/gnuplot.hpp"

namespace gdrag::analysis {

std::vector<std::vector<double>> model_curve(const DragLaw& law, double v0, double entry_depth,
                                             double from, double to, std::size_t count) {
  std::vector<std::vector<double>> rows;
  for (std::size_t k = 0; k < count; ++k) {
    const double z = from + (to - from) * static_cast<double>(k) / static_cast<double>(count - 1);
    rows.push_back({z, drag_speed(law, v0, entry_depth, z)});
  }
  return rows;
}

void plot_fit(const TrajectoryAnalysis& a, const std::vector<std::filesystem::path>& outputs) {
  std::vector<std::vector<double>> data, residuals;
  for (std::size_t k = 0; k < a.window.indices.size(); ++k) {
    const std::size_t i = a.window.indices[k];
    data.push_back({a.window.depth[i], a.motion.speed[i]});
    residuals.push_back({a.window.depth[i], a.fit.residuals[k]});
  }
  const double z_end = data.back()[0];
  std::string script = io::gnuplot_datablock("data", io::thin_rows(data, 2000));
  script += io::gnuplot_datablock("residuals", io::thin_rows(residuals, 2000));
  script += io::gnuplot_datablock(
      "model", model_curve(a.law(), a.fit.v0, a.entry_depth, a.entry_depth, z_end));
  const std::string label =
      fmt::format("C_{{gd}} = {:.3f} ± {:.3f}, γ = {:.4g} kg/m, κ = {:.3g} N/m, v_0 = {:.3f} m/s",
                  a.cgd, a.cgd_err, a.fit.gamma, a.fit.kappa, a.fit.v0);
  script += fmt::format(
      "set multiplot layout 2,1 title {}\n"
      "set lmargin 12\nset grid\nset size 1,0.68\nset origin 0,0.32\n"
      "set ylabel 'v (m/s)'\nset format x ''\nset key bottom left\n"
      "plot $data using 1:2 with points pt 7 ps 0.4 lc rgb '#5080c0' title 'measured', "
      "$model using 1:2 with lines lw 2 lc rgb '#c03020' title {}\n"
      "set size 1,0.32\nset origin 0,0\nset format x '%g'\nset xlabel 'depth z (m)'\n"
      "set ylabel 'residual (m/s)'\nunset key\n"
      "plot $residuals using 1:2 with points pt 7 ps 0.3 lc rgb '#5080c0', 0 lc rgb '#404040'\n"
      "unset multiplot\n",
      io::gnuplot_plain(a.source), io::gnuplot_quote(label));
  io::render_gnuplot(script, outputs);
}

void plot_prediction(const DragMotion& motion, const std::string& title,
                     const std::vector<std::filesystem::path>& outputs) {
  std::vector<std::vector<double>> rows;
  for (const MotionSample& s : motion.samples) rows.push_back({s.time, s.depth, s.speed});
  std::string script = io::gnuplot_datablock("path", io::thin_rows(rows, 2000));
  script += fmt::format(
      "set multiplot layout 1,2 title {}\nset grid\nunset key\n"
      "set xlabel 'depth z (m)'\nset ylabel 'v (m/s)'\n"
      "plot $path using 2:3 with lines lw 2 lc rgb '#c03020'\n"
      "set xlabel 't (s)'\nset ylabel 'z (m)'\nset yrange [*:*] reverse\n"
      "plot $path using 1:2 with lines lw 2 lc rgb '#2060a0'\nunset multiplot\n",
      io::gnuplot_quote(title));
  io::render_gnuplot(script, outputs, 1100, 500);
}

}  // namespace gdrag::analysis
