#include "parallel/distributed_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <numeric>
#include <tuple>

#include "boundary/periodic.hpp"
#include "io/error.hpp"
#include "math/quaternion.hpp"
#include "parallel/body_messages.hpp"

namespace superdem {

namespace {

double seconds_since(std::chrono::steady_clock::time_point& mark) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - mark).count();
  mark = now;
  return s;
}

}  // namespace

DistributedSimulation::DistributedSimulation(const SystemState& global, SimulationSettings settings, MPI_Comm comm,
                                             std::array<int, 3> grid)
    : comm_(comm), settings_(settings), list_(settings.skin) {
  if (!(settings_.dt > 0.0)) throw Error("dt", "the time step must be positive");
  if (!(settings_.skin > 0.0)) throw Error("skin", "the skin must be positive");
  int rank = 0, size = 1;
  check_mpi(MPI_Comm_rank(comm_, &rank), "MPI_Comm_rank");
  check_mpi(MPI_Comm_size(comm_, &size), "MPI_Comm_size");
  for (int s : global.bodies.shape)
    largest_bounding_radius_ = std::max(largest_bounding_radius_, global.shapes[s].bounding_radius);
  ghost_width_ = superdem::ghost_width(settings_.skin, largest_bounding_radius_);
  global_bodies_ = global.bodies.size();

  // Every check uses only the global state, the same on every rank: all ranks fail together.
  copy_global_fields(global, state_);
  state_.forces_current = global.forces_current;
  check_box();
  if (grid == std::array<int, 3>{0, 0, 0}) {
    grid = choose_grid(state_.box, state_.walls, size, ghost_width_);
  } else if (grid[0] * grid[1] * grid[2] != size) {
    throw Error("--ranks", fmt::format("the rank grid {} x {} x {} does not match the {} ranks", grid[0], grid[1],
                                       grid[2], size));
  }
  check_decomposition(grid, state_.box, state_.walls, ghost_width_);
  decomposition_ = Decomposition(grid, rank);
  neighbours_ = decomposition_.neighbours(state_.box);
  // The rebuild vote and the migration's lost-body flag travel in the neighbours' messages only
  // if every rank has every other as a neighbour, else by a collective; the choice must be the
  // same on all ranks. (A walled chain of three has a middle rank with both others as
  // neighbours and two end ranks with one: choosing by what each rank saw alone, the ends
  // waited in a collective that the middle never joined.)
  int all_neighbours = neighbours_.size() + 1 == static_cast<std::size_t>(size) ? 1 : 0;
  check_mpi(MPI_Allreduce(MPI_IN_PLACE, &all_neighbours, 1, MPI_INT, MPI_LAND, comm_), "MPI_Allreduce");
  all_neighbours_ = all_neighbours == 1;

  // Owned bodies, in id order.
  Bodies all = global.bodies;
  wrap_into_box(state_.box, all);
  std::vector<std::size_t> order(all.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all.id[a] < all.id[b]; });
  for (std::size_t k : order)
    if (decomposition_.owner_of(state_.box, all.position[k]) == rank) copy_body(all, k, state_.bodies);
  owned_ = state_.bodies.size();
  const std::vector<std::int64_t> owned_ids(state_.bodies.id.begin(), state_.bodies.id.end());
  auto is_owned = [&](std::int64_t id) { return std::binary_search(owned_ids.begin(), owned_ids.end(), id); };

  std::vector<ContactSpring> carried;
  if (state_.forces_current) {
    for (const ContactSpring& s : global.contact_history)
      if (is_owned(s.body_i) || is_owned(s.body_j)) carried.push_back(s);
    for (const WallSpring& w : global.wall_history)
      if (is_owned(w.body)) wall_contacts_.entries[{w.body, w.sphere, w.wall}] = {w.spring, state_.step};
  }
  select_ghosts();
  frames_.layout(state_);
  frames_.update(state_);
  // A checkpoint: its springs touched at its last evaluation, `step` (as Simulation's restore).
  list_.build(state_, frames_, std::move(carried), state_.step, &owned_mask_);
  mark_built();
  if (!state_.forces_current) {
    // A fresh start: springs start empty and are not advanced by the set-up evaluation.
    compute_forces(state_, frames_, list_, wall_contacts_, settings_.contact, settings_.dt, state_.step,
                   {.update_springs = false, .observe = false, .owned = &owned_mask_}, scratch_);
    add_body_forces();
    state_.forces_current = true;
  }
}

