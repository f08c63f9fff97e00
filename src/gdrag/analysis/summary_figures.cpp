// The paper's Figs. 2–5 from a set of analysed runs (see run_summary.hpp).
#include <algorithm>
#include <cmath>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "gdrag/analysis/figures.hpp"
#include "gdrag/analysis/run_summary.hpp"
#include "gdrag/io/gnuplot.hpp"

namespace gdrag::analysis {
namespace {

constexpr std::size_t kPointsPerCurve = 150;

// The colour of gnuplot linetype `type` (from 1): Okabe and Ito's eight, which stay apart for
// colour-blind readers and in print (gnuplot's own fifth colour, yellow, is hard to see on white),
// then hues a golden angle apart, so that every linetype a figure uses has a colour of its own.
std::string palette_colour(int type) {
  static constexpr const char* kOkabeIto[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                              "#E69F00", "#56B4E9", "#000000", "#7F7F7F"};
  if (type <= 8) return kOkabeIto[type - 1];
  const double hue = std::fmod(0.11 + 0.381966 * (type - 8), 1.0) * 6.0;  // in [0, 6)
  const double value = 0.75, saturation = 0.8;
  auto channel = [&](double n) {  // HSV to RGB
    const double k = std::fmod(n + hue, 6.0);
    return value * (1.0 - saturation * std::clamp(std::min(k, 4.0 - k), 0.0, 1.0));
  };
  const double r = channel(5.0), g = channel(3.0), b = channel(1.0);
  auto byte = [](double x) { return static_cast<int>(std::lround(255 * x)); };
  return fmt::format("#{:02X}{:02X}{:02X}", byte(r), byte(g), byte(b));
}

std::vector<std::filesystem::path> render(const SummaryFigure& figure, int linetypes,
                                          const std::filesystem::path& out_dir) {
  const std::vector<std::filesystem::path> files = {out_dir / (figure.stem + ".png"),
                                                    out_dir / (figure.stem + ".svg")};
  std::string colours;
  for (int type = 1; type <= linetypes; ++type)
    colours += fmt::format("set linetype {} lc rgb '{}'\n", type, palette_colour(type));
  io::render_gnuplot(colours + figure.script, files, figure.width, figure.height);
  return files;
}

std::string group_title(const DragGroup& g) {
  return fmt::format("g̃ = {:.3g}, ρ_b = {:.4g} kg/m³", g.g_tilde, g.bulk_density);
}

// The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10ⁿ at or above x (> 0): an axis end
// that a reader takes in at a glance, at most 25 % beyond the data.
double round_up(double x) {
  const double decade = std::pow(10.0, std::floor(std::log10(x)));
  for (double step : {1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (step * decade >= x * (1 - 1e-12)) return step * decade;
  return 10 * decade;
}

// The beds of a summary, one figure panel each: the material label of the groups' runs (their
// ρ_b when a run has none), in the order of the groups' bulk densities; in each, its groups by g̃.
struct BedPanel {
  std::string title;
  std::vector<std::size_t> groups;  // indices into laws.groups
};

std::vector<BedPanel> bed_panels(const std::vector<RunRecord>& runs, const ScalingLaws& laws) {
  std::vector<std::size_t> order(laws.groups.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return laws.groups[a].bulk_density < laws.groups[b].bulk_density;
  });
  std::vector<BedPanel> panels;
  for (std::size_t k : order) {
    const DragGroup& g = laws.groups[k];
    const std::string& material = runs[g.runs.front()].material;
    const std::string title =
        material.empty() ? fmt::format("ρ_b = {:.4g} kg/m³", g.bulk_density) : material;
    auto same = [&](const BedPanel& p) { return p.title == title; };
    auto it = std::find_if(panels.begin(), panels.end(), same);
    if (it == panels.end()) it = panels.insert(panels.end(), BedPanel{title, {}});
    it->groups.push_back(k);
  }
  // Within a panel, the gravities in order: the legend reads from g = 0 up.
  for (BedPanel& panel : panels)
    std::stable_sort(panel.groups.begin(), panel.groups.end(), [&](std::size_t a, std::size_t b) {
      return laws.groups[a].g_tilde < laws.groups[b].g_tilde;
    });
  return panels;
}

// One colour per launch speed, the same in every panel and figure, so that a reader can follow a
// speed across them: a run's speed is its sidecar's v0 (the fitted v0 where there is none) to
// 0.01 m/s, and its colour is that speed's place among all the summary's speeds. The fitted v0
// would not do: at 1 g the fit's entry speed lies 0.01–0.04 m/s below the launch speed, so one
// launch speed gave two keys, and the list of keys outgrew the palette.
class SpeedColours {
 public:
  explicit SpeedColours(const std::vector<RunRecord>& runs) {
    for (const RunRecord& run : runs)
      if (run.analysis) speeds_.push_back(speed_of(run));
    std::sort(speeds_.begin(), speeds_.end());
    speeds_.erase(std::unique(speeds_.begin(), speeds_.end()), speeds_.end());
  }
  // The run's speed to 0.01 m/s.
  static double speed_of(const RunRecord& run) {
    return std::round(100.0 * run.launch_speed.value_or(run.analysis->fit.v0)) / 100.0;
  }
  int of(const RunRecord& run) const {
    const auto it = std::lower_bound(speeds_.begin(), speeds_.end(), speed_of(run));
    return static_cast<int>(it - speeds_.begin()) + 1;
  }
  std::size_t size() const { return speeds_.size(); }

 private:
  std::vector<double> speeds_;
};

// The colours of one panel: each run its speed's, and a run whose speed another run of the panel
// already shows (two variants at one speed) the first colour that no speed and no other series
// of the panel has, so that no two series of a panel share a colour.
class PanelColours {
 public:
  explicit PanelColours(const SpeedColours& speeds) : speeds_(speeds) {}
  int take(const RunRecord& run) {
    int colour = speeds_.of(run);
    if (std::find(used_.begin(), used_.end(), colour) != used_.end()) {
      colour = static_cast<int>(speeds_.size()) + 1;
      while (std::find(used_.begin(), used_.end(), colour) != used_.end()) ++colour;
    }
    used_.push_back(colour);
    return colour;
  }

 private:
  const SpeedColours& speeds_;
  std::vector<int> used_;
};

// A series' key: its speed, and its run's name where the speed's colour went to another run.
std::string series_title(const RunRecord& run, int colour, const SpeedColours& speeds) {
  const std::string speed = fmt::format("v_0 = {:.2f}", SpeedColours::speed_of(run));
  if (colour == speeds.of(run)) return speed;
  std::string name;  // shown as it is, as io::gnuplot_plain does
  for (char c : run.name) {
    if (std::string_view("_^{}@&~").find(c) != std::string_view::npos) name += '\\';
    name += c;
  }
  return name + ", " + speed;
}

// Fig. 2: v against z with the fits, one panel per (g̃, ρ_b); the key beside each panel.
std::string vz_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws) {
  std::string script;
  const std::size_t panels = laws.groups.size();
  const std::size_t columns = panels > 1 ? 2 : 1;
  const SpeedColours speeds(runs);
  double z_max = 0.0, v_max = 0.0;
  for (const RunRecord& run : runs)
    if (run.analysis)
      for (std::size_t k : run.analysis->window.indices) {
        z_max = std::max(z_max, run.analysis->window.depth[k]);
        v_max = std::max(v_max, run.analysis->motion.speed[k]);
      }
  script += fmt::format(
      "set multiplot layout {},{}\nset grid\nset key outside right top font ',9'\n"
      "set xlabel 'z (m)'\nset ylabel 'v (m/s)'\nset xrange [0:{}]\nset yrange [0:{}]\n",
      (panels + columns - 1) / columns, columns, round_up(1.02 * std::max(z_max, 1e-6)),
      round_up(1.05 * std::max(v_max, 1e-6)));
  for (const DragGroup& g : laws.groups) {
    std::string plots;
    PanelColours colours(speeds);
    for (std::size_t i : g.runs) {
      const TrajectoryAnalysis& a = *runs[i].analysis;
      std::vector<std::vector<double>> data;
      for (std::size_t k : a.window.indices) data.push_back({a.window.depth[k], a.motion.speed[k]});
      script += io::gnuplot_datablock(fmt::format("d{}", i), io::thin_rows(data, kPointsPerCurve));
      script += io::gnuplot_datablock(
          fmt::format("m{}", i),
          model_curve(a.law(), a.fit.v0, a.entry_depth, a.entry_depth, data.back()[0], 100));
      const int colour = colours.take(runs[i]);
      plots += fmt::format(
          "{}$d{} using 1:2 with points pt 7 ps 0.35 lc {} notitle, "
          "$m{} using 1:2 with lines lw 2 lc {} title {}",
          plots.empty() ? "" : ", ", i, colour, i, colour,
          io::gnuplot_quote(series_title(runs[i], colour, speeds)));
    }
    script +=
        fmt::format("set title {}\nplot {}\n",
                    io::gnuplot_quote(runs[g.runs.front()].material.empty()
                                          ? group_title(g)
                                          : runs[g.runs.front()].material + ", " + group_title(g)),
                    plots);
  }
  return script + "unset multiplot\n";
}

// Fig. 3: C_gd against v0, one panel per bed, with the bands at 1 and 1 + e across the whole
// axis, each gravity group's k/v0 + C∞ fit and the averaged one; keys below the panels.
std::string cgd_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws,
                       const SummaryOptions& options) {
  const double e = options.restitution, w = options.band_halfwidth;
  double v_max = 0.0, c_max = (1.0 + e) * (1.0 + w);
  for (const DragGroup& g : laws.groups)
    for (std::size_t i : g.runs) {
      v_max = std::max(v_max, runs[i].analysis->fit.v0);
      c_max = std::max(c_max, runs[i].analysis->cgd + runs[i].analysis->cgd_err);
    }
  const std::vector<BedPanel> panels = bed_panels(runs, laws);
  std::string script = fmt::format(
      "set multiplot layout 1,{}\nset grid\nset key below left Left reverse font ',9' "
      "maxcols 1\nset xlabel 'v_0 (m/s)'\nset ylabel 'C_{{gd}}'\nset xrange [0:{}]\n"
      "set yrange [0:{}]\nset samples 400\n"
      "set object 1 rect from graph 0, first {} to graph 1, first {} fc rgb '#cfe0f5' "
      "fs solid 0.5 noborder behind\n"
      "set object 2 rect from graph 0, first {} to graph 1, first {} fc rgb '#f5dccf' "
      "fs solid 0.5 noborder behind\n",
      std::max<std::size_t>(panels.size(), 1), round_up(1.1 * std::max(v_max, 1e-6)),
      round_up(1.1 * c_max), 1.0 - w, 1.0 + w, (1.0 + e) * (1.0 - w), (1.0 + e) * (1.0 + w));
  for (const BedPanel& panel : panels) {
    std::string plots;
    for (std::size_t k : panel.groups) {
      const DragGroup& g = laws.groups[k];
      std::vector<std::vector<double>> rows;
      for (std::size_t i : g.runs)
        rows.push_back(
            {runs[i].analysis->fit.v0, runs[i].analysis->cgd, runs[i].analysis->cgd_err});
      script += io::gnuplot_datablock(fmt::format("g{}", k), rows);
      plots += fmt::format("{}$g{} using 1:2:3 with yerrorbars pt {} ps 1.2 lc {} title {}",
                           plots.empty() ? "" : ", ", k, 5 + 2 * (k % 6), k + 1,
                           io::gnuplot_quote(group_title(g)));
      if (g.g_tilde > 0 && g.inverse_speed)
        plots += fmt::format(
            ", {}/x + {} lw 1.5 lc {} title {}", g.inverse_speed->slope, g.inverse_speed->intercept,
            k + 1,
            io::gnuplot_quote(fmt::format("g̃ = {:.3g}: k = {:.2f} m/s, C_∞ = {:.2f}", g.g_tilde,
                                          g.inverse_speed->slope, g.inverse_speed->intercept)));
    }
    if (laws.k && laws.c_inf)
      plots += fmt::format(", {}/x + {} dt 2 lw 2 lc rgb '#303030' title {}", laws.k->mean,
                           laws.c_inf->mean,
                           io::gnuplot_quote(fmt::format("averaged: k = {:.2f} m/s, C_∞ = {:.2f}",
                                                         laws.k->mean, laws.c_inf->mean)));
    plots += ", 1 dt 3 lc rgb '#204080' title 'ideal momentum transfer, 1'";
    plots += fmt::format(", {} dt 4 lc rgb '#a04020' title '1 + e'", 1.0 + e);
    script += fmt::format("set title {}\nplot {}\n", io::gnuplot_plain(panel.title), plots);
  }
  return script + "unset multiplot\n";
}

// Fig. 4: F_d0/A against ρ_b v² for the microgravity runs, one panel per bed, each with the line
// through zero pooled over all of them; a speed's colour as in Fig. 2, the keys below the panels.
std::string stress_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws,
                          const ScalingOptions& scaling) {
  const SpeedColours speeds(runs);
  struct Panel {
    std::string title;
    std::vector<std::size_t> runs;
  };
  std::vector<Panel> panels;
  double x_max = 0.0, y_max = 0.0;
  for (const BedPanel& bed : bed_panels(runs, laws)) {
    Panel panel{bed.title, {}};
    for (std::size_t k : bed.groups)
      for (std::size_t i : laws.groups[k].runs) {
        if (!runs[i].analysis || !is_microgravity(runs[i].g_tilde, scaling)) continue;
        const StressLine& s = runs[i].analysis->stress;
        if (s.stress.empty()) continue;
        panel.runs.push_back(i);
        x_max =
            std::max(x_max, *std::max_element(s.energy_density.begin(), s.energy_density.end()));
        y_max = std::max(y_max, *std::max_element(s.stress.begin(), s.stress.end()));
      }
    if (!panel.runs.empty()) panels.push_back(std::move(panel));
  }
  std::string script =
      "set grid\nset key below left Left reverse maxcols 1 font ',9'\n"
      "set xlabel 'ρ_b v^2 (Pa)'\nset ylabel 'F_{d0}/A (Pa)'\n";
  if (panels.empty()) {  // no microgravity run: an empty frame that says so, not a gnuplot error
    return script +
           "set xrange [0:1]\nset yrange [0:1]\nset label 1 'no runs at g = 0' at 0.5,0.5 "
           "center\nplot NaN notitle\n";
  }
  script += fmt::format("set multiplot layout 1,{}\nset xrange [0:{}]\nset yrange [0:{}]\n",
                        panels.size(), round_up(1.05 * std::max(x_max, 1e-12)),
                        round_up(1.05 * std::max(y_max, 1e-12)));
  for (const Panel& panel : panels) {
    std::string plots;
    PanelColours colours(speeds);
    for (std::size_t i : panel.runs) {
      const StressLine& s = runs[i].analysis->stress;
      std::vector<std::vector<double>> rows;
      for (std::size_t k = 0; k < s.stress.size(); ++k)
        rows.push_back({s.energy_density[k], s.stress[k]});
      script += io::gnuplot_datablock(fmt::format("s{}", i), io::thin_rows(rows, kPointsPerCurve));
      const int colour = colours.take(runs[i]);
      plots += fmt::format("{}$s{} using 1:2 with points pt 7 ps 0.45 lc {} title {}",
                           plots.empty() ? "" : ", ", i, colour,
                           io::gnuplot_quote(series_title(runs[i], colour, speeds)));
    }
    if (laws.stress_through_zero)
      plots +=
          fmt::format(", {}*x dt 2 lw 2 lc rgb '#303030' title {}", laws.stress_through_zero->slope,
                      io::gnuplot_quote(fmt::format("all beds: slope {:.3f} ± {:.3f}",
                                                    laws.stress_through_zero->slope,
                                                    laws.stress_through_zero->slope_err)));
    script += fmt::format("set title {}\nplot {}\n", io::gnuplot_plain(panel.title), plots);
  }
  return script + "unset multiplot\n";
}

