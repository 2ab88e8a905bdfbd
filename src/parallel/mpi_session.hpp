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

/// Call before MPI_Init (MpiSession does): transport settings the engine's messages need, set
/// only where the user has not set them. Open MPI's shared-memory transport (vader) sends
/// messages up to its eager limit, 4 KiB by default, at once, and larger ones by rendezvous,
/// which moves only inside MPI calls on both sides; a ghost refresh is 104 bytes per ghost, so
/// from about 40 ghosts per neighbour up it would wait a round trip every step. Raising the
/// limit to the transport's fragment size (32 KiB) took the 2-rank efficiency of the dilute
/// 512-clump scene from 78% to 84% (docs/parallel.md). The environment variable is Open MPI's
/// own (OMPI_MCA_btl_vader_eager_limit); other MPIs ignore it.
void tune_mpi_transport();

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
