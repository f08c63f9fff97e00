#pragma once
// Running the `gdrag` binary under mpiexec, as CI does: as root, more ranks than cores, one
// thread each unless the command says otherwise. The ranks talk over TCP on the loopback: with
// more ranks than cores, Open MPI's shared-memory transport spins while it waits and a small
// impact on 3 ranks over 2 cores took 13 s, over TCP 2.7 s (the bits are the same either way).
// A run that hangs is ended by mpiexec after two minutes (MPIEXEC_TIMEOUT, exit code 110, its
// output so far kept), not by the test's timeout.
#include <cstddef>
#include <string>

#include <fmt/format.h>

namespace gdrag::test {

inline std::string mpiexec(int ranks, const std::string& args) {
  return fmt::format(
      "env OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl=self,tcp MPIEXEC_TIMEOUT=120 {} -n {} {} "
      "{}",
      GDRAG_MPIEXEC, ranks, GDRAG_BINARY, args);
}

// How often `part` occurs in `text` (a message every rank would print counts once per rank).
inline std::size_t occurrences(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1))
    ++count;
  return count;
}

}  // namespace gdrag::test
