#include "gdrag/cli/cli_support.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/core/interrupt.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag::cli {

namespace {

// An error on one rank of several: the others may be waiting for it, so it ends them all.
// Rank 0 says it at once; another rank waits a moment first, so that an error every rank meets
// (a bad config) is said once, by rank 0, before the run ends; one met by one rank alone is
// still said, by that rank, and the run ends within seconds either way.
[[noreturn]] void end_every_rank(const std::string& message, int code) {
  const parallel::Communicator& world = parallel::Communicator::world();
  if (!world.root()) std::this_thread::sleep_for(std::chrono::seconds(2));
  const std::string where =
      world.root() ? std::string() : fmt::format(" (rank {} of {})", world.rank(), world.size());
  fmt::print(stderr, "gdrag{}: {}\n", where, message);
  std::fflush(stderr);
  world.abort(code);
}

}  // namespace

int guarded(const std::function<void()>& body) {
  const bool spread = parallel::Communicator::world().distributed();
  try {
    body();
    return 0;
  } catch (const UserError& error) {
    if (spread) end_every_rank(fmt::format("error: {}", error.what()), 1);
    fmt::print(stderr, "gdrag: error: {}\n", error.what());
    return 1;
  } catch (const Interrupted& interrupted) {
    // Spread over ranks, all stop together (they agree on it), and rank 0 says so. The others
    // wait for it: a rank that exits with a non-zero code makes mpirun kill the rest, rank 0
    // among them, which may still be writing the checkpoint.
    const parallel::Communicator& world = parallel::Communicator::world();
    if (spread && !world.root()) {
      world.barrier();
      return 128 + interrupted.signal();
    }
    fmt::print(stderr,
               "gdrag: {}: every file written is whole; `gdrag run` and `gdrag prepare` go on "
               "from the checkpoint just written with the same command and --resume, "
               "`gdrag campaign` with the same command\n",
               interrupted.what());
    std::fflush(stderr);
    if (spread) world.barrier();
    return 128 + interrupted.signal();
  } catch (const std::exception& error) {
    if (spread) end_every_rank(fmt::format("internal error (please report): {}", error.what()), 3);
    fmt::print(stderr, "gdrag: internal error (please report): {}\n", error.what());
    return 3;
  }
}

void set_action(CLI::App& command, std::function<void()> body, Ranks ranks) {
  command.callback([body = std::move(body), ranks, name = command.get_name()] {
    const int code = guarded([&] {
      const parallel::Communicator& world = parallel::Communicator::world();
      if (ranks == Ranks::one && world.distributed())
        fail(
            "gdrag {} runs as one process, not on {} ranks: start it without mpirun or srun "
            "(`gdrag run`, `gdrag prepare` and `gdrag bench` spread over ranks)",
            name, world.size());
      body();
    });
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace gdrag::cli
