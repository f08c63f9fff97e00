#include <fmt/format.h>

#include <algorithm>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/cli/impact_report.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/config.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/impact_run.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/run.hpp"
#include "gdrag/scenario/simulation_spec.hpp"

namespace gdrag::cli {

void add_bench_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "bench", "Time N steps of a config's state (last line: particle-steps/s: X)");
  struct Options {
    std::string config;
    std::uint64_t steps = 2000;
    std::uint64_t warmup = 200;
    int threads = 0;
    std::string from;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  command->add_option("config", o->config, "The config (TOML) whose initial state is timed")
      ->required();
  command->add_option("--steps", o->steps, "Timed steps")->capture_default_str();
  command->add_option("--warmup", o->warmup, "Untimed steps first")->capture_default_str();
  command->add_option("--threads", o->threads, "OpenMP threads (default: all cores)");
  command->add_option(
      "--from", o->from,
      "Impact configs: the bed checkpoint to time, the projectile launched (else the "
      "bed as built, before it settles)");
  add_override_option(*command, o->overrides);
  set_action(
      *command,
      [o] {
        const io::ConfigDocument document = load_config(o->config, o->overrides);
        scenario::BenchResult r;
        if (scenario::is_impact_config(document)) {
          const scenario::ImpactSpec spec = scenario::read_impact_spec(document);
          document.root().reject_unknown_keys();
          std::optional<std::filesystem::path> from;
          if (!o->from.empty()) from = o->from;
          r = scenario::bench_impact(spec, from, o->steps, o->warmup, o->threads);
        } else {
          if (!o->from.empty()) fail("--from: '{}' is not an impact config", o->config);
          const scenario::SimulationSpec spec = scenario::read_simulation_spec(document);
          document.root().reject_unknown_keys();
          r = scenario::bench_simulation(spec, o->steps, o->warmup, o->threads);
        }
        if (!parallel::Communicator::world().root()) return;  // rank 0 speaks for the run
        fmt::print(
            "gdrag bench: {} particles, {} steps after {} warm-up, {}{} threads, dt = {:.4g} s\n",
            r.particles, r.steps, o->warmup,
            r.ranks > 1 ? fmt::format("{} ranks × ", r.ranks) : std::string(), r.threads, r.dt);
        fmt::print(
            "  {:.3f} s wall time; {} list rebuilds, {} large-list refreshes; {} steps drifted in "
            "the "
            "pair pass; {} contacts at the end\n",
            r.wall_time, r.neighbors.rebuilds, r.neighbors.large_refreshes, r.drifts_in_pair_pass,
            r.contacts);
        for (std::size_t rank = 0; rank < r.profile.size(); ++rank) {
          const scenario::BenchResult::RankProfile& p = r.profile[rank];
          fmt::print(
              "  rank {}: {} grains, {} ghosts ({:.1f} %); {:.0f} bytes and {:.1f} messages sent a "
              "step; {:.3f} s ({:.1f} %) in communication and waiting\n",
              rank, p.owned, p.ghosts, 100.0 * p.ghosts / std::max<double>(p.owned, 1),
              p.bytes_per_step, p.messages_per_step, p.seconds_communicating,
              100.0 * p.seconds_communicating / std::max(r.wall_time, 1e-30));
        }
        fmt::print("particle-steps/s: {:.4g}\n", r.particle_steps_per_second);
      },
      Ranks::many);
}

}  // namespace gdrag::cli