void DistributedSimulation::check_box() const {
  // Minimum image must be the nearest image for every pair within reach (as Simulation).
  const double reach = 2.0 * largest_bounding_radius_ + settings_.skin;
  for (int a = 0; a < 3; ++a) {
    if (state_.box.periodic[a] && state_.box.length(a) <= 2.0 * reach)
      throw Error("box", fmt::format("periodic length {} along {} must exceed twice the contact reach {} "
                                     "(two bounding radii + skin)",
                                     state_.box.length(a), "xyz"[a], reach));
  }
}

void DistributedSimulation::migrate(std::vector<ContactSpring>& carried) {
  Bodies& bodies = state_.bodies;
  const int rank = decomposition_.rank();
  const std::size_t n = neighbours_.size();
  auto neighbour_index = [&](int r) {
    const auto it = std::lower_bound(neighbours_.begin(), neighbours_.end(), r);
    return it != neighbours_.end() && *it == r ? static_cast<int>(it - neighbours_.begin()) : -1;
  };
  // Destination per owned body: -1 stays, else a neighbour index.
  std::vector<int> destination(owned_, -1);
  int lost = 0;
  for (std::size_t b = 0; b < owned_; ++b) {
    const int owner = decomposition_.owner_of(state_.box, bodies.position[b]);
    if (owner == rank) continue;
    destination[b] = neighbour_index(owner);
    if (destination[b] < 0) lost = 1;
  }
  // Every rank must learn it (they throw together): when every other rank is a neighbour the
  // migration messages carry the flag, otherwise a collective does.
  const bool flag_in_messages = all_neighbours_;
  auto throw_lost = [] {
    throw Error("parallel", "a body moved past a whole sub-domain between two rebuilds (the ghost width invariant "
                            "failed)");
  };
  if (!flag_in_messages) {
    int any_lost = 0;
    check_mpi(MPI_Allreduce(&lost, &any_lost, 1, MPI_INT, MPI_MAX, comm_), "MPI_Allreduce");
    if (any_lost) throw_lost();
  }
  // Owned ids are sorted: slot by binary search.
  auto owned_slot = [&](std::int64_t id) -> int {
    const auto end = bodies.id.begin() + static_cast<std::ptrdiff_t>(owned_);
    const auto it = std::lower_bound(bodies.id.begin(), end, id);
    return it != end && *it == id ? static_cast<int>(it - bodies.id.begin()) : -1;
  };

  std::vector<Buffer> bodies_out(n), springs_out(n), walls_out(n);
  std::vector<std::int64_t> body_count(n, 0), spring_count(n, 0), wall_count(n, 0);
  for (std::size_t b = 0; b < owned_; ++b) {
    if (destination[b] < 0) continue;
    Packer p(bodies_out[destination[b]]);
    pack_body(p, bodies, b);
    ++body_count[destination[b]];
    ++counters_.migrated;
  }
  // A spring goes with each of its bodies that leaves: the leaving bodies' ids (in id order,
  // as the owned slots) are few, so a spring's bodies are looked up among them, not among all
  // the owned bodies (a search of each spring's two ids among the owned was most of a rebuild's
  // migration, 0.2-0.4 ms on the sheared spheres).
  leaving_.clear();
  for (std::size_t b = 0; b < owned_; ++b)
    if (destination[b] >= 0) leaving_.push_back({bodies.id[b], destination[b]});
  const auto leaving_to = [&](std::int64_t id) {
    const auto it = std::lower_bound(leaving_.begin(), leaving_.end(), id,
                                     [](const std::pair<std::int64_t, int>& l, std::int64_t v) { return l.first < v; });
    return it != leaving_.end() && it->first == id ? it->second : -1;
  };
  for (const ContactSpring& s : carried) {
    if (leaving_.empty()) break;
    const int di = leaving_to(s.body_i), dj = leaving_to(s.body_j);
    if (di >= 0) {
      Packer p(springs_out[di]);
      pack_spring(p, s);
      ++spring_count[di];
    }
    if (dj >= 0 && dj != di) {
      Packer p(springs_out[dj]);
      pack_spring(p, s);
      ++spring_count[dj];
    }
  }
  for (auto it = wall_contacts_.entries.begin(); it != wall_contacts_.entries.end();) {
    const int slot = owned_slot(std::get<0>(it->first));
    const int d = slot >= 0 ? destination[slot] : -1;
    if (d < 0) {
      ++it;
      continue;
    }
    Packer p(walls_out[d]);
    p.put(std::get<0>(it->first));
    p.put(std::get<1>(it->first));
    p.put(std::get<2>(it->first));
    p.put(it->second.spring);
    p.put(it->second.last_touch);
    ++wall_count[d];
    it = wall_contacts_.entries.erase(it);
  }
  std::vector<Buffer> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    Packer p(out[k]);
    p.put(static_cast<std::int32_t>(lost));
    p.put(body_count[k]);
    p.put(spring_count[k]);
    p.put(wall_count[k]);
    out[k].insert(out[k].end(), bodies_out[k].begin(), bodies_out[k].end());
    out[k].insert(out[k].end(), springs_out[k].begin(), springs_out[k].end());
    out[k].insert(out[k].end(), walls_out[k].begin(), walls_out[k].end());
  }
  const std::vector<Buffer> in = exchange(comm_, neighbours_, out, tag_migration, counters_.migration);
  bool any_lost = lost != 0;
  bool arrivals = false;
  for (std::size_t k = 0; k < n; ++k) {
    Unpacker u(in[k]);
    any_lost = any_lost || u.get<std::int32_t>() != 0;
    for (int count = 0; count < 3; ++count) arrivals = arrivals || u.get<std::int64_t>() != 0;
  }
  if (flag_in_messages && any_lost) throw_lost();
  // Nothing left and nothing came (most rebuilds of a gas split in two): the owned bodies stay
  // as they are, in id order; select_ghosts drops the ghosts after them.
  const bool departures = std::any_of(destination.begin(), destination.end(), [](int d) { return d >= 0; });
  if (!departures && !arrivals) return;

  // The bodies that stay and those that arrive, in id order.
  Bodies kept;
  for (std::size_t b = 0; b < owned_; ++b)
    if (destination[b] < 0) copy_body(bodies, b, kept);
  for (std::size_t k = 0; k < n; ++k) {
    Unpacker u(in[k]);
    u.get<std::int32_t>();  // the flag, read above
    const auto nb = u.get<std::int64_t>(), ns = u.get<std::int64_t>(), nw = u.get<std::int64_t>();
    for (std::int64_t i = 0; i < nb; ++i) unpack_body(u, kept);
    for (std::int64_t i = 0; i < ns; ++i) carried.push_back(unpack_spring(u));
    for (std::int64_t i = 0; i < nw; ++i) {
      const auto body = u.get<std::int64_t>();
      const auto sphere = u.get<std::int32_t>();
      const auto wall = u.get<std::int32_t>();
      const Vec3 spring = u.get_vec();
      const auto last_touch = u.get<std::int64_t>();
      wall_contacts_.entries[{body, sphere, wall}] = {spring, last_touch};
    }
  }
  if (!arrivals) {  // (the bodies that stay are in id order already)
    bodies = std::move(kept);
    owned_ = bodies.size();
    return;
  }
  std::vector<std::size_t> order(kept.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return kept.id[a] < kept.id[b]; });
  Bodies sorted;
  for (std::size_t k : order) copy_body(kept, k, sorted);
  bodies = std::move(sorted);
  owned_ = bodies.size();
}

