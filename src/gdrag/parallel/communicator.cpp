#include "gdrag/parallel/communicator.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#ifdef GDRAG_WITH_MPI
#include <mpi.h>
#endif

namespace gdrag::parallel {
namespace {

Communicator& world_instance() {
  static Communicator world;
  return world;
}

#ifdef GDRAG_WITH_MPI
bool mpi_running() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized && !finalized;
}

// The launchers' marks in a rank's environment (Open MPI, MPICH/Hydra, PMIx, Slurm's srun).
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI failed in ") + what);
}

// MPI counts are ints: a message of more than this many bytes goes in parts (a spread bed of
// ten million grains sends pieces of about a gigabyte, its snapshots gather two).
constexpr std::uint64_t kChunk = std::uint64_t{1} << 30;

enum class Direction { send, receive };
// Posts the nonblocking sends or receives of `size` bytes at `data` to or from `peer`, one per
// chunk (tagged by its number, so that the parts pair up in order whatever the sizes).
void post_in_chunks(char* data, std::uint64_t size, int peer, Direction direction,
                    std::vector<MPI_Request>& requests) {
  int tag = 0;
  for (std::uint64_t at = 0; at < size; at += kChunk, ++tag) {
    const int count = static_cast<int>(std::min(kChunk, size - at));
    MPI_Request& request = requests.emplace_back();
    if (direction == Direction::send)
      check(MPI_Isend(data + at, count, MPI_BYTE, peer, tag, MPI_COMM_WORLD, &request), "a send");
    else
      check(MPI_Irecv(data + at, count, MPI_BYTE, peer, tag, MPI_COMM_WORLD, &request),
            "a receive");
  }
}
#endif

}  // namespace

const Communicator& Communicator::world() {
  return world_instance();
}

bool built_with_mpi() {
#ifdef GDRAG_WITH_MPI
  return true;
#else
  return false;
#endif
}

Session::Session([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#ifdef GDRAG_WITH_MPI
  if (!launched_by_mpi()) return;
  int provided = 0;
  // Only the main thread calls MPI (OpenMP threads never do).
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // A failed call returns instead of aborting, so that its message names what failed.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  Communicator& world = world_instance();
  MPI_Comm_rank(MPI_COMM_WORLD, &world.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &world.size_);
#endif
}

Session::~Session() {
#ifdef GDRAG_WITH_MPI
  if (mpi_running()) MPI_Finalize();
#endif
}

#ifdef GDRAG_WITH_MPI

void Communicator::max(std::span<double> values) const {
  if (!distributed() || values.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE,
                      MPI_MAX, MPI_COMM_WORLD),
        "a maximum");
}

void Communicator::min(std::span<double> values) const {
  if (!distributed() || values.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE,
                      MPI_MIN, MPI_COMM_WORLD),
        "a minimum");
}

void Communicator::sum(std::span<std::uint64_t> values) const {
  if (!distributed() || values.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_UINT64_T,
                      MPI_SUM, MPI_COMM_WORLD),
        "a sum");
}

std::uint64_t Communicator::exclusive_sum(std::uint64_t value) const {
  if (!distributed()) return 0;
  std::uint64_t before = 0;
  check(MPI_Exscan(&value, &before, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD), "a prefix sum");
  return rank_ == 0 ? 0 : before;  // MPI leaves rank 0's result undefined
}

std::vector<std::string> Communicator::exchange(const std::vector<std::string>& outgoing) const {
  if (!distributed()) return outgoing;
  const int n = size_;
  std::vector<std::uint64_t> send_sizes(n), receive_sizes(n);
  for (int r = 0; r < n; ++r) send_sizes[r] = outgoing[r].size();
  check(MPI_Alltoall(send_sizes.data(), 1, MPI_UINT64_T, receive_sizes.data(), 1, MPI_UINT64_T,
                     MPI_COMM_WORLD),
        "an exchange of sizes");
  std::vector<std::string> incoming(n);
  std::vector<MPI_Request> requests;
  for (int r = 0; r < n; ++r) {
    if (r == rank_) {
      incoming[r] = outgoing[r];
      continue;
    }
    incoming[r].resize(receive_sizes[r]);
    post_in_chunks(incoming[r].data(), receive_sizes[r], r, Direction::receive, requests);
    post_in_chunks(const_cast<char*>(outgoing[r].data()), send_sizes[r], r, Direction::send,
                   requests);
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "an exchange");
  return incoming;
}

