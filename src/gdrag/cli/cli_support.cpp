#include "gdrag/cli/cli_support.hpp"

#include <cstdlib>
#include <exception>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/core/interrupt.hpp"

namespace gdrag::cli {

int guarded(const std::function<void()>& body) {
  try {
    body();
    return 0;
  } catch (const UserError& error) {
    fmt::print(stderr, "gdrag: error: {}\n", error.what());
    return 1;
  } catch (const Interrupted& interrupted) {
    fmt::print(stderr,
               "gdrag: {}: every file written is whole; `gdrag run` and `gdrag prepare` go on "
               "from the checkpoint just written with the same command and --resume, "
               "`gdrag campaign` with the same command\n",
               interrupted.what());
    return 128 + interrupted.signal();
  } catch (const std::exception& error) {
    fmt::print(stderr, "gdrag: internal error (please report): {}\n", error.what());
    return 3;
  }
}

void set_action(CLI::App& command, std::function<void()> body) {
  command.callback([body = std::move(body)] {
    const int code = guarded(body);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace gdrag::cli
