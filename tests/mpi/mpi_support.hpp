#pragma once
// Helpers of the MPI tests: scenes, bitwise comparisons, agreement across ranks.
#include <gtest/gtest.h>
#include "parallel/mpi.hpp"

#include <cstring>
#include <string>

#include "../support.hpp"
#include "io/body_states.hpp"
#include "parallel/distributed_simulation.hpp"

namespace superdem::mpi_test {

inline int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
inline int ranks() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

/// True on every rank when `ok` is true on every rank.
inline bool all_ranks(bool ok) {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return all == 1;
}

inline std::int64_t sum_over_ranks(std::int64_t v) {
  std::int64_t total = 0;
  MPI_Allreduce(&v, &total, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return total;
}

/// FNV-1a 64 of raw bytes.
inline std::uint64_t fnv(const void* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
  return h;
}

/// True on every rank when `hash` is the same on every rank.
inline bool same_on_every_rank(std::uint64_t hash) {
  std::uint64_t lo = 0, hi = 0;
  MPI_Allreduce(&hash, &lo, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&hash, &hi, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  return lo == hi;
}

inline bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
inline bool same_bits(const Quat& a, const Quat& b) {
  return std::memcmp(a.coeffs().data(), b.coeffs().data(), sizeof(double) * 4) == 0;
}
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

/// Hash of everything a checkpoint holds of the bodies and springs.
inline std::uint64_t state_hash(const SystemState& s) {
  std::uint64_t h = 1469598103934665603ull;
  const Bodies& b = s.bodies;
  for (std::size_t k = 0; k < b.size(); ++k) {
    h = fnv(&b.id[k], sizeof(std::int64_t), h);
    h = fnv(b.position[k].data(), 24, h);
    h = fnv(b.image[k].data(), 12, h);
    h = fnv(b.orientation[k].coeffs().data(), 32, h);
    h = fnv(b.velocity[k].data(), 24, h);
    h = fnv(b.angular_momentum[k].data(), 24, h);
    h = fnv(b.force[k].data(), 24, h);
    h = fnv(b.torque[k].data(), 24, h);
  }
  for (const ContactSpring& c : s.contact_history) {
    h = fnv(&c.body_i, 8, h);
    h = fnv(&c.body_j, 8, h);
    h = fnv(&c.sphere_i, 4, h);
    h = fnv(&c.sphere_j, 4, h);
    h = fnv(c.spring.data(), 24, h);
  }
  for (const WallSpring& w : s.wall_history) {
    h = fnv(&w.body, 8, h);
    h = fnv(&w.sphere, 4, h);
    h = fnv(&w.wall, 4, h);
    h = fnv(w.spring.data(), 24, h);
  }
  h = fnv(&s.step, 8, h);
  h = fnv(&s.time, 8, h);
  h = fnv(s.box.lo.data(), 24, h);
  h = fnv(s.box.length.data(), 24, h);
  return h;
}

inline std::uint64_t contacts_hash(const std::vector<ContactRecord>& records) {
  std::uint64_t h = 1469598103934665603ull;
  for (const ContactRecord& r : records) {
    h = fnv(&r.body_i, 4, h);
    h = fnv(&r.body_j, 4, h);
    h = fnv(&r.sphere_i, 4, h);
    h = fnv(&r.sphere_j, 4, h);
    h = fnv(r.normal.data(), 24, h);
    h = fnv(&r.overlap, 8, h);
    h = fnv(&r.normal_force, 8, h);
    h = fnv(r.force.data(), 24, h);
    h = fnv(r.branch.data(), 24, h);
    h = fnv(r.lever_i.data(), 24, h);
  }
  return h;
}

/// Expects two states to be bitwise identical (bodies in the same order, springs in key order);
/// reports the first difference of each kind.
inline void expect_same_state(const SystemState& a, const SystemState& b) {
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.time, b.time));
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    ASSERT_EQ(a.bodies.id[k], b.bodies.id[k]) << "slot " << k;
    ASSERT_TRUE(same_bits(a.bodies.position[k], b.bodies.position[k])) << "position of body " << a.bodies.id[k];
    ASSERT_EQ(a.bodies.image[k], b.bodies.image[k]) << "image of body " << a.bodies.id[k];
    ASSERT_TRUE(same_bits(a.bodies.orientation[k], b.bodies.orientation[k])) << "orientation of body " << a.bodies.id[k];
    ASSERT_TRUE(same_bits(a.bodies.velocity[k], b.bodies.velocity[k])) << "velocity of body " << a.bodies.id[k];
    ASSERT_TRUE(same_bits(a.bodies.angular_momentum[k], b.bodies.angular_momentum[k]))
        << "angular momentum of body " << a.bodies.id[k];
    ASSERT_TRUE(same_bits(a.bodies.force[k], b.bodies.force[k])) << "force on body " << a.bodies.id[k];
    ASSERT_TRUE(same_bits(a.bodies.torque[k], b.bodies.torque[k])) << "torque on body " << a.bodies.id[k];
  }
  ASSERT_EQ(a.contact_history.size(), b.contact_history.size());
  for (std::size_t k = 0; k < a.contact_history.size(); ++k) {
    const ContactSpring &x = a.contact_history[k], &y = b.contact_history[k];
    ASSERT_TRUE(x.body_i == y.body_i && x.body_j == y.body_j && x.sphere_i == y.sphere_i && x.sphere_j == y.sphere_j)
        << "spring " << k << " keys differ";
    ASSERT_TRUE(same_bits(x.spring, y.spring)) << "spring of bodies " << x.body_i << "-" << x.body_j;
  }
  ASSERT_EQ(a.wall_history.size(), b.wall_history.size());
  for (std::size_t k = 0; k < a.wall_history.size(); ++k) {
    const WallSpring &x = a.wall_history[k], &y = b.wall_history[k];
    ASSERT_TRUE(x.body == y.body && x.sphere == y.sphere && x.wall == y.wall) << "wall spring " << k;
    ASSERT_TRUE(same_bits(x.spring, y.spring)) << "wall spring of body " << x.body;
  }
}

/// An anchors' start state (as `superdem bench` loads it), with a uniform drift velocity added
/// and the bodies shifted by `shift` (a periodic packing is the same packing shifted).
inline SystemState anchor_state(const std::string& states, const std::string& clump, const Vec3& drift,
                                const Vec3& shift = Vec3::Zero()) {
  const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  SystemState s;
  s.shapes = {scenes::anchor_clump(clump)};
  const BodyStatesFile file = read_body_states(anchors + "/states/" + states);
  s.box.lo = file.box->first;
  s.box.length = file.box->second - file.box->first;
  const Shape& sh = s.shapes[0];
  for (const BodyStateRecord& b : file.bodies) {
    const Vec3 body_w = b.orientation.conjugate() * b.angular_velocity;
    s.bodies.add(b.id, 0, b.position + shift, b.orientation, b.velocity + drift, b.orientation * body_w.cwiseProduct(sh.inertia()));
  }
  return s;
}

/// The rank grid used for a given rank count where a test fixes it.
inline std::array<int, 3> planar_grid(int n) {
  if (n == 1) return {1, 1, 1};
  if (n == 2) return {2, 1, 1};
  if (n == 4) return {2, 2, 1};
  return {n, 1, 1};
}

}  // namespace superdem::mpi_test
