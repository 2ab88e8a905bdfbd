// The ghosts of DistributedSimulation: choosing them at rebuilds, agreeing which of them the
// lists use, and refreshing those every step (distributed_simulation.hpp, docs/parallel.md).
#include <algorithm>
#include <cstring>

#include "parallel/body_messages.hpp"
#include "parallel/distributed_simulation.hpp"

namespace superdem {

namespace {

/// Keeps the first n bodies (the owned ones).
void truncate(Bodies& b, std::size_t n) {
  b.id.resize(n);
  b.shape.resize(n);
  b.position.resize(n);
  b.image.resize(n);
  b.orientation.resize(n);
  b.velocity.resize(n);
  b.angular_momentum.resize(n);
  b.force.resize(n);
  b.torque.resize(n);
}

}  // namespace

void DistributedSimulation::select_ghosts() {
  truncate(state_.bodies, owned_);
  const Bodies& bodies = state_.bodies;
  const std::size_t n = neighbours_.size();
  send_slots_.assign(n, {});
  std::vector<Buffer> out(n);
  // A small relative margin: a body owned by rounding a hair outside its sub-domain still sees
  // every partner within r_i + r_j + skin (see decomposition.hpp).
  const double width = ghost_width_ * (1.0 + 1e-9);
  for (std::size_t b = 0; b < owned_; ++b)
    for (std::size_t k = 0; k < n; ++k)
      if (decomposition_.distance_to(state_.box, neighbours_[k], bodies.position[b]) <= width) {
        send_slots_[k].push_back(static_cast<int>(b));
        Packer p(out[k]);
        pack_body_state(p, bodies, b);
      }
  const std::vector<Buffer> in = exchange(comm_, neighbours_, out, tag_ghosts, counters_.ghosts);
  receive_first_.assign(n + 1, owned_);
  for (std::size_t k = 0; k < n; ++k) {
    receive_first_[k] = state_.bodies.size();
    Unpacker u(in[k]);
    while (!u.done()) unpack_body_state(u, state_.bodies);
  }
  receive_first_[n] = state_.bodies.size();
  receive_slots_.assign(n, {});
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t b = receive_first_[k]; b < receive_first_[k + 1]; ++b) receive_slots_[k].push_back(static_cast<int>(b));
  owned_mask_.assign(state_.bodies.size(), 0);
  std::fill(owned_mask_.begin(), owned_mask_.begin() + static_cast<std::ptrdiff_t>(owned_), 1);
}

void DistributedSimulation::pack_refresh(const SlotLists& send, const SlotLists& receive, const double (&vote)[2],
                                         std::vector<Buffer>& out, std::vector<Buffer>& in) const {
  // Every step: sized once, then written in place (a Packer's growth per value cost 8% of a
  // dilute step, measured with perf).
  const Bodies& bodies = state_.bodies;
  const std::size_t n = neighbours_.size();
  const bool turn_free = all_orientation_free(state_.shapes);
  const std::size_t width = turn_free ? refresh_doubles_turn_free : refresh_doubles;
  out.resize(n);
  in.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].resize((2 + send[k].size() * width) * sizeof(double));
    char* at = out[k].data();
    std::memcpy(at, vote, sizeof(vote));  // this rank's rebuild vote leads every message
    at += sizeof(vote);
    const auto put = [&at](const double* from, std::size_t count) {
      std::memcpy(at, from, count * sizeof(double));
      at += count * sizeof(double);
    };
    for (int b : send[k]) {
      put(bodies.position[b].data(), 3);
      if (!turn_free) {
        const Quat& q = bodies.orientation[b];
        const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
        put(wxyz, 4);
      }
      put(bodies.velocity[b].data(), 3);
      put(bodies.angular_momentum[b].data(), 3);
    }
    in[k].resize((2 + receive[k].size() * width) * sizeof(double));
  }
}

TopTwo DistributedSimulation::unpack_refresh(const SlotLists& receive, const std::vector<Buffer>& in,
                                             Bodies& target) const {
  const bool turn_free = all_orientation_free(state_.shapes);  // (pack_refresh's layout)
  TopTwo largest;
  for (std::size_t k = 0; k < neighbours_.size(); ++k) {
    const char* at = in[k].data();
    double vote[2];
    std::memcpy(vote, at, sizeof(vote));
    largest.keep(vote[0]), largest.keep(vote[1]);
    at += sizeof(vote);
    const auto take = [&at](double* to, std::size_t count) {
      std::memcpy(to, at, count * sizeof(double));
      at += count * sizeof(double);
    };
    for (const int b : receive[k]) {
      take(target.position[b].data(), 3);
      if (!turn_free) {
        double wxyz[4];
        take(wxyz, 4);
        target.orientation[b] = Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
      }
      take(target.velocity[b].data(), 3);
      take(target.angular_momentum[b].data(), 3);
    }
  }
  return largest;
}

void DistributedSimulation::refresh_ghosts(Bodies& target) const {
  std::vector<Buffer> out, in;
  pack_refresh(send_slots_, receive_slots_, {0.0, 0.0}, out, in);
  exchange_sized(comm_, neighbours_, out, in, tag_refresh, counters_.refresh);
  unpack_refresh(receive_slots_, in, target);
}

void DistributedSimulation::agree_listed_ghosts() {
  // The ghosts this rank's list refers to, per neighbour, as one flag per body of that
  // neighbour's ghost message (the sizes are known to both sides: one message per neighbour
  // each way, at rebuilds only); both sides then use the same lists until the next rebuild.
  const std::size_t n = neighbours_.size();
  std::vector<char> listed(state_.bodies.size(), 0);
  for (const BodyPair& p : list_.body_pairs) {
    listed[p.i] = 1;
    listed[p.j] = 1;
  }
  listed_receive_.assign(n, {});
  std::vector<Buffer> out(n), in(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].resize(receive_slots_[k].size());
    for (std::size_t g = 0; g < receive_slots_[k].size(); ++g) {
      out[k][g] = listed[receive_slots_[k][g]];
      if (out[k][g]) listed_receive_[k].push_back(receive_slots_[k][g]);
    }
    in[k].resize(send_slots_[k].size());
  }
  exchange_sized(comm_, neighbours_, out, in, tag_listed, counters_.ghosts);
  listed_send_.assign(n, {});
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t g = 0; g < send_slots_[k].size(); ++g)
      if (in[k][g]) listed_send_[k].push_back(send_slots_[k][g]);
}

}  // namespace superdem
