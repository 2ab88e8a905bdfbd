// The MPI tests' main: MPI around GoogleTest. Every rank runs every test (the tests are
// collective); only rank 0 prints, and the exit code is the worst over the ranks.
#include <gtest/gtest.h>
#include "parallel/mpi.hpp"
#include "parallel/mpi_session.hpp"

int main(int argc, char** argv) {
  superdem::tune_mpi_transport();  // as every command does
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {
    ::testing::TestEventListeners& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int result = RUN_ALL_TESTS();
  int worst = 0;
  MPI_Allreduce(&result, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
}
