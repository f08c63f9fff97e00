// `gdrag predict`: the drag law's forward model (see docs/analysis.md).
#include <fmt/format.h>

#include "gdrag/analysis/figures.hpp"
#include "gdrag/analysis/prediction.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::cli {

void add_predict_command(CLI::App& app) {
  auto in = std::make_shared<analysis::PredictionInput>();
  auto out = std::make_shared<std::string>();
  auto plot = std::make_shared<std::string>();
  auto table = std::make_shared<std::string>();
  auto bed = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "predict", "Forward model: v(z), z(t), stopping depth and time from the drag law");
  cmd->add_option("--gravity", in->gravity, "gravity, m/s^2")->required();
  cmd->add_option("--bulk-density", in->bulk_density, "bed bulk density, kg/m^3")->required();
  cmd->add_option("--diameter", in->diameter, "projectile diameter, m")->required();
  cmd->add_option("--mass", in->mass, "projectile mass, kg")->required();
  cmd->add_option("--v0", in->v0, "impact speed, m/s")->required();
  cmd->add_option("--cgd", in->cgd, "drag coefficient (default: the paper's law)");
  cmd->add_option("--k", in->k, "k of C'_gd = k/v0 + C_inf, m/s (default 2.1)");
  cmd->add_option("--cinf", in->c_inf, "C_inf of C'_gd = k/v0 + C_inf (default 1.3)");
  cmd->add_option("--kappa", in->kappa, "depth term, N/m (needed with gravity)");
  cmd->add_option("--table", *table,
                  "a `gdrag summarize` summary.json: use the law gdrag measured there, "
                  "interpolated to this gravity, instead of the paper's");
  cmd->add_option("--bed", *bed, "which bed (material label) of --table");
  cmd->add_option("--depth", in->depth, "report when this depth is reached, m");
  cmd->add_option("--dt", in->interval, "s between output rows");
  cmd->add_option("--out", *out, "write time,depth,speed,acceleration (CSV)");
  cmd->add_option("--plot", *plot, "draw v(z) and z(t) (.png or .svg)");
  set_action(*cmd, [in, out, plot, table, bed] {
    if (!table->empty()) {
      in->measured = analysis::interpolate_measured_law(analysis::read_measured_law(*table, *bed),
                                                        in->gravity / in->earth_gravity);
      const double ratio = in->bulk_density / in->measured->bulk_density;
      if (ratio < 0.9 || ratio > 1.1)
        fmt::print(stderr,
                   "warning: --bulk-density {} kg/m^3 differs by more than 10 % from the "
                   "measured bed's {:.4g} kg/m^3: its kappa is that bed's\n",
                   in->bulk_density, in->measured->bulk_density);
    } else if (!bed->empty()) {
      fail("--bed {} needs --table SUMMARY.json (the table it names a bed of)", *bed);
    }
    const analysis::Prediction p = analysis::predict_impact(*in);
    fmt::print("C_gd = {:.4g} ({}), gamma = {:.5g} kg/m, kappa = {:.4g} N/m\n", p.cgd, p.cgd_law,
               p.gamma, p.kappa);
    if (p.motion.stop_time)
      fmt::print("stops at depth {:.5g} m after {:.5g} s\n", *p.motion.stop_depth,
                 *p.motion.stop_time);
    else if (p.terminal_speed)
      fmt::print("never stops: the speed tends to the terminal {:.4g} m/s\n", *p.terminal_speed);
    else
      fmt::print("never stops: v = v0 exp(-gamma z / m), {:.4g} m/s at depth {:.4g} m\n",
                 p.motion.samples.back().speed, p.motion.samples.back().depth);
    if (in->depth) {
      if (p.time_to_depth)
        fmt::print("reaches depth {:.4g} m after {:.5g} s\n", *in->depth, *p.time_to_depth);
      else
        fmt::print("does not reach depth {:.4g} m\n", *in->depth);
    }
    if (!out->empty()) analysis::write_prediction(*out, p);
    if (!plot->empty())
      analysis::plot_prediction(
          p.motion,
          fmt::format("v_0 = {} m/s, g = {} m/s², C_{{gd}} = {:.3g}", in->v0, in->gravity, p.cgd),
          {*plot});
  });
}

}  // namespace gdrag::cli
