// The paper's Figs. 2–5 from a set of analysed runs (see run_summary.hpp).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "gdrag/analysis/figures.hpp"
#include "gdrag/analysis/run_summary.hpp"
#include "gdrag/io/gnuplot.hpp"

namespace gdrag::analysis {
namespace {

constexpr std::size_t kPointsPerCurve = 150;

std::vector<std::filesystem::path> render(const std::string& script,
                                          const std::filesystem::path& out_dir,
                                          const std::string& stem, int width = 900,
                                          int height = 650) {
  const std::vector<std::filesystem::path> files = {out_dir / (stem + ".png"),
                                                    out_dir / (stem + ".svg")};
  io::render_gnuplot(script, files, width, height);
  return files;
}

std::string group_title(const DragGroup& g) {
  return fmt::format("g̃ = {:.3g}, ρ_b = {:.4g} kg/m³", g.g_tilde, g.bulk_density);
}

// Fig. 2: v against z with the fits, one panel per (g̃, ρ_b).
std::string vz_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws) {
  std::string script;
  const std::size_t panels = laws.groups.size();
  const std::size_t columns = panels > 1 ? 2 : 1;
  script += fmt::format(
      "set multiplot layout {},{}\nset grid\nset key top right font ',8'\n"
      "set xlabel 'z (m)'\nset ylabel 'v (m/s)'\n",
      (panels + columns - 1) / columns, columns);
  for (const DragGroup& g : laws.groups) {
    std::string plots;
    for (std::size_t i : g.runs) {
      const TrajectoryAnalysis& a = *runs[i].analysis;
      std::vector<std::vector<double>> data;
      for (std::size_t k : a.window.indices) data.push_back({a.window.depth[k], a.motion.speed[k]});
      script += io::gnuplot_datablock(fmt::format("d{}", i), thin_rows(data, kPointsPerCurve));
      script += io::gnuplot_datablock(
          fmt::format("m{}", i),
          model_curve(a.law(), a.fit.v0, a.entry_depth, a.entry_depth, data.back()[0], 100));
      plots += fmt::format(
          "{}$d{} using 1:2 with points pt 7 ps 0.35 lc {} notitle, "
          "$m{} using 1:2 with lines lw 2 lc {} title {}",
          plots.empty() ? "" : ", ", i, i % 8 + 1, i, i % 8 + 1,
          gnuplot_quote(fmt::format("v_0 = {:.2f}", a.fit.v0)));
    }
    script += fmt::format("set title {}\nplot {}\n", gnuplot_quote(group_title(g)), plots);
  }
  return script + "unset multiplot\n";
}

// Fig. 3: C_gd against v0 with the bands at 1 and 1 + e and the k/v0 + C∞ curve.
std::string cgd_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws,
                       const SummaryOptions& options) {
  std::string script, plots;
  const double e = options.restitution, w = options.band_halfwidth;
  script += fmt::format(
      "set grid\nset key top right\nset xlabel 'v_0 (m/s)'\nset ylabel 'C_{{gd}}'\n"
      "set object 1 rect from graph 0, first {} to graph 1, first {} fc rgb '#cfe0f5' "
      "fs solid 0.5 noborder behind\n"
      "set object 2 rect from graph 0, first {} to graph 1, first {} fc rgb '#f5dccf' "
      "fs solid 0.5 noborder behind\n",
      1.0 - w, 1.0 + w, (1.0 + e) * (1.0 - w), (1.0 + e) * (1.0 + w));
  for (std::size_t k = 0; k < laws.groups.size(); ++k) {
    const DragGroup& g = laws.groups[k];
    std::vector<std::vector<double>> rows;
    for (std::size_t i : g.runs)
      rows.push_back({runs[i].analysis->fit.v0, runs[i].analysis->cgd, runs[i].analysis->cgd_err});
    script += io::gnuplot_datablock(fmt::format("g{}", k), rows);
    plots += fmt::format("{}$g{} using 1:2:3 with yerrorbars pt {} ps 1.2 lc {} title {}",
                         plots.empty() ? "" : ", ", k, 5 + 2 * (k % 4), k + 1,
                         gnuplot_quote(group_title(g)));
  }
  plots += ", 1 dt 3 lc rgb '#204080' title 'ideal momentum transfer, 1'";
  plots += fmt::format(", {} dt 4 lc rgb '#a04020' title '1 + e'", 1.0 + e);
  if (laws.k && laws.c_inf) {
    double lo = INFINITY, hi = 0.0;
    for (const RunRecord& run : runs)
      if (run.analysis) {
        lo = std::min(lo, run.analysis->fit.v0);
        hi = std::max(hi, run.analysis->fit.v0);
      }
    std::vector<std::vector<double>> curve;
    for (int k = 0; k <= 100; ++k) {
      const double v0 = lo + (hi - lo) * k / 100.0;
      curve.push_back({v0, laws.k->mean / v0 + laws.c_inf->mean});
    }
    script += io::gnuplot_datablock("law", curve);
    plots += fmt::format(", $law using 1:2 with lines dt 2 lw 2 lc rgb '#303030' title {}",
                         gnuplot_quote(fmt::format("k/v_0 + C_∞: k = {:.2f} m/s, C_∞ = {:.2f}",
                                                   laws.k->mean, laws.c_inf->mean)));
  }
  return script + "set xrange [0:*]\nset yrange [0:*]\nplot " + plots + "\n";
}

