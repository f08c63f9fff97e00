// `gdrag prepare CONFIG --out DIR`: the bed of an impact config alone (deposition, settling,
// relaxation), leaving DIR/prepared.gdck and DIR/relaxed.gdck for later `gdrag run --from`.
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/cli/impact_report.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/scenario/impact_spec.hpp"

namespace gdrag::cli {

void add_prepare_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "prepare", "Prepare and relax an impact config's bed only; write its checkpoints");
  struct Arguments {
    std::string config;
    std::filesystem::path out_dir;
    int threads = 0;
    std::vector<std::string> overrides;
    bool quiet = false;
    bool resume = false;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("config", args->config, "The impact config (TOML)")->required();
  command->add_option("--out", args->out_dir, "Output folder (checkpoints, summary.json)")
      ->required();
  command->add_option("--threads", args->threads, "OpenMP threads (default: all cores)");
  add_override_option(*command, args->overrides);
  command->add_flag("--quiet", args->quiet, "No progress bar on stderr");
  command->add_flag("--resume", args->resume,
                    "Continue the interrupted preparation in --out from its newest checkpoint "
                    "(same config; the threads may differ)");
  set_action(
      *command,
      [args] {
        const io::ConfigDocument document = load_config(args->config, args->overrides);
        if (!scenario::is_impact_config(document))
          fail("{}: not an impact config (it has no [container], [bed] to prepare or [projectile])",
               args->config);
        run_impact_and_report(
            document, impact_options(args->out_dir, args->threads, "", args->quiet, args->resume),
            ImpactStages::bed_only);
      },
      Ranks::many);
}

}  // namespace gdrag::cli
