#pragma once
/// MPI's lifetime for a command: MPI_Init on construction, MPI_Finalize on destruction, and
/// the questions a command asks (was it started by mpirun, which rank is it, how many).
/// A command that may run serially creates one only when asked to run on ranks
/// (`--ranks N`) or when started by mpirun, so that a serial run never needs MPI at all.
#include <cstdint>

#include "parallel/mpi.hpp"

namespace superdem {

/// True when this process was started by mpirun/mpiexec (Open MPI or MPICH/PMI environment).
bool launched_by_mpirun();

class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  /// Ends every rank after an error seen by one (a collective cannot be left half-done).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0, size_ = 1;
  bool finalize_ = false;
};

/// True on every rank when `flag` is true on any rank (for stop requests and checkpoint clocks:
/// decisions that must be the same on every rank).
bool any_rank(bool flag, MPI_Comm comm = MPI_COMM_WORLD);

}  // namespace superdem