void DistributedSimulation::mark_built() {
  agree_listed_ghosts();
  const Bodies& bodies = state_.bodies;
  built_unwrapped_.resize(owned_);
  built_orientation_.assign(bodies.orientation.begin(), bodies.orientation.begin() + static_cast<std::ptrdiff_t>(owned_));
  for (std::size_t b = 0; b < owned_; ++b) built_unwrapped_[b] = unwrapped_position(state_.box, bodies, b);
  built_length_ = state_.box.length;
  built_tilt_ = state_.box.tilt_xy;
  built_centre_y_ = state_.box.lo.y() + 0.5 * state_.box.length.y();
  moves_.start(built_tilt_);
}

RebuildMoves DistributedSimulation::rebuild_vote() {
  // ContactList::needs_rebuild's test on the owned bodies: the list is rebuilt when the two
  // largest moves over all ranks, summed, pass the limit (each body is owned by one rank, so
  // these are the serial list's two largest, and every pair within reach at the build is in
  // some rank's list: the ghost width invariant).
  const Bodies& bodies = state_.bodies;
  if (all_orientation_free(state_.shapes) && state_.box.length == built_length_) {
    // A rank whose bound on its largest move is below half the limit votes that bound for its
    // two: it cannot make the vote rebuild alone, and it measures once the bound is no longer
    // that small. (On one rank the vote is then the serial list's, exactly; on more, a bound
    // beside another rank's large measured move may rebuild a little early.)
    moves_.check_noted(state_.box.tilt_xy);
    const AffineRebuildTest test = affine_rebuild_test(state_.box, built_tilt_, settings_.skin, state_.shapes);
    if (moves_.skip(0.5 * test.limit)) return {moves_.value(), moves_.value(), test.limit};
    const auto [first, second] =
        largest_two_centre_moves(state_.box, bodies, built_unwrapped_, owned_, test.strain, built_centre_y_);
    moves_.measured(first);
    return {first, second, test.limit};
  }
  moves_.forget();
  return moves_since_build(state_.box, built_length_, built_tilt_, settings_.skin, state_.shapes, bodies,
                           built_unwrapped_, built_orientation_, owned_);
}

