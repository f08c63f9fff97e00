#pragma once
// What every subcommand shares: running its body so that user errors become one clear line on
// stderr and exit code 1.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace gdrag::cli {

// Exit codes: 0 success, 1 bad input or a failed run (UserError), 2 usage error (CLI11), 3 bug.
int guarded(const std::function<void()>& body);

// Whether a command steps one simulation spread over MPI ranks (docs/parallel.md); under
// mpirun or srun the others refuse to start, rather than run once per rank.
enum class Ranks { one, many };
// Sets the command's callback so that it runs `body` through guarded() and exits with its code.
void set_action(CLI::App& command, std::function<void()> body, Ranks ranks = Ranks::one);

}  // namespace gdrag::cli
