// gdrag: git-style subcommands, one per NAME_command.cpp (see command_registry.hpp).
#include <csignal>

#include <CLI/CLI.hpp>

#include "gdrag/cli/command_registry.hpp"
#include "gdrag/core/interrupt.hpp"
#include "gdrag/core/version.hpp"
#include "gdrag/parallel/communicator.hpp"

int main(int argc, char** argv) {
  // Under mpirun or srun each rank is one of the run's processes (docs/parallel.md).
  const gdrag::parallel::Session mpi(argc, argv);
  // Past a file-size limit (ulimit -f, a quota) a write then fails with EFBIG, which the atomic
  // writer reports and cleans up after, instead of the signal killing gdrag mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  gdrag::install_interrupt_handlers();
  CLI::App app{
      "gdrag: projectile impacts into granular media at any gravity.\n"
      "Simulate (DEM), process experiments (IMU, camera) and fit drag laws in one tool.",
      "gdrag"};
  app.set_version_flag("--version", std::string("gdrag ") + gdrag::kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);
  gdrag::cli::add_all_commands(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
