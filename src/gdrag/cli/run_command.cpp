// `gdrag run CONFIG --out DIR`: a plain simulation (particles and walls) or, for a config with
// [container], [bed] count/fill_height/checkpoint, [relaxation] or [projectile], an impact
// (docs/impact.md).
#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/cli/impact_report.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/run.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::cli {
namespace {

struct RunArguments {
  std::string config;
  scenario::RunOptions run;
  std::string from;
  std::vector<std::string> overrides;
  bool quiet = false;
};

void run_plain(const io::ConfigDocument& document, const RunArguments& args) {
  const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
  document.root().reject_unknown_keys();
  const scenario::RunResult result = scenario::run_simulation(spec, args.run);
  if (!parallel::Communicator::world().root()) return;  // rank 0 speaks for the run
  fmt::print(
      "gdrag run: {} particles, {} walls, dt = {:.4g} s ({:.3g} of the Rayleigh time), {} "
      "steps\n",
      spec.particles.size(), spec.walls.size(), spec.engine.dt, spec.engine.dt / spec.rayleigh_time,
      result.steps);
  const int ranks = result.summary["ranks"].get<int>();
  fmt::print(
      "  simulated {:.6g} s in {:.3f} s wall time on {}{} threads: {:.3g} particle-steps/s\n",
      result.simulated_time, result.wall_time,
      ranks > 1 ? fmt::format("{} ranks × ", ranks) : std::string(),
      result.summary["threads"].get<int>(), result.particle_steps_per_second);
  fmt::print("  wrote {}/particles.csv and summary.json\n", args.run.out_dir.string());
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
  add_override_option(*command, args->overrides);
  command->add_flag("--quiet", args->quiet, "No progress bar on stderr");
  command->add_flag("--resume", args->run.resume,
                    "Continue the interrupted run in --out from its newest checkpoint (same "
                    "config and --from; the threads may differ)");
  set_action(
      *command,
      [args] {
        const io::ConfigDocument document = load_config(args->config, args->overrides);
        if (scenario::is_impact_config(document)) {
          run_impact_and_report(document,
                                impact_options(args->run.out_dir, args->run.threads, args->from,
                                               args->quiet, args->run.resume),
                                ImpactStages::all);
        } else {
          if (!args->from.empty())
            fail(
                "--from: '{}' is not an impact config ([container], [bed] count, fill_height or "
                "checkpoint, [relaxation] or [projectile])",
                args->config);
          run_plain(document, *args);
        }
      },
      Ranks::many);
}

}  // namespace gdrag::cli