// Fig. 5: F_p/ρ_b against v0 per g̃ with the power laws, log–log, the key below.
std::string peak_script(const std::vector<RunRecord>& runs, const ScalingLaws& laws) {
  std::string script, plots;
  std::vector<double> gravities;
  for (const RunRecord& run : runs)
    if (run.analysis &&
        std::find(gravities.begin(), gravities.end(), run.g_tilde) == gravities.end())
      gravities.push_back(run.g_tilde);
  double x_lo = INFINITY, x_hi = 0.0, y_lo = INFINITY, y_hi = 0.0;
  for (std::size_t k = 0; k < gravities.size(); ++k) {
    std::vector<std::vector<double>> rows;
    for (const RunRecord& run : runs)
      if (run.analysis && run.g_tilde == gravities[k] && run.analysis->peak.force > 0.0) {
        const double v0 = run.analysis->fit.v0;
        const double y = run.analysis->peak.force / run.analysis->bulk_density;
        rows.push_back({v0, y});
        x_lo = std::min(x_lo, v0), x_hi = std::max(x_hi, v0);
        y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
      }
    if (rows.empty()) continue;
    script += io::gnuplot_datablock(fmt::format("p{}", k), rows);
    plots += fmt::format("{}$p{} using 1:2 with points pt {} ps 1.3 lc {} title {}",
                         plots.empty() ? "" : ", ", k, 5 + 2 * (k % 6), k + 1,
                         io::gnuplot_quote(fmt::format("g̃ = {:.3g}", gravities[k])));
  }
  for (std::size_t k = 0; k < laws.peaks.size(); ++k) {
    const PeakLaw& p = laws.peaks[k];
    const auto it = std::find(gravities.begin(), gravities.end(), p.g_tilde);
    plots += fmt::format(", {}*(x/{})**{} lw 2 lc {} title {}", p.w, laws.peak_reference_speed,
                         p.beta, (it - gravities.begin()) + 1,
                         io::gnuplot_quote(fmt::format("g̃ = {:.3g}: β = {:.2f} ± {:.2f}", p.g_tilde,
                                                       p.beta, p.beta_err)));
  }
  if (plots.empty()) plots = "NaN notitle";
  script +=
      "set grid\nset key below left Left reverse maxcols 1 font ',9'\nset logscale xy\n"
      "set xtics (0.1, 0.2, 0.3, 0.5, 0.7, 1, 1.5, 2, 3, 5, 7, 10)\nset format y '%g'\n"
      "set xlabel 'v_0 (m/s)'\nset ylabel 'F_p/ρ_b (N m^3/kg)'\n";
  if (x_hi > 0 && y_hi > 0) {
    script += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", x_lo / 1.25, x_hi * 1.25,
                          y_lo / 1.5, y_hi * 1.5);
    // Labels at 1, 2 and 5 per decade: a log axis with one label per decade is hard to read.
    std::vector<std::string> tics;
    for (int n = static_cast<int>(std::floor(std::log10(y_lo / 1.5)));
         n <= static_cast<int>(std::ceil(std::log10(y_hi * 1.5))); ++n)
      for (double m : {1.0, 2.0, 5.0}) tics.push_back(fmt::format("{:g}", m * std::pow(10.0, n)));
    script += fmt::format("set ytics ({})\n", fmt::join(tics, ", "));
  }
  return script + "plot " + plots + "\n";
}

