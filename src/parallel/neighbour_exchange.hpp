#pragma once
/// Point-to-point exchange of byte buffers with a fixed set of neighbour ranks, and the byte
/// packing the parallel engine uses for bodies and springs (plain copies of trivially copyable
/// scalars: every rank runs the same binary on the same machine type, so no conversion).
///
/// Why hand-written: MPI_Neighbor_alltoallv would need a graph communicator rebuilt whenever the
/// neighbour set changes; with at most 26 neighbours, Isend/Irecv pairs are as fast and simple.
/// Buffers received are returned in neighbour order, so unpacking is deterministic.
#include <cstdint>
#include <cstring>
#include "parallel/mpi.hpp"
#include <string>
#include <type_traits>
#include <vector>

#include "io/error.hpp"
#include "math/vec.hpp"

namespace superdem {

/// An MPI call's result: throws superdem::Error("MPI", "<what> failed") unless it succeeded.
inline void check_mpi(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error("MPI", std::string(what) + " failed");
}

/// Traffic of one kind of exchange, summed over its calls (this rank's sends).
struct CommCounters {
  std::int64_t calls = 0;
  std::int64_t messages = 0;  ///< payload messages sent (size messages not counted)
  std::int64_t bytes = 0;     ///< payload bytes sent
  double seconds = 0.0;       ///< wall time inside the exchange (includes waiting for neighbours)
};

using Buffer = std::vector<char>;

/// Sends out[k] to neighbours[k] and returns what each neighbour sent, sizes exchanged first.
std::vector<Buffer> exchange(MPI_Comm comm, const std::vector<int>& neighbours, const std::vector<Buffer>& out,
                             int tag, CommCounters& counters);

/// As exchange(), with the sizes known: in[k] already has the size neighbour k sends.
void exchange_sized(MPI_Comm comm, const std::vector<int>& neighbours, const std::vector<Buffer>& out,
                    std::vector<Buffer>& in, int tag, CommCounters& counters);

/// exchange_sized() in two halves, to compute while the messages travel: start() posts the
/// receives and sends (the buffers must stay alive and unchanged), finish() waits for them.
class PendingExchange {
 public:
  void start(MPI_Comm comm, const std::vector<int>& neighbours, const std::vector<Buffer>& out,
             std::vector<Buffer>& in, int tag, CommCounters& counters);
  void finish(CommCounters& counters);
  /// Lets MPI progress the messages (MPI_Testall) without waiting: a message above the eager
  /// limit moves only inside MPI calls, so a long computation between start() and finish()
  /// should call this now and then. True when every message has arrived.
  bool test();

 private:
  std::vector<MPI_Request> requests_;
};

/// Appends raw copies of scalars (and Vec3 / Quat as their coefficients) to a buffer.
class Packer {
 public:
  explicit Packer(Buffer& buffer) : buffer_(buffer) {}
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = buffer_.size();
    buffer_.resize(at + sizeof(T));
    std::memcpy(buffer_.data() + at, &value, sizeof(T));
  }
  void put(const Vec3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  }
  void put(const Quat& q) {
    put(q.w());
    put(q.x());
    put(q.y());
    put(q.z());
  }
  void put(const Eigen::Vector3i& n) {
    put(n.x());
    put(n.y());
    put(n.z());
  }

 private:
  Buffer& buffer_;
};

/// Reads back what a Packer wrote, in the same order; reading past the end is an error.
class Unpacker {
 public:
  explicit Unpacker(const Buffer& buffer) : buffer_(buffer) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > buffer_.size()) throw Error("parallel", "a message ended early (internal error)");
    T value;
    std::memcpy(&value, buffer_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return value;
  }
  Vec3 get_vec() {
    const double x = get<double>(), y = get<double>(), z = get<double>();
    return {x, y, z};
  }
  Quat get_quat() {
    const double w = get<double>(), x = get<double>(), y = get<double>(), z = get<double>();
    return {w, x, y, z};
  }
  Eigen::Vector3i get_image() {
    const int x = get<int>(), y = get<int>(), z = get<int>();
    return {x, y, z};
  }
  bool done() const { return at_ == buffer_.size(); }

 private:
  const Buffer& buffer_;
  std::size_t at_ = 0;
};

}  // namespace superdem