void DistributedSimulation::step(bool measure) {
  Bodies& bodies = state_.bodies;
  const double dt = settings_.dt;
  auto mark = std::chrono::steady_clock::now();
  // (The kicks visit only the bodies with a force or torque when the last pass listed them.)
  kick(bodies, state_.shapes, 0.5 * dt, owned_, forced_.listed());  // 1
  moves_.add_drift(drift(bodies, state_.shapes, dt, settings_.rotation, owned_), coordinate_scale(state_.box));  // 2
  state_.box.tilt_xy += state_.box.tilt_xy_rate * dt;                // 3
  moves_.note_wrap(wrap_into_box(state_.box, bodies, owned_), state_.box.tilt_xy, built_tilt_);
  const RebuildMoves mine = rebuild_vote();
  counters_.integrate_seconds += seconds_since(mark);
  const std::int64_t evaluation = state_.step + 1;

  // 4: the rebuild vote (every rank's two largest moves) and the ghost refresh travel
  // together, while the owned bodies' sphere frames are computed; a refresh that a rebuild then
  // makes useless costs one message per neighbour. Every refresh message leads with its
  // sender's vote, so when every rank has every other as a neighbour (2 ranks, small grids)
  // the messages are the vote and no collective is needed; otherwise a non-blocking allgather.
  const bool vote_by_refresh = all_neighbours_;
  TopTwo largest;  // (every rank's votes: this rank's and its neighbours', or the allgather's)
  MPI_Request vote = MPI_REQUEST_NULL;
  const double my_two[2] = {mine.first, mine.second};
  if (!vote_by_refresh) {
    votes_.resize(2 * static_cast<std::size_t>(ranks()));
    check_mpi(MPI_Iallgather(my_two, 2, MPI_DOUBLE, votes_.data(), 2, MPI_DOUBLE, comm_, &vote), "MPI_Iallgather");
  }
  pack_refresh(listed_send_, listed_receive_, my_two, refresh_out_, refresh_in_);
  PendingExchange pending;
  pending.start(comm_, neighbours_, refresh_out_, refresh_in_, tag_refresh, counters_.refresh);
  counters_.pack_seconds += seconds_since(mark);
  // 5 (owned), in four chunks with a progress poll after each: above the eager limit a message
  // moves only inside MPI calls (see mpi_session.hpp), so without the polls the refresh and the
  // vote would start moving only when this rank waits for them. (A poll costs about 25 ns: one
  // every 32 bodies was 5% of a 2-rank dilute sphere step; four give a large message as many
  // chances to move, and no scene got slower, docs/parallel.md.)
  const std::size_t chunk = std::max<std::size_t>(32, (owned_ + 3) / 4);
  bool arrived = false;
  int voted = vote_by_refresh ? 1 : 0;
  for (std::size_t begin = 0; begin < owned_; begin += chunk) {
    frames_.update_listed(state_, begin, std::min(owned_, begin + chunk), list_.listed_spheres);
    if (!arrived) arrived = pending.test();
    if (!voted) check_mpi(MPI_Test(&vote, &voted, MPI_STATUS_IGNORE), "MPI_Test");
  }
  counters_.frames_seconds += seconds_since(mark);
  pending.finish(counters_.refresh);  // counts its own wait
  seconds_since(mark);
  if (!vote_by_refresh) {
    check_mpi(MPI_Wait(&vote, MPI_STATUS_IGNORE), "MPI_Wait");
    ++counters_.collective.calls;
    ++counters_.collective.messages;
    counters_.collective.bytes += sizeof(my_two);
    counters_.collective.seconds += seconds_since(mark);
    for (const double v : votes_) largest.keep(v);  // (this rank's among them)
  }
  const TopTwo neighbours_largest = unpack_refresh(listed_receive_, refresh_in_, bodies);
  if (vote_by_refresh) {
    for (const double v : {mine.first, mine.second, neighbours_largest.first, neighbours_largest.second}) largest.keep(v);
  }
  counters_.pack_seconds += seconds_since(mark);
  if (largest.first + largest.second > mine.limit) {
    std::vector<ContactSpring>& carried = carried_springs_;  // (kept: no fresh pages a rebuild)
    list_.touching_springs(state_, frames_, state_.step, carried, true);
    forced_.all = true;  // (migration and the new ghosts move bodies between slots)
    migrate(carried);
    select_ghosts();
    counters_.migrate_seconds += seconds_since(mark);
    frames_.layout(state_);
    frames_.update(state_);                                          // 5 (all, new layout)
    counters_.frames_seconds += seconds_since(mark);
    list_.build(state_, frames_, carried, state_.step, &owned_mask_);
    mark_built();
    counters_.build_seconds += seconds_since(mark);
    ++counters_.rebuilds;
  } else {
    frames_.update_listed(state_, owned_, bodies.size(), list_.listed_spheres);  // 5 (ghosts' listed spheres)
    counters_.frames_seconds += seconds_since(mark);
  }
  ContactTotals totals = compute_forces(state_, frames_, list_, wall_contacts_, settings_.contact, dt, evaluation,
                                        {.update_springs = true, .observe = measure, .owned = &owned_mask_,
                                         .forced = &forced_},
                                        scratch_);                   // 6
  counters_.force_seconds += seconds_since(mark);
  if (measure) last_totals_ = reduce(totals);
  seconds_since(mark);
  add_body_forces();
  kick(bodies, state_.shapes, 0.5 * dt, owned_, forced_.listed());  // 7
  state_.step = evaluation;
  state_.time += dt;
  ++counters_.steps;
  counters_.integrate_seconds += seconds_since(mark);
}

void DistributedSimulation::add_body_forces() {
  if (superdem::add_body_forces(state_, settings_, owned_)) forced_.all = true;
}

void DistributedSimulation::scale_box(const Vec3& factor) {
  // On every body this rank holds: a ghost moves by the same arithmetic as its owner's copy,
  // so it stays identical to it.
  moves_.forget();
  scale_box_affinely(state_, factor);
  check_box();
  check_decomposition(decomposition_.grid(), state_.box, state_.walls, ghost_width_);
}

}  // namespace superdem
