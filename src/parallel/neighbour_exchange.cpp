#include "parallel/neighbour_exchange.hpp"

namespace superdem {

void PendingExchange::start(MPI_Comm comm, const std::vector<int>& neighbours, const std::vector<Buffer>& out,
                            std::vector<Buffer>& in, int tag, CommCounters& counters) {
  const double start = MPI_Wtime();
  const std::size_t n = neighbours.size();
  requests_.assign(2 * n, MPI_REQUEST_NULL);
  for (std::size_t k = 0; k < n; ++k)
    check_mpi(MPI_Irecv(in[k].data(), static_cast<int>(in[k].size()), MPI_BYTE, neighbours[k], tag, comm, &requests_[k]),
          "MPI_Irecv");
  for (std::size_t k = 0; k < n; ++k) {
    check_mpi(MPI_Isend(out[k].data(), static_cast<int>(out[k].size()), MPI_BYTE, neighbours[k], tag, comm,
                    &requests_[n + k]),
          "MPI_Isend");
    ++counters.messages;
    counters.bytes += static_cast<std::int64_t>(out[k].size());
  }
  counters.seconds += MPI_Wtime() - start;
}

void PendingExchange::finish(CommCounters& counters) {
  const double start = MPI_Wtime();
  check_mpi(MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  ++counters.calls;
  counters.seconds += MPI_Wtime() - start;
}

bool PendingExchange::test() {
  int done = 0;
  check_mpi(MPI_Testall(static_cast<int>(requests_.size()), requests_.data(), &done, MPI_STATUSES_IGNORE), "MPI_Testall");
  return done != 0;
}

void exchange_sized(MPI_Comm comm, const std::vector<int>& neighbours, const std::vector<Buffer>& out,
                    std::vector<Buffer>& in, int tag, CommCounters& counters) {
  PendingExchange pending;
  pending.start(comm, neighbours, out, in, tag, counters);
  pending.finish(counters);
}

std::vector<Buffer> exchange(MPI_Comm comm, const std::vector<int>& neighbours, const std::vector<Buffer>& out,
                             int tag, CommCounters& counters) {
  const double start = MPI_Wtime();
  const std::size_t n = neighbours.size();
  std::vector<std::uint64_t> size_out(n), size_in(n, 0);
  for (std::size_t k = 0; k < n; ++k) size_out[k] = out[k].size();
  std::vector<MPI_Request> requests(2 * n, MPI_REQUEST_NULL);
  for (std::size_t k = 0; k < n; ++k)
    check_mpi(MPI_Irecv(&size_in[k], 1, MPI_UINT64_T, neighbours[k], tag + 1, comm, &requests[k]), "MPI_Irecv");
  for (std::size_t k = 0; k < n; ++k)
    check_mpi(MPI_Isend(&size_out[k], 1, MPI_UINT64_T, neighbours[k], tag + 1, comm, &requests[n + k]), "MPI_Isend");
  check_mpi(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  std::vector<Buffer> in(n);
  for (std::size_t k = 0; k < n; ++k) in[k].resize(size_in[k]);
  counters.seconds += MPI_Wtime() - start;
  exchange_sized(comm, neighbours, out, in, tag, counters);  // counts the call
  return in;
}

}  // namespace superdem
