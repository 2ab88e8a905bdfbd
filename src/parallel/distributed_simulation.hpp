#pragma once
/// The time loop of DESIGN.md on many MPI ranks: domain decomposition by body centre
/// (parallel/decomposition.hpp), ghost bodies, migration. The public surface is Simulation's,
/// so that the run command and the protocols can drive either; every member that returns a
/// global value is collective (every rank must call it, in the same order) and returns the
/// same bits on every rank.
///
/// What a rank holds: its owned bodies (centre in its sub-domain at the last rebuild), in id
/// order in slots [0, owned_count()), then its ghosts (bodies owned by a neighbour whose centre
/// lies within the ghost width of this sub-domain). A ghost carries only pose, velocity and
/// angular momentum; its spheres are rebuilt from the shape like any body's (between rebuilds,
/// only those the list refers to). The contact list holds the sphere pairs with at least one
/// owned body; a pair of an owned body and a ghost is evaluated on both ranks (no reverse
/// communication of forces).
///
/// When things move:
///  - every step, after the drift, ghosts are refreshed from their owners (13 doubles each),
///    while the owned bodies' sphere frames are computed;
///  - when the Verlet criterion fires (a global decision: the serial list's test on the two
///    largest moves over all ranks, which travel with the refresh), bodies that
///    left their sub-domain migrate to the new owner with their tangential springs (sphere
///    pairs and walls), the ghosts are chosen again and every list is rebuilt.
///
/// Determinism and bits (docs/parallel.md): the force on an owned body is summed over the same
/// contacts in the same order as in the serial engine (the list orders pairs by global id, and
/// a ghost has the same wrapped position as its owner's body, so the minimum image is the same
/// arithmetic), and each body advances by the same arithmetic. Hence the trajectory (positions,
/// orientations, velocities, springs) is bitwise identical on any number of ranks, and to the
/// serial Simulation's. Global sums (observe(), last_totals()) are added in rank order: the
/// same bits for the same rank count, on every rank; the serial bits on one rank; rounding-
/// level differences between rank counts.
#include <algorithm>
#include <array>
#include <cstdint>
#include "parallel/mpi.hpp"
#include <vector>

#include "dynamics/simulation.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/neighbour_exchange.hpp"

namespace superdem {

/// Communication counters of one rank (sends), by kind.
/// The two largest of values kept one at a time (the rebuild vote's).
struct TopTwo {
  double first = 0.0, second = 0.0;
  void keep(double v) { keep_top_two(first, second, v); }
};

struct DistributedCounters {
  CommCounters refresh;    ///< ghost refresh, every step
  CommCounters migration;  ///< bodies and springs moving to a new owner, at rebuilds
  CommCounters ghosts;     ///< ghost (re)selection, at rebuilds
  CommCounters collective; ///< the rebuild vote (one allgather per step, when not in the refresh) and global sums
  std::int64_t steps = 0, rebuilds = 0, migrated = 0;
  /// Wall time of this rank's compute phases, in seconds (for the performance model): the
  /// kicks and drift, the sphere frames, the list builds, the force pass.
  double integrate_seconds = 0, frames_seconds = 0, build_seconds = 0, force_seconds = 0;
  /// And the rest of the step: packing and unpacking the refresh, and the rebuild's migration
  /// and ghost selection (their messages included; those also count in `migration`, `ghosts`).
  double pack_seconds = 0, migrate_seconds = 0;
};

class DistributedSimulation : public Engine {
 public:
  /// `global` is the whole system, the same on every rank (each rank keeps what it owns).
  /// `grid` fixes the rank grid; {0, 0, 0} lets choose_grid() pick it from the box.
  /// Collective over `comm`, which must outlive the object. Throws superdem::Error (the same on
  /// every rank) when the box cannot be decomposed, before any work.
  DistributedSimulation(const SystemState& global, SimulationSettings settings, MPI_Comm comm = MPI_COMM_WORLD,
                        std::array<int, 3> grid = {0, 0, 0});

  void step(bool measure = false) override;  ///< collective