// Fig. 4: F_d0/A against ρ_b v² for the microgravity runs with the pooled line through zero.
std::string stress_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws,
                          const ScalingOptions& scaling) {
  std::string script =
      "set grid\nset key top left\nset xlabel 'ρ_b v^2 (Pa)'\n"
      "set ylabel 'F_{d0}/A (Pa)'\n";
  std::string plots;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].analysis || !is_microgravity(runs[i].g_tilde, scaling)) continue;
    const StressLine& s = runs[i].analysis->stress;
    std::vector<std::vector<double>> rows;
    for (std::size_t k = 0; k < s.stress.size(); ++k)
      rows.push_back({s.energy_density[k], s.stress[k]});
    if (rows.empty()) continue;
    script += io::gnuplot_datablock(fmt::format("s{}", i), thin_rows(rows, kPointsPerCurve));
    plots += fmt::format("{}$s{} using 1:2 with points pt 7 ps 0.4 lc {} title {}",
                         plots.empty() ? "" : ", ", i, i % 8 + 1, gnuplot_plain(runs[i].name));
  }
  if (laws.stress_through_zero)
    plots += fmt::format(
        ", {}*x dt 2 lw 2 lc rgb '#303030' title {}", laws.stress_through_zero->slope,
        gnuplot_quote(fmt::format("slope {:.3f} ± {:.3f}", laws.stress_through_zero->slope,
                                  laws.stress_through_zero->slope_err)));
  if (plots.empty()) plots = "NaN notitle";
  if (plots.rfind(", ", 0) == 0) plots = plots.substr(2);
  return script + "set xrange [0:*]\nset yrange [0:*]\nplot " + plots + "\n";
}

// Fig. 5: F_p/ρ_b against v0 per g̃ with the power laws, log–log.
std::string peak_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws) {
  std::string script =
      "set grid\nset key top left\nset logscale xy\nset xlabel 'v_0 (m/s)'\n"
      "set ylabel 'F_p/ρ_b (N m^3/kg)'\n";
  std::string plots;
  std::vector<double> gravities;
  for (const RunRecord& run : runs)
    if (run.analysis &&
        std::find(gravities.begin(), gravities.end(), run.g_tilde) == gravities.end())
      gravities.push_back(run.g_tilde);
  for (std::size_t k = 0; k < gravities.size(); ++k) {
    std::vector<std::vector<double>> rows;
    for (const RunRecord& run : runs)
      if (run.analysis && run.g_tilde == gravities[k] && run.analysis->peak.force > 0.0)
        rows.push_back(
            {run.analysis->fit.v0, run.analysis->peak.force / run.analysis->bulk_density});
    if (rows.empty()) continue;
    script += io::gnuplot_datablock(fmt::format("p{}", k), rows);
    plots += fmt::format("{}$p{} using 1:2 with points pt {} ps 1.3 lc {} title {}",
                         plots.empty() ? "" : ", ", k, 5 + 2 * (k % 4), k + 1,
                         gnuplot_quote(fmt::format("g̃ = {:.3g}", gravities[k])));
  }
  for (std::size_t k = 0; k < laws.peaks.size(); ++k) {
    const PeakLaw& p = laws.peaks[k];
    plots += fmt::format(", {}*(x/{})**{} lw 2 lc {} title {}", p.w, laws.peak_reference_speed,
                         p.beta, k + 1,
                         gnuplot_quote(fmt::format("g̃ = {:.3g}: β = {:.2f} ± {:.2f}", p.g_tilde,
                                                   p.beta, p.beta_err)));
  }
  if (plots.empty()) plots = "NaN notitle";
  return script + "plot " + plots + "\n";
}

}  // namespace

std::vector<std::filesystem::path> write_summary_figures(const std::vector<RunRecord>& runs,
                                                         const ScalingLaws& laws,
                                                         const SummaryOptions& options,
                                                         const std::filesystem::path& out_dir) {
  std::vector<std::filesystem::path> files;
  auto add = [&](const std::vector<std::filesystem::path>& more) {
    files.insert(files.end(), more.begin(), more.end());
  };
  const std::size_t rows = (laws.groups.size() + 1) / 2;
  add(render(vz_script(runs, laws), out_dir, "fig2_vz", 1100, std::max<int>(450, 380 * rows)));
  add(render(cgd_script(runs, laws, options), out_dir, "fig3_cgd"));
  add(render(stress_script(runs, laws, options.scaling), out_dir, "fig4_stress"));
  add(render(peak_script(runs, laws), out_dir, "fig5_peak"));
  return files;
}

}  // namespace gdrag::analysis
