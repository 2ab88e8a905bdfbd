// The global views of DistributedSimulation: observations, contact records and snapshots
// gathered over the ranks in the serial order, and sums in rank order (the same bits on every
// rank; distributed_simulation.hpp, docs/parallel.md "Global sums").
#include <algorithm>
#include <numeric>
#include <tuple>

#include "boundary/periodic.hpp"
#include "parallel/body_messages.hpp"
#include "parallel/distributed_simulation.hpp"

namespace superdem {

namespace {

auto spring_key(const ContactSpring& s) { return std::tie(s.body_i, s.body_j, s.sphere_i, s.sphere_j); }

/// Every rank's buffer, in rank order, on every rank.
std::vector<Buffer> all_gather(MPI_Comm comm, const Buffer& mine, CommCounters& counters) {
  const double start = MPI_Wtime();
  int size = 1;
  MPI_Comm_size(comm, &size);
  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(size), offsets(size + 1, 0);
  check_mpi(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm), "MPI_Allgather");
  for (int r = 0; r < size; ++r) offsets[r + 1] = offsets[r] + counts[r];
  Buffer all(offsets[size]);
  check_mpi(MPI_Allgatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, comm),
            "MPI_Allgatherv");
  std::vector<Buffer> out(size);
  for (int r = 0; r < size; ++r) out[r].assign(all.begin() + offsets[r], all.begin() + offsets[r + 1]);
  ++counters.calls;
  ++counters.messages;
  counters.bytes += count;
  counters.seconds += MPI_Wtime() - start;
  return out;
}

/// Sums fixed-length vectors of doubles over the ranks in rank order (deterministic, the same
/// bits on every rank; on one rank the values themselves).
std::vector<double> sum_in_rank_order(MPI_Comm comm, const std::vector<double>& mine, CommCounters& counters) {
  const double start = MPI_Wtime();
  int size = 1;
  MPI_Comm_size(comm, &size);
  const int n = static_cast<int>(mine.size());
  std::vector<double> all(static_cast<std::size_t>(n) * size);
  check_mpi(MPI_Allgather(mine.data(), n, MPI_DOUBLE, all.data(), n, MPI_DOUBLE, comm), "MPI_Allgather");
  std::vector<double> total(all.begin(), all.begin() + n);
  for (int r = 1; r < size; ++r)
    for (int k = 0; k < n; ++k) total[k] += all[static_cast<std::size_t>(r) * n + k];
  ++counters.calls;
  ++counters.messages;
  counters.bytes += n * static_cast<std::int64_t>(sizeof(double));
  counters.seconds += MPI_Wtime() - start;
  return total;
}

}  // namespace

ContactTotals DistributedSimulation::evaluate_unchanged(std::vector<ContactRecord>* records) const {
  // Between steps the owned bodies have had their second half kick, the ghosts not yet (they
  // hold the velocities of the force evaluation): bring the copies' ghosts up to date first.
  measure_state_ = state_;
  refresh_ghosts(measure_state_.bodies);
  measure_list_ = list_;
  measure_walls_ = wall_contacts_;
  return compute_forces(measure_state_, frames_, measure_list_, measure_walls_, settings_.contact, settings_.dt,
                        state_.step + 1,
                        {.update_springs = false, .observe = true, .records = records, .owned = &owned_mask_},
                        scratch_);
}

std::vector<double> DistributedSimulation::sum_over_ranks(const std::vector<double>& local) const {
  return sum_in_rank_order(comm_, local, counters_.collective);
}

