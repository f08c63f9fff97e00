#pragma once
// SIGINT and SIGTERM as requests: the handler only raises a flag, and the long loops (settling,
// relaxation, the impact, a plain run) look at it between chunks of steps and throw Interrupted.
// The stack then unwinds as for an error: every file being written is removed unfinished, and
// what was already written (stage checkpoints, finished outputs) stays whole. A second signal
// ends gdrag at once.
#include <exception>
#include <string>

namespace gdrag {

class Interrupted : public std::exception {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  int signal_;
  std::string message_;
};

void install_interrupt_handlers();
// For a host that runs gdrag more than once (the Python module): the handlers for the length of
// one call, the host's own restored after it, and the flag cleared.
class ScopedInterruptHandlers {
 public:
  ScopedInterruptHandlers();
  ~ScopedInterruptHandlers();
  ScopedInterruptHandlers(const ScopedInterruptHandlers&) = delete;
  ScopedInterruptHandlers& operator=(const ScopedInterruptHandlers&) = delete;

 private:
  void (*previous_interrupt_)(int);
  void (*previous_terminate_)(int);
};
bool interrupt_requested();
// The signal that asked (SIGINT or SIGTERM), or 0.
int interrupt_signal();
// Throws Interrupted when a signal has asked for it.
void throw_if_interrupted();

}  // namespace gdrag