// Beyond the paper: κ against g̃ per bed, the runs and the line through zero.
std::string kappa_script(const ScalingLaws& laws) {
  std::string script, plots;
  double g_hi = 0.0, kappa_hi = 0.0;
  for (std::size_t k = 0; k < laws.kappa_laws.size(); ++k) {
    const KappaLaw& law = laws.kappa_laws[k];
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < law.g_tilde.size(); ++i) {
      rows.push_back({law.g_tilde[i], law.kappa[i]});
      g_hi = std::max(g_hi, law.g_tilde[i]);
      kappa_hi = std::max(kappa_hi, law.kappa[i]);
    }
    script += io::gnuplot_datablock(fmt::format("k{}", k), rows);
    const std::string name = law.material.empty() ? "" : law.material + ": ";
    plots += fmt::format(
        "{}$k{} using 1:2 with points pt {} ps 1.3 lc {} title {}, {}*x lw 2 lc {} title {}",
        plots.empty() ? "" : ", ", k, 5 + 2 * (k % 6), k + 1, io::gnuplot_quote(name + "runs"),
        law.line.slope, k + 1,
        io::gnuplot_quote(fmt::format("{}κ = ({:.3f} ± {:.3f} N/m) g̃", name, law.line.slope,
                                      law.line.slope_err)));
  }
  script += fmt::format(
      "set grid\nset key top left Left reverse font ',10'\nset xlabel 'g̃ = g/g_{{Earth}}'\n"
      "set ylabel 'κ (N/m)'\nset xrange [0:{}]\nset yrange [0:{}]\n",
      1.1 * g_hi, 1.25 * kappa_hi);
  return script + "plot " + plots + "\n";
}

}  // namespace

