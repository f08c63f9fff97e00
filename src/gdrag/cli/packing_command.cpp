// `gdrag packing CHECKPOINT --out FILE.csv`: a checkpoint's particles as a packing CSV, the
// format `[bed] from` reads, to start other runs or other codes from a bed prepared here.
#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/packing_file.hpp"

namespace gdrag::cli {

void add_packing_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "packing", "Write a checkpoint's particles as a packing CSV (x,y,z,radius,vx,vy,vz)");
  struct Arguments {
    std::filesystem::path checkpoint, out;
  };
  auto args = std::make_shared<Arguments>();
  command->add_option("checkpoint", args->checkpoint, "A .gdck written by gdrag run or prepare")
      ->required();
  command->add_option("--out", args->out, "The CSV to write")->required();
  set_action(*command, [args] {
    const scenario::Checkpoint checkpoint = scenario::read_checkpoint(args->checkpoint);
    scenario::write_packing_csv(args->out, checkpoint.engine.particles());
    fmt::print("gdrag packing: {} particles of {} written to {}\n",
               checkpoint.engine.particles().size(), args->checkpoint.string(), args->out.string());
  });
}

}  // namespace gdrag::cli
