#include "gdrag/scenario/rank_agreement.hpp"

#include <array>
#include <csignal>

#include "gdrag/core/interrupt.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag::scenario {

StopRequests agreed(StopRequests mine) {
  const parallel::Communicator& world = parallel::Communicator::world();
  if (!world.distributed()) return mine;
  std::array<double, 2> asked{mine.checkpoint ? 1.0 : 0.0, mine.interrupt ? 1.0 : 0.0};
  world.max(asked);
  return {asked[0] > 0, asked[1] > 0};
}

void stop_if_interrupted(const StopRequests& requests) {
  if (requests.interrupt) throw Interrupted(interrupt_signal() != 0 ? interrupt_signal() : SIGTERM);
}

}  // namespace gdrag::scenario