std::vector<SummaryFigure> summary_figure_scripts(const std::vector<RunRecord>& runs,
                                                  const ScalingLaws& laws,
                                                  const SummaryOptions& options) {
  std::vector<SummaryFigure> figures;
  const int rows = static_cast<int>((laws.groups.size() + 1) / 2);
  const int beds = static_cast<int>(std::max<std::size_t>(bed_panels(runs, laws).size(), 1));
  const int panel_width = std::max(620 * beds, 900);
  figures.push_back({"fig2_vz", vz_script(runs, laws), 1200, std::max(450, 380 * rows)});
  figures.push_back({"fig3_cgd", cgd_script(runs, laws, options), panel_width, 720});
  figures.push_back({"fig4_stress", stress_script(runs, laws, options.scaling), panel_width, 720});
  figures.push_back({"fig5_peak", peak_script(runs, laws), 800, 750});
  if (!laws.kappa_laws.empty()) figures.push_back({"fig6_kappa", kappa_script(laws), 800, 600});
  return figures;
}

std::vector<std::filesystem::path> write_summary_figures(const std::vector<RunRecord>& runs,
                                                         const ScalingLaws& laws,
                                                         const SummaryOptions& options,
                                                         const std::filesystem::path& out_dir) {
  // Colours by index: a speed, a run that shares a panel's speed, a group or a gravity never
  // needs more linetypes than these.
  const int linetypes = static_cast<int>(8 + runs.size() + laws.groups.size());
  std::vector<std::filesystem::path> files;
  for (const SummaryFigure& figure : summary_figure_scripts(runs, laws, options)) {
    const std::vector<std::filesystem::path> more = render(figure, linetypes, out_dir);
    files.insert(files.end(), more.begin(), more.end());
  }
  return files;
}

}  // namespace gdrag::analysis