  Observation observe() const override;                  ///< collective; global values
  std::vector<ContactRecord> contacts() const override;  ///< collective; every touching contact, see below
  /// Collective: the whole SystemState (bodies sorted by id, springs in key order), as
  /// Simulation::snapshot() would give. ContactRecord slots from contacts() index its bodies.
  SystemState snapshot() const override;
  /// Collective (every rank passes the same factor): Simulation::scale_box.
  void scale_box(const Vec3& factor) override;

  const SimulationSettings& settings() const override { return settings_; }
  /// Change between steps only, identically on every rank (protocols set drag_time).
  SimulationSettings& mutable_settings() override { return settings_; }
  /// Global totals of the last step(true), as Simulation::last_totals().
  const ContactTotals& last_totals() const override { return last_totals_; }

  std::int64_t step_count() const override { return state_.step; }
  double time() const override { return state_.time; }
  const Box& box() const override { return state_.box; }
  const std::vector<Shape>& shapes() const override { return state_.shapes; }
  /// Walls are known to every rank; change them between steps, identically on every rank.
  const std::vector<Wall>& walls() const override { return state_.walls; }
  std::vector<Wall>& mutable_walls() override { return state_.walls; }
  std::size_t global_body_count() const override { return global_bodies_; }
  const Bodies& local_bodies() const override { return state_.bodies; }
  /// The owned bodies, slots [0, owned_count()), for protocols that change velocities or
  /// angular momenta between steps (FIRE, quenches); their ghost copies follow at the next
  /// refresh. Positions change only through scale_box (the rebuild vote measures again after
  /// this call, as after scale_box: MoveBound).
  Bodies& mutable_local_bodies() override {
    moves_.forget();
    forced_.all = true;
    return state_.bodies;
  }
  /// Collective: per-entry sums over the ranks, added in rank order (the same bits on every
  /// rank), for protocols' global sums over owned bodies; and the largest value.
  std::vector<double> sum_over_ranks(const std::vector<double>& local) const override;
  double max_over_ranks(double local) const override;

  // This rank's share (not collective).
  const SystemState& local_state() const { return state_; }  ///< owned bodies first, then ghosts
  std::size_t owned_count() const override { return owned_; }
  std::size_t ghost_count() const { return state_.bodies.size() - owned_; }
  std::size_t candidate_pairs() const override { return list_.sphere_a.size(); }  ///< this rank's list
  std::int64_t list_builds() const override { return list_.builds(); }
  std::uint64_t draw_random() override { return state_.rng(); }  ///< every rank holds the same stream
  const Decomposition& decomposition() const { return decomposition_; }
  const std::vector<int>& neighbours() const { return neighbours_; }
  double ghost_width() const { return ghost_width_; }
  /// Ghosts' contact spheres, and those of them the list refers to (the ones a step moves).
  std::size_t ghost_contact_spheres() const { return frames_.offset.size() - static_cast<std::size_t>(frames_.first[owned_]); }
  std::size_t ghost_spheres_in_list() const {
    const std::vector<int>& listed = list_.listed_spheres;
    const auto first_ghost = std::lower_bound(listed.begin(), listed.end(), frames_.first[owned_]);
    return static_cast<std::size_t>(listed.end() - first_ghost);
  }
  /// Ghosts the list refers to (refreshed every step).
  std::size_t listed_ghosts() const {
    std::size_t n = 0;
    for (const auto& r : listed_receive_) n += r.size();
    return n;
  }
  const DistributedCounters& counters() const { return counters_; }
  int rank() const { return decomposition_.rank(); }
  int ranks() const { return decomposition_.ranks(); }
  MPI_Comm comm() const { return comm_; }

