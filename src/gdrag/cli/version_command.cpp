#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/version.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag::cli {

void add_version_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("version", "Print the version and the build's features");
  set_action(*command, [] {
    fmt::print("gdrag {}\n", kVersion);
#ifdef _OPENMP
    fmt::print("OpenMP: {}\n", _OPENMP);
#endif
    fmt::print("Python module: {}\n", kPythonModule);
    fmt::print("MPI: {}\n", parallel::built_with_mpi()
                                ? "built in (`mpirun -np N gdrag run|bench ...` spreads a plain "
                                  "run over N ranks, docs/parallel.md)"
                                : "not built (apt install libopenmpi-dev openmpi-bin, then "
                                  "configure again)");
  });
}

}  // namespace gdrag::cli