double DistributedSimulation::max_over_ranks(double local) const {
  double global = local;
  check_mpi(MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  return global;
}

ContactTotals DistributedSimulation::reduce(const ContactTotals& local) const {
  std::vector<double> v = {static_cast<double>(local.sphere_contacts), static_cast<double>(local.body_contacts),
                           static_cast<double>(local.wall_contacts), local.elastic_energy};
  for (int k = 0; k < 9; ++k) v.push_back(local.virial(k));
  for (const Vec3& f : local.wall_force) v.insert(v.end(), {f.x(), f.y(), f.z()});
  const std::vector<double> t = sum_in_rank_order(comm_, v, counters_.collective);
  ContactTotals g;
  g.sphere_contacts = static_cast<std::int64_t>(t[0]);
  g.body_contacts = static_cast<std::int64_t>(t[1]);
  g.wall_contacts = static_cast<std::int64_t>(t[2]);
  g.elastic_energy = t[3];
  for (int k = 0; k < 9; ++k) g.virial(k) = t[4 + k];
  g.wall_force.resize(local.wall_force.size());
  for (std::size_t w = 0; w < g.wall_force.size(); ++w) g.wall_force[w] = Vec3(t[13 + 3 * w], t[14 + 3 * w], t[15 + 3 * w]);
  return g;
}

Observation DistributedSimulation::observe() const {
  // Simulation::observe's arithmetic on the owned bodies, then summed over ranks in rank order.
  const Bodies& bodies = state_.bodies;
  const KineticEnergy kinetic = kinetic_energy(bodies, state_.shapes, owned_);
  const ContactTotals totals = evaluate_unchanged(nullptr);
  Mat3 kinetic_tensor = Mat3::Zero();
  Vec3 momentum = Vec3::Zero(), angular_momentum = Vec3::Zero();
  for (std::size_t b = 0; b < owned_; ++b) {
    const double m = state_.shapes[bodies.shape[b]].mass();
    kinetic_tensor += m * bodies.velocity[b] * bodies.velocity[b].transpose();
    momentum += m * bodies.velocity[b];
    Vec3 x = bodies.position[b];
    x += bodies.image[b].cast<double>().cwiseProduct(state_.box.length);
    x.x() += bodies.image[b].y() * state_.box.tilt_xy;
    angular_momentum += x.cross(m * bodies.velocity[b]) + bodies.angular_momentum[b];
  }
  std::vector<double> v = {kinetic.translational,
                           kinetic.rotational,
                           totals.elastic_energy,
                           static_cast<double>(totals.sphere_contacts),
                           static_cast<double>(totals.body_contacts),
                           static_cast<double>(totals.wall_contacts)};
  for (int k = 0; k < 9; ++k) v.push_back(kinetic_tensor(k));
  for (int k = 0; k < 9; ++k) v.push_back(totals.virial(k));
  for (int k = 0; k < 3; ++k) v.push_back(momentum(k));
  for (int k = 0; k < 3; ++k) v.push_back(angular_momentum(k));
  const std::vector<double> t = sum_in_rank_order(comm_, v, counters_.collective);
  Observation o;
  o.step = state_.step;
  o.time = state_.time;
  o.kinetic.translational = t[0];
  o.kinetic.rotational = t[1];
  o.elastic_energy = t[2];
  o.sphere_contacts = static_cast<std::int64_t>(t[3]);
  o.body_contacts = static_cast<std::int64_t>(t[4]);
  o.wall_contacts = static_cast<std::int64_t>(t[5]);
  Mat3 kinetic_sum, virial;
  for (int k = 0; k < 9; ++k) {
    kinetic_sum(k) = t[6 + k];
    virial(k) = t[15 + k];
  }
  o.momentum = Vec3(t[24], t[25], t[26]);
  o.angular_momentum = Vec3(t[27], t[28], t[29]);
  o.stress = (kinetic_sum + virial) / state_.box.volume();
  o.pressure = o.stress.trace() / 3.0;
  return o;
}

std::vector<ContactRecord> DistributedSimulation::contacts() const {
  std::vector<ContactRecord> local;
  evaluate_unchanged(&local);
  const Bodies& bodies = state_.bodies;
  // Records travel with global ids in place of slots; then slots become indices into the
  // id-sorted global body list (snapshot()'s order).
  Buffer mine;
  Packer p(mine);
  for (const ContactRecord& r : local) {
    p.put(bodies.id[r.body_i]);
    p.put(r.body_j >= 0 ? bodies.id[r.body_j] : static_cast<std::int64_t>(r.body_j));
    p.put(r.sphere_i);
    p.put(r.sphere_j);
    p.put(r.normal);
    p.put(r.overlap);
    p.put(r.normal_force);
    p.put(r.force);
    p.put(r.branch);
    p.put(r.lever_i);
  }
  Buffer ids;
  Packer pi(ids);
  for (std::size_t b = 0; b < owned_; ++b) pi.put(bodies.id[b]);
  std::vector<std::int64_t> all_ids;
  for (const Buffer& b : all_gather(comm_, ids, counters_.collective)) {
    Unpacker u(b);
    while (!u.done()) all_ids.push_back(u.get<std::int64_t>());
  }
  std::sort(all_ids.begin(), all_ids.end());
  auto index_of = [&](std::int64_t id) {
    return static_cast<int>(std::lower_bound(all_ids.begin(), all_ids.end(), id) - all_ids.begin());
  };
  struct Keyed {
    std::tuple<int, std::int64_t, std::int64_t, int, int> key;
    ContactRecord record;
  };
  std::vector<Keyed> keyed;
  for (const Buffer& b : all_gather(comm_, mine, counters_.collective)) {
    Unpacker u(b);
    while (!u.done()) {
      ContactRecord r;
      const auto id_i = u.get<std::int64_t>(), id_j = u.get<std::int64_t>();
      r.sphere_i = u.get<int>();
      r.sphere_j = u.get<int>();
      r.normal = u.get_vec();
      r.overlap = u.get<double>();
      r.normal_force = u.get<double>();
      r.force = u.get_vec();
      r.branch = u.get_vec();
      r.lever_i = u.get_vec();
      r.body_i = index_of(id_i);
      const bool wall = id_j < 0;
      r.body_j = wall ? static_cast<int>(id_j) : index_of(id_j);
      // Serial order: sphere pairs by (id_i, id_j, sphere_i, sphere_j), then walls by (wall, id, sphere).
      keyed.push_back({wall ? std::tuple{1, -1 - id_j, id_i, r.sphere_i, 0} : std::tuple{0, id_i, id_j, r.sphere_i, r.sphere_j},
                       r});
    }
  }
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) { return a.key < b.key; });
  std::vector<ContactRecord> out;
  out.reserve(keyed.size());
  for (const Keyed& k : keyed) out.push_back(k.record);
  return out;
}

