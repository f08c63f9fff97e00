#pragma once
// Decisions that hang on a rank's own clock or signals: a checkpoint that is due after so many
// wall seconds, a stop that SIGTERM or SIGINT asks for. Spread over ranks, each rank may see
// them at another step, yet all must stop at the same one; so at steps every rank checks, all
// take the decision that any of them took. In one process they are as seen.
#include <cstdint>

namespace gdrag::scenario {

// Steps between two looks at the clock and the signals (and, spread over ranks, agreements):
// often enough that a run stops within a fraction of a second of SIGTERM, which matters under
// mpirun, which kills the ranks one second after passing the signal on (docs/parallel.md).
inline constexpr std::uint64_t kStepsBetweenLooks = 8;

struct StopRequests {
  bool checkpoint = false;  // a periodic checkpoint is due
  bool interrupt = false;   // a signal asks the run to stop
};

// Collective over the run's ranks (parallel::Communicator::world()).
StopRequests agreed(StopRequests mine);

// Throws Interrupted (for the signal this rank saw, else SIGTERM) when `requests` says so.
void stop_if_interrupted(const StopRequests& requests);

}  // namespace gdrag::scenario
