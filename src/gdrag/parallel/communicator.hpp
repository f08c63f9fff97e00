#pragma once
// The processes of one run and what they say to each other. Built with MPI and started by
// mpirun or srun, a run is MPI_COMM_WORLD's ranks; otherwise (no MPI, or plain `gdrag`) it is
// one process and every operation here is the identity. The header names no MPI type, so only
// communicator.cpp sees MPI.
//
// Every collective here is exact: maxima, minima and integer sums do not depend on the order
// in which the ranks' values meet. Sums of doubles are not offered: a rank-order-dependent sum
// would make results depend on the rank count (the engine gathers terms in its global order
// instead, see dem/decomposition.hpp).
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace gdrag::parallel {

class Communicator {
 public:
  // The run's processes: every rank of MPI_COMM_WORLD when MPI is up, else this one alone.
  static const Communicator& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool root() const { return rank_ == 0; }

  // In place, element by element, over all ranks.
  void max(std::span<double> values) const;
  void min(std::span<double> values) const;
  void sum(std::span<std::uint64_t> values) const;
  double max(double value) const;
  double min(double value) const;
  std::uint64_t sum(std::uint64_t value) const;
  bool any(bool value) const;
  // The sum of `value` over the ranks before this one.
  std::uint64_t exclusive_sum(std::uint64_t value) const;

  // outgoing[r] goes to rank r (outgoing has size() entries); returns what every rank sent to
  // this one, by source rank.
  std::vector<std::string> exchange(const std::vector<std::string>& outgoing) const;
  // One message to and one from each of a few ranks whose sizes both sides know (a halo):
  // send[i] goes to peers[i], receive[i] (sized by the caller) comes from peers[i].
  void swap_with(std::span<const int> peers, std::span<const std::span<const double>> send,
                 std::span<const std::span<double>> receive) const;
  // At rank 0: every rank's bytes, in rank order; elsewhere: empty.
  std::vector<std::string> gather(const std::string& mine) const;
  // Every rank's bytes, in rank order, on every rank.
  std::vector<std::string> all_gather(const std::string& mine) const;
  // Rank 0's bytes, on every rank.
  std::string broadcast(std::string bytes) const;
  // Rank 0's value of plain data (a number, a struct of numbers), on every rank.
  template <class T>
  T broadcast_value(T value) const {
    std::string bytes(reinterpret_cast<const char*>(&value), sizeof value);
    bytes = broadcast(std::move(bytes));
    std::memcpy(static_cast<void*>(&value), bytes.data(), sizeof value);
    return value;
  }
  void barrier() const;
  // Ends every rank of the run at once (a rank that cannot go on must not leave the others
  // waiting for it).
  [[noreturn]] void abort(int exit_code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  friend class Session;
};

// MPI's life in a process: started when the process was launched by mpirun or srun (their
// environment says so) and MPI is built in, ended when the session ends. Plain `gdrag` never
// starts MPI, so it needs no MPI runtime at all.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

// Whether this build has MPI (`gdrag version` says so).
bool built_with_mpi();

}  // namespace gdrag::parallel
