#include "gdrag/core/interrupt.hpp"

#include <csignal>

namespace gdrag {
namespace {

volatile std::sig_atomic_t requested_signal = 0;

extern "C" void request_interrupt(int signal) {
  requested_signal = signal;
  std::signal(signal, SIG_DFL);  // the next one is not asked but obeyed
}

}  // namespace

Interrupted::Interrupted(int signal)
    : signal_(signal), message_(signal == SIGINT ? "interrupted (SIGINT)" : "stopped (SIGTERM)") {}

void install_interrupt_handlers() {
  std::signal(SIGINT, request_interrupt);
  std::signal(SIGTERM, request_interrupt);
}

ScopedInterruptHandlers::ScopedInterruptHandlers()
    : previous_interrupt_(std::signal(SIGINT, request_interrupt)),
      previous_terminate_(std::signal(SIGTERM, request_interrupt)) {
  requested_signal = 0;
}

ScopedInterruptHandlers::~ScopedInterruptHandlers() {
  std::signal(SIGINT, previous_interrupt_);
  std::signal(SIGTERM, previous_terminate_);
  requested_signal = 0;
}

bool interrupt_requested() {
  return requested_signal != 0;
}

int interrupt_signal() {
  return requested_signal;
}

void throw_if_interrupted() {
  if (requested_signal != 0) throw Interrupted(requested_signal);
}

}  // namespace gdrag