void Communicator::swap_with(std::span<const int> peers,
                             std::span<const std::span<const double>> send,
                             std::span<const std::span<double>> receive) const {
  std::vector<MPI_Request> requests(2 * peers.size());
  for (std::size_t i = 0; i < peers.size(); ++i) {
    check(MPI_Irecv(receive[i].data(), static_cast<int>(receive[i].size()), MPI_DOUBLE, peers[i], 0,
                    MPI_COMM_WORLD, &requests[2 * i]),
          "a halo receive");
    check(MPI_Isend(send[i].data(), static_cast<int>(send[i].size()), MPI_DOUBLE, peers[i], 0,
                    MPI_COMM_WORLD, &requests[2 * i + 1]),
          "a halo send");
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "a halo exchange");
}

std::vector<std::string> Communicator::gather(const std::string& mine) const {
  if (!distributed()) return {mine};
  const int n = size_;
  std::uint64_t size = mine.size();
  std::vector<std::uint64_t> sizes(root() ? n : 0);
  check(MPI_Gather(&size, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD),
        "a gather of sizes");
  std::vector<MPI_Request> requests;
  std::vector<std::string> parts;
  if (root()) {
    parts.resize(n);
    parts[0] = mine;
    for (int r = 1; r < n; ++r) {
      parts[r].resize(sizes[r]);
      post_in_chunks(parts[r].data(), sizes[r], r, Direction::receive, requests);
    }
  } else {
    post_in_chunks(const_cast<char*>(mine.data()), size, 0, Direction::send, requests);
  }
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
        "a gather");
  return parts;
}

std::vector<std::string> Communicator::all_gather(const std::string& mine) const {
  if (!distributed()) return {mine};
  const int n = size_;
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(n), offsets(n + 1, 0);
  check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
        "an all-gather of sizes");
  for (int r = 0; r < n; ++r) offsets[r + 1] = offsets[r] + counts[r];
  std::string all(static_cast<std::size_t>(offsets[n]), '\0');
  check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(),
                       MPI_BYTE, MPI_COMM_WORLD),
        "an all-gather");
  std::vector<std::string> parts;
  for (int r = 0; r < n; ++r) parts.push_back(all.substr(offsets[r], counts[r]));
  return parts;
}

std::string Communicator::broadcast(std::string bytes) const {
  if (!distributed()) return bytes;
  std::uint64_t size = bytes.size();
  check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "a broadcast of a size");
  bytes.resize(size);
  for (std::uint64_t at = 0; at < size; at += kChunk)
    check(MPI_Bcast(bytes.data() + at, static_cast<int>(std::min(kChunk, size - at)), MPI_BYTE, 0,
                    MPI_COMM_WORLD),
          "a broadcast");
  return bytes;
}

void Communicator::barrier() const {
  if (distributed()) check(MPI_Barrier(MPI_COMM_WORLD), "a barrier");
}

void Communicator::abort(int exit_code) const {
  if (mpi_running()) MPI_Abort(MPI_COMM_WORLD, exit_code);
  std::_Exit(exit_code);
}

#else  // one process: every collective is the identity

void Communicator::max(std::span<double>) const {}
void Communicator::min(std::span<double>) const {}
void Communicator::sum(std::span<std::uint64_t>) const {}
std::uint64_t Communicator::exclusive_sum(std::uint64_t) const {
  return 0;
}
std::vector<std::string> Communicator::exchange(const std::vector<std::string>& outgoing) const {
  return outgoing;
}
void Communicator::swap_with(std::span<const int> peers, std::span<const std::span<const double>>,
                             std::span<const std::span<double>>) const {
  if (!peers.empty()) throw std::logic_error("a halo exchange in a single process");
}
std::vector<std::string> Communicator::gather(const std::string& mine) const {
  return {mine};
}
std::vector<std::string> Communicator::all_gather(const std::string& mine) const {
  return {mine};
}
std::string Communicator::broadcast(std::string bytes) const {
  return bytes;
}
void Communicator::barrier() const {}
void Communicator::abort(int exit_code) const {
  std::_Exit(exit_code);
}

#endif

double Communicator::max(double value) const {
  max(std::span<double>(&value, 1));
  return value;
}

double Communicator::min(double value) const {
  min(std::span<double>(&value, 1));
  return value;
}

std::uint64_t Communicator::sum(std::uint64_t value) const {
  sum(std::span<std::uint64_t>(&value, 1));
  return value;
}

bool Communicator::any(bool value) const {
  double v = value ? 1.0 : 0.0;
  return max(v) > 0;
}

}  // namespace gdrag::parallel
