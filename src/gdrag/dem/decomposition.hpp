#pragma once
// How the grains are spread over the processes (MPI ranks) of one run: slabs of whole cell
// planes across the cell grid's slowest axis, each rank owning the grains of its planes and
// holding ghost copies of the grains in the plane on either side (a cell is as wide as any
// pair's reach, so one plane holds every partner an owned grain can have).
//
// The split keeps one process's bits. The grains are in the grid's cell order, plane by plane,
// so the global order is rank 0's owned grains, then rank 1's, …; each rank holds a contiguous
// piece of that order with its ghosts in the same order, builds the same pair rows for its
// owned grains (the half stencil finds the same partners, in the same order) and evaluates
// every pair it holds, keeping the shares for the grains it owns (a pair across a boundary is
// evaluated on both sides, the same arithmetic on the same inputs). So every owned grain sums
// the shares one process would sum, in the same order. Contact history travels with the grain
// that holds its pair's row (the lower index, as in one process) and is laid back onto the new
// list by the engine's own carrying; maxima (the grains' drift, which decides the rebuilds) are
// exact over ranks.
#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gdrag/core/bytes.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag::dem {

struct Decomposition {
  const parallel::Communicator* comm = nullptr;  // null: one process, nothing spread
  // Rank r owns the planes [first_plane[r], first_plane[r + 1]) of the grid.
  std::vector<std::int64_t> first_plane;
  // The grains owned here are [owned_begin, owned_end) of this rank's grains, the first of
  // them global_offset-th in the global order; the others are ghosts.
  std::uint32_t owned_begin = 0, owned_end = 0;
  std::uint64_t global_offset = 0;
  // Each grain's index in the global order, ghosts too (as of the last rebuild).
  std::vector<std::uint64_t> global_index;
  // The ranks beside this one: the owned grains it holds as ghosts, and its grains held here.
  struct Neighbor {
    int rank = 0;
    std::uint32_t send_begin = 0, send_end = 0;
    std::uint32_t receive_begin = 0, receive_end = 0;
    std::vector<double> sent, received;  // the ghost update's buffers, kept between steps
  };
  std::vector<Neighbor> neighbors;
  // The profile: bytes and messages this rank has sent (ghost updates and migrations) and the
  // wall time it spent in calls that talk to other ranks, waiting for them included.
  struct Traffic {
    std::uint64_t bytes_sent = 0, messages_sent = 0;
    double seconds_communicating = 0.0;
  };
  Traffic traffic;
  template <class Call>
  void timed(Call&& call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    traffic.seconds_communicating +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  bool active() const { return comm != nullptr; }
  // Whether the grains have been sent to their ranks (by the first rebuild after the spread, or
  // at once for an engine that had its lists); until then rank 0 holds them all.
  bool split() const { return !first_plane.empty() && first_plane.back() > 0; }
  int rank() const { return comm->rank(); }
  // The rank that owns a plane (the last of the ranks whose range holds it).
  int owner_of(std::int64_t plane) const;
  std::int64_t first_of(int rank) const { return first_plane[rank]; }
  std::int64_t end_of(int rank) const { return first_plane[rank + 1]; }
};

// Flags of the grains across the boundaries (adaptive activity's marks, states and swept rows),
// one number a grain on the wire: each neighbor's values of the owned grains it holds as ghosts
// into those ghosts here; and the reverse, each ghost's value here OR-ed into its owner's.
void copy_to_ghosts(Decomposition& d, std::span<std::uint8_t> values);
void copy_to_ghosts(Decomposition& d, std::span<std::uint16_t> values);
void or_into_owners(Decomposition& d, std::span<std::uint8_t> values);

// At rank 0: list by list, every rank's `mine[l]` laid end to end in rank order (the global
// order, where each rank holds its piece of it); elsewhere empty. Every rank passes the same
// number of lists. Plain data only (core/bytes.hpp).
template <class T>
std::vector<std::vector<T>> gather_in_rank_order(const parallel::Communicator& comm,
                                                 const std::vector<std::vector<T>>& mine) {
  std::string bytes;
  ByteWriter w(bytes);
  for (const std::vector<T>& list : mine) w.vector(list);
  const std::vector<std::string> parts = comm.gather(bytes);
  std::vector<std::vector<T>> all;
  if (!comm.root()) return all;
  all.resize(mine.size());
  for (const std::string& part : parts) {
    ByteReader r(part, "the lists of a rank");
    for (std::vector<T>& list : all) {
      const std::vector<T> more = r.template vector<T>(std::uint64_t{1} << 34);
      list.insert(list.end(), more.begin(), more.end());
    }
  }
  return all;
}

// Cuts the planes into `ranks` consecutive slabs of about equal work (grains, or measured
// nanoseconds): rank r's slab starts where the work before it comes nearest to r/ranks of all
// of it, empty planes going to the slab before. With few planes or work piled in one plane,
// some slabs are empty.
std::vector<std::int64_t> cut_planes(const std::vector<std::uint64_t>& work_per_plane, int ranks);

}  // namespace gdrag::dem