 private:
  void check_box() const;
  void select_ghosts();
  using SlotLists = std::vector<std::vector<int>>;  ///< per neighbour
  /// A refresh message: the sender's rebuild vote (its two largest moves), then 13 doubles per
  /// ghost (9 for centred spheres).
  void pack_refresh(const SlotLists& send, const SlotLists& receive, const double (&vote)[2],
                    std::vector<Buffer>& out, std::vector<Buffer>& in) const;
  /// Returns the two largest of the votes received.
  TopTwo unpack_refresh(const SlotLists& receive, const std::vector<Buffer>& in, Bodies& target) const;
  void refresh_ghosts(Bodies& target) const;  ///< writes every ghost slot of `target`
  void agree_listed_ghosts();
  void migrate(std::vector<ContactSpring>& carried);
  void mark_built();
  /// This rank's rebuild vote: the two largest move bounds of its owned bodies since the build
  /// (or bounds of them), and the limit that the two largest over all ranks, summed, must not
  /// pass (the same on every rank).
  RebuildMoves rebuild_vote();
  void add_body_forces();
  ContactTotals evaluate_unchanged(std::vector<ContactRecord>* records) const;
  ContactTotals reduce(const ContactTotals& local) const;

  // Message tags (exchange() also uses tag + 1 for sizes).
  static constexpr int tag_ghosts = 10, tag_refresh = 20, tag_migration = 30, tag_listed = 40;
  /// Doubles per ghost refresh: position (3), orientation (4), velocity (3), angular momentum (3);
  /// without the orientation where every shape is orientation-free (centred spheres), whose
  /// orientations never change (drift leaves them), so that a ghost keeps the one it was sent at
  /// the last rebuild: 4 of the 13 doubles, which a 2-rank dense sphere step spent about 2% of
  /// its time packing, unpacking and sending.
  static constexpr std::size_t refresh_doubles = 13, refresh_doubles_turn_free = 9;

  MPI_Comm comm_;
  SimulationSettings settings_;
  Decomposition decomposition_;
  std::vector<int> neighbours_;
  bool all_neighbours_ = false;  ///< every rank has every other as a neighbour (the same on all ranks)
  double ghost_width_ = 0.0;
  double largest_bounding_radius_ = 0.0;
  std::size_t global_bodies_ = 0;

  SystemState state_;     ///< owned [0, owned_), ghosts after; history fields stay empty
  std::size_t owned_ = 0;
  std::vector<char> owned_mask_;                 ///< per slot
  std::vector<ContactSpring> carried_springs_;   ///< a rebuild's springs to carry (a buffer kept between rebuilds)
  std::vector<std::pair<std::int64_t, int>> leaving_;  ///< a migration's leaving bodies: id, neighbour index
  SlotLists send_slots_;                         ///< per neighbour: owned slots it holds as ghosts
  std::vector<std::size_t> receive_first_;       ///< per neighbour: first ghost slot (size n + 1)
  SlotLists receive_slots_;                      ///< per neighbour: its ghost slots, in order
  /// Per neighbour, between rebuilds: the owned slots whose ghosts its list refers to, and this
  /// rank's ghost slots that the list refers to (the only ones a step refreshes; the others
  /// are needed only by the next rebuild, which sends them again).
  SlotLists listed_send_, listed_receive_;
  std::vector<Buffer> refresh_out_, refresh_in_; ///< kept between steps: no allocation per step

  SphereFrames frames_;
  ContactList list_;
  WallContacts wall_contacts_;
  mutable ForceScratch scratch_;
  ForcedBodies forced_;  ///< the bodies (owned and ghosts) the last force pass pushed, if few
  // The copies evaluate_unchanged measures on, kept between calls: assigning into them reuses
  // their memory (a fresh copy per call allocated and page-faulted the whole list and state:
  // 0.4-0.9 ms of the guard's 1 ms check on the 2,048-sphere gas, against 60 us when reused).
  mutable SystemState measure_state_;
  mutable ContactList measure_list_;
  mutable WallContacts measure_walls_;
  ContactTotals last_totals_;

  std::vector<Vec3> built_unwrapped_;   ///< owned bodies at the last rebuild
  std::vector<Quat> built_orientation_;
  Vec3 built_length_ = Vec3::Zero();
  double built_tilt_ = 0.0;
  double built_centre_y_ = 0.0;  ///< the box's centre along y at the build (the affine moves')
  MoveBound moves_{1.0};  ///< the owned centred spheres' largest move since the build
  std::vector<double> votes_;  ///< every rank's vote, when it travels by a collective

  mutable DistributedCounters counters_;
};

}  // namespace superdem
