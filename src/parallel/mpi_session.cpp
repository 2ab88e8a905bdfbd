#include "parallel/mpi_session.hpp"

#include <cstdlib>

#include "io/error.hpp"

namespace superdem {

bool launched_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

void tune_mpi_transport() {
  ::setenv("OMPI_MCA_btl_vader_eager_limit", "32768", /*overwrite=*/0);
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    tune_mpi_transport();
    if (MPI_Init(argc, argv) != MPI_SUCCESS) throw Error("MPI", "MPI_Init failed");
    finalize_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (finalize_) MPI_Finalize();
}

void MpiSession::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();
}

bool any_rank(bool flag, MPI_Comm comm) {
  int mine = flag ? 1 : 0, any = 0;
  if (MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm) != MPI_SUCCESS) throw Error("MPI", "MPI_Allreduce failed");
  return any != 0;
}

}  // namespace superdem