SystemState DistributedSimulation::snapshot() const {
  const Bodies& bodies = state_.bodies;
  const std::vector<std::int64_t> owned_ids(bodies.id.begin(), bodies.id.begin() + static_cast<std::ptrdiff_t>(owned_));
  Buffer mine;
  Packer p(mine);
  p.put(static_cast<std::int64_t>(owned_));
  for (std::size_t b = 0; b < owned_; ++b) pack_body(p, bodies, b);
  // A spring of a pair across ranks lives on both (identical): the owner of body_i sends it.
  std::vector<ContactSpring> springs = list_.touching_springs(state_, frames_, state_.step);
  std::erase_if(springs, [&](const ContactSpring& s) {
    return !std::binary_search(owned_ids.begin(), owned_ids.end(), s.body_i);
  });
  p.put(static_cast<std::int64_t>(springs.size()));
  for (const ContactSpring& s : springs) pack_spring(p, s);
  std::vector<WallSpring> walls;
  for (const auto& [key, entry] : wall_contacts_.entries)
    if (entry.last_touch == state_.step) walls.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), entry.spring});
  p.put(static_cast<std::int64_t>(walls.size()));
  for (const WallSpring& w : walls) {
    p.put(w.body);
    p.put(w.sphere);
    p.put(w.wall);
    p.put(w.spring);
  }

  SystemState s;
  copy_global_fields(state_, s);
  s.forces_current = true;
  Bodies gathered;
  for (const Buffer& b : all_gather(comm_, mine, counters_.collective)) {
    Unpacker u(b);
    const auto nb = u.get<std::int64_t>();
    for (std::int64_t k = 0; k < nb; ++k) unpack_body(u, gathered);
    const auto ns = u.get<std::int64_t>();
    for (std::int64_t k = 0; k < ns; ++k) s.contact_history.push_back(unpack_spring(u));
    const auto nw = u.get<std::int64_t>();
    for (std::int64_t k = 0; k < nw; ++k) {
      WallSpring w;
      w.body = u.get<std::int64_t>();
      w.sphere = u.get<std::int32_t>();
      w.wall = u.get<std::int32_t>();
      w.spring = u.get_vec();
      s.wall_history.push_back(w);
    }
  }
  std::vector<std::size_t> order(gathered.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gathered.id[a] < gathered.id[b]; });
  for (std::size_t k : order) copy_body(gathered, k, s.bodies);
  std::sort(s.contact_history.begin(), s.contact_history.end(),
            [](const ContactSpring& a, const ContactSpring& b) { return spring_key(a) < spring_key(b); });
  std::sort(s.wall_history.begin(), s.wall_history.end(), [](const WallSpring& a, const WallSpring& b) {
    return std::tie(a.body, a.sphere, a.wall) < std::tie(b.body, b.sphere, b.wall);
  });
  return s;
}

}  // namespace superdem
