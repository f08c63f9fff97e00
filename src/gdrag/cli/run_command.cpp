#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/scenario/run.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::cli {

void add_run_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("run", "Run a DEM simulation from a TOML config");
  auto config = std::make_shared<std::string>();
  auto options = std::make_shared<scenario::RunOptions>();
  command->add_option("config", *config, "The simulation's config (TOML)")->required();
  command->add_option("--out", options->out_dir, "Output folder (particles.csv, summary.json)")
      ->required();
  command->add_option("--threads", options->threads, "OpenMP threads (default: all cores)");
  set_action(*command, [config, options] {
    const io::ConfigDocument document = io::ConfigDocument::load(*config);
    const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
    document.root().reject_unknown_keys();
    const scenario::RunResult result = scenario::run_simulation(spec, *options);
    fmt::print(
        "gdrag run: {} particles, {} walls, dt = {:.4g} s ({:.3g} of the Rayleigh time), {} "
        "steps\n",
        spec.particles.size(), spec.walls.size(), spec.engine.dt,
        spec.engine.dt / spec.rayleigh_time, result.steps);
    fmt::print(
        "  simulated {:.6g} s in {:.3f} s wall time on {} threads: {:.3g} particle-steps/s\n",
        result.simulated_time, result.wall_time, result.summary["threads"].get<int>(),
        result.particle_steps_per_second);
    fmt::print("  wrote {}/particles.csv and summary.json\n", options->out_dir.string());
  });
}

}  // namespace gdrag::cli
