// `gdrag run CONFIG --out DIR`: a plain simulation (issue 2) or, for a config with [container],
// [bed] count/fill_height/checkpoint, [relaxation] or [projectile], an impact (docs/impact.md).
#include <fmt/format.h>

#include "gdrag/analysis/trajectory_analysis.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/scenario/impact_run.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/run.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::cli {
namespace {

struct RunArguments {
  std::string config;
  scenario::RunOptions run;
  std::string from;
  bool quiet = false;
};

void run_plain(const io::ConfigDocument& document, const RunArguments& args) {
  const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
  document.root().reject_unknown_keys();
  const scenario::RunResult result = scenario::run_simulation(spec, args.run);
  fmt::print(
      "gdrag run: {} particles, {} walls, dt = {:.4g} s ({:.3g} of the Rayleigh time), {} "
      "steps\n",
      spec.particles.size(), spec.walls.size(), spec.engine.dt, spec.engine.dt / spec.rayleigh_time,
      result.steps);
  fmt::print("  simulated {:.6g} s in {:.3f} s wall time on {} threads: {:.3g} particle-steps/s\n",
             result.simulated_time, result.wall_time, result.summary["threads"].get<int>(),
             result.particle_steps_per_second);
  fmt::print("  wrote {}/particles.csv and summary.json\n", args.run.out_dir.string());
}

// The drag coefficient of the trajectory just written, or why there is none.
void print_drag(const std::filesystem::path& trajectory) {
  try {
    const analysis::TrajectoryAnalysis a =
        analysis::analyze_trajectory_file(trajectory, analysis::AnalysisOptions{});
    fmt::print("  drag (gdrag fit): C_gd = {:.3f} ± {:.3f}, gamma = {:.4g} kg/m over {} points\n",
               a.cgd, a.cgd_err, a.fit.gamma, a.fit.points);
  } catch (const UserError& e) {
    fmt::print("  drag: not fitted ({})\n", e.what());
  }
}

void run_impact(const io::ConfigDocument& document, const RunArguments& args) {
  const scenario::ImpactSpec spec = scenario::read_impact_spec(document);
  document.root().reject_unknown_keys();
  scenario::ImpactRunOptions options;
  options.out_dir = args.run.out_dir;
  options.threads = args.run.threads;
  if (!args.from.empty()) options.from_checkpoint = args.from;
  options.progress = args.quiet ? scenario::Progress::Mode::off : scenario::Progress::detect();
  const scenario::ImpactRunResult r = scenario::run_impact(spec, options);
  const io::Json& s = r.summary;
  const scenario::BedMetrics& bed = r.bed;
  fmt::print("gdrag run: {} grains, dt = {:.4g} s, {} threads\n", bed.grains, s["dt"].get<double>(),
             r.threads);
  for (const scenario::StageReport& stage : r.stages)
    fmt::print("  {:<7} {:.4g} s simulated in {:.1f} s: {}\n", stage.stage, stage.simulated_time,
               stage.wall_time, stage.ended_by);
  fmt::print(
      "  bed at launch: surface z = {:.4f} m, packing fraction {:.3f}, bulk density {:.1f} "
      "kg/m³, {} contacts\n",
      bed.surface_z, bed.packing_fraction, bed.bulk_density, bed.contacts);
  if (r.impact) {
    const scenario::ImpactOutcome& i = *r.impact;
    fmt::print("  impact: {} after {:.4g} s; penetration {:.4f} m (deepest {:.4f} m)\n",
               scenario::stop_reason_text(i.reason), i.stage.simulated_time, i.final_depth,
               i.max_depth);
    fmt::print("  speeds: v0 = {:.3f} m/s, at first contact {:.3f} m/s, at the end {:.3f} m/s\n",
               spec.projectile->v0, i.contact_speed, i.final_speed);
    print_drag(args.run.out_dir / "trajectory.csv");
  }
  fmt::print("  {:.1f} s wall time, {:.3g} particle-steps/s; wrote {}/summary.json{}\n",
             s["wall_time"].get<double>(), s["particle_steps_per_second"].get<double>(),
             args.run.out_dir.string(), r.impact ? ", trajectory.csv/.json" : "");
  for (const auto& checkpoint : r.checkpoints)
    fmt::print("  checkpoint {} (start later runs with --from)\n", checkpoint.string());
}

}  // namespace

void add_run_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "run", "Run a DEM simulation or an impact (bed, gravity protocol, projectile) from a config");
  auto args = std::make_shared<RunArguments>();
  command->add_option("config", args->config, "The simulation's config (TOML)")->required();
  command->add_option("--out", args->run.out_dir, "Output folder")->required();
  command->add_option("--threads", args->run.threads, "OpenMP threads (default: all cores)");
  command->add_option("--from", args->from,
                      "Impact configs: start from this bed checkpoint (prepared.gdck or "
                      "relaxed.gdck) instead of the config's bed");
  command->add_flag("--quiet", args->quiet, "No progress bar on stderr");
  set_action(*command, [args] {
    const io::ConfigDocument document = io::ConfigDocument::load(args->config);
    if (scenario::is_impact_config(document)) {
      run_impact(document, *args);
    } else {
      if (!args->from.empty())
        fail(
            "--from: '{}' is not an impact config ([container], [bed] count, fill_height or "
            "checkpoint, [relaxation] or [projectile])",
            args->config);
      run_plain(document, *args);
    }
  });
}

}  // namespace gdrag::cli
