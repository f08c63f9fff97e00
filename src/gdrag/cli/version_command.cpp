#include <fmt/format.h>

#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/version.hpp"

namespace gdrag::cli {

void add_version_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("version", "Print the version and the build's features");
  set_action(*command, [] {
    fmt::print("gdrag {}\n", kVersion);
#ifdef _OPENMP
    fmt::print("OpenMP: {}\n", _OPENMP);
#endif
    fmt::print("Python module: {}\n", kPythonModule);
  });
}

}  // namespace gdrag::cli
