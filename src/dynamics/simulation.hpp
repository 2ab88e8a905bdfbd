#pragma once
/// The time loop of DESIGN.md ("One time step"), serial. A Simulation owns the SystemState and
/// the derived, rebuildable structures (sphere frames, contact list); nothing in those is state:
/// a Simulation made from the same SystemState continues bit for bit.
#include <cstdint>
#include <functional>

#include "contact/contact_law.hpp"
#include "dynamics/force_pass.hpp"
#include "dynamics/integrator.hpp"
#include "neighbor/contact_list.hpp"
#include "neighbor/sphere_frames.hpp"
#include "state/system_state.hpp"

namespace superdem {

struct SimulationSettings {
  ContactParameters contact;
  double dt = 1e-4;      ///< time step, in the clock unit of PHYSICS.md §1
  double skin = 0.02;    ///< Verlet skin, in a (see README: the dense list scales with it)
  RotationScheme rotation = RotationScheme::no_squish;
  Vec3 gravity = Vec3::Zero();  ///< uniform acceleration on every body, reduced units
  /// Viscous drag toward rest (a zero-temperature Langevin bath without noise): F = -m v / t,
  /// T = -I omega / t. 0 turns it off. Protocols use it during compression only.
  double drag_time = 0.0;
};

/// What a log line reports.
struct Observation {
  std::int64_t step = 0;
  double time = 0.0;
  KineticEnergy kinetic;
  double elastic_energy = 0.0;
  double pressure = 0.0;  ///< (kinetic + contact virial) / (3 V), reduced units
  Mat3 stress = Mat3::Zero();
  std::int64_t sphere_contacts = 0, body_contacts = 0, wall_contacts = 0;
  Vec3 momentum = Vec3::Zero();
  Vec3 angular_momentum = Vec3::Zero();  ///< about the origin, from unwrapped positions
};

/// What the run command and the protocols need from an engine, serial (Simulation) or
/// distributed (parallel/distributed_simulation.hpp), so that they are written once. In the
/// distributed engine the members returning global values are collective: every rank calls
/// them in the same order and gets the same bits. Between steps a driver may change the
/// settings, the walls (identically on every rank), the box by scale_box, and the velocities and
/// angular momenta of the owned bodies (mutable_local_bodies(), slots [0, owned_count())).
class Engine {
 public:
  virtual ~Engine() = default;
  virtual void step(bool measure = false) = 0;
  void run(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) step(false);
  }
  virtual Observation observe() const = 0;                  ///< global
  virtual std::vector<ContactRecord> contacts() const = 0;  ///< global, serial order; slots index snapshot()
  virtual SystemState snapshot() const = 0;                 ///< global, bodies in id order
  virtual void scale_box(const Vec3& factor) = 0;
  virtual const SimulationSettings& settings() const = 0;
  virtual SimulationSettings& mutable_settings() = 0;
  virtual const ContactTotals& last_totals() const = 0;     ///< global, of the last step(true)
  virtual std::int64_t step_count() const = 0;
  virtual double time() const = 0;
  virtual const Box& box() const = 0;
  virtual const std::vector<Shape>& shapes() const = 0;
  virtual const std::vector<Wall>& walls() const = 0;
  virtual std::vector<Wall>& mutable_walls() = 0;
  virtual std::size_t global_body_count() const = 0;
  /// This rank's bodies: the owned ones in slots [0, owned_count()), then (distributed) ghosts.
  virtual const Bodies& local_bodies() const = 0;
  virtual Bodies& mutable_local_bodies() = 0;
  virtual std::size_t owned_count() const = 0;
  /// Per-entry global sums over owned bodies' contributions (rank order), and the largest value.
  virtual std::vector<double> sum_over_ranks(const std::vector<double>& local) const = 0;
  virtual double max_over_ranks(double local) const = 0;
  virtual std::int64_t list_builds() const = 0;       ///< this rank's
  virtual std::size_t candidate_pairs() const = 0;    ///< this rank's
  /// One draw of the state's random stream (seeded by the case, checkpointed with the state):
  /// collective, every rank draws the same value, so protocols that randomise stay bit for bit
  /// restartable.
  virtual std::uint64_t draw_random() = 0;
};

/// Collective: the kinetic energy of every body (owned bodies per rank, added in rank order;
/// on one rank exactly kinetic_energy() of the whole state).
KineticEnergy global_kinetic_energy(const Engine& engine);

/// Gravity and the viscous drag of `settings` on the first `count` bodies (the owned ones).
/// Returns whether it pushed them (either is on): then every body has a force (ForcedBodies).
bool add_body_forces(SystemState& state, const SimulationSettings& settings, std::size_t count);
/// Deforms the box affinely by `factor` per axis about its centre, moving every body centre
/// and wall with it (LAMMPS fix deform remap x); velocities are left as they are.
void scale_box_affinely(SystemState& state, const Vec3& factor);

class Simulation : public Engine {
 public:
  Simulation(SystemState state, SimulationSettings settings);

  /// One velocity-Verlet step. With `measure`, the step's own force evaluation also fills
  /// last_totals() (contact counts, virial, elastic energy) at no extra pass.
  void step(bool measure = false) override;
  /// Runs n steps.
  void run(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) step();
  }

  /// Measures the current state (re-evaluates the contact totals without changing anything).
  Observation observe() const override;
  /// Every touching contact of the current state, with its forces (changes nothing).
  std::vector<ContactRecord> contacts() const override;

  const SystemState& state() const { return state_; }
  SystemState& mutable_state() {  // (the caller may move or push bodies: measured again)
    list_.forget_moves();
    forced_.all = true;
    return state_;
  }
  const SimulationSettings& settings() const override { return settings_; }
  SimulationSettings& mutable_settings() override { return settings_; }
  const ContactTotals& last_totals() const override { return last_totals_; }
  // The Engine surface shared with DistributedSimulation (src/parallel/).
  std::int64_t step_count() const override { return state_.step; }
  double time() const override { return state_.time; }
  const Box& box() const override { return state_.box; }
  const std::vector<Shape>& shapes() const override { return state_.shapes; }
  const std::vector<Wall>& walls() const override { return state_.walls; }
  std::vector<Wall>& mutable_walls() override { return state_.walls; }
  std::size_t global_body_count() const override { return state_.bodies.size(); }
  const Bodies& local_bodies() const override { return state_.bodies; }
  Bodies& mutable_local_bodies() override {  // (as mutable_state)
    list_.forget_moves();
    forced_.all = true;
    return state_.bodies;
  }
  std::size_t owned_count() const override { return state_.bodies.size(); }
  std::vector<double> sum_over_ranks(const std::vector<double>& local) const override { return local; }
  double max_over_ranks(double local) const override { return local; }

  /// Deforms the box affinely by `factor` per axis about its centre, moving the body centres
  /// with it (LAMMPS fix deform remap x); velocities are left as they are.
  void scale_box(const Vec3& factor) override;
  /// The state with the contact history in its canonical, id-keyed form (for checkpoints).
  SystemState snapshot() const override;
  /// snapshot() into `out`, reusing its storage; the contact history is in list order unless
  /// `canonical` (sort_springs puts it in order later): for a copy that may never be read.
  void snapshot_into(SystemState& out, bool canonical) const;
  std::int64_t list_builds() const override { return list_.builds(); }
  std::size_t candidate_pairs() const override { return list_.sphere_a.size(); }
  std::uint64_t draw_random() override { return state_.rng(); }
  const ContactList& contact_list() const { return list_; }
  const ForcedBodies& forced_bodies() const { return forced_; }
  const SphereFrames& frames() const { return frames_; }

 private:
  void add_body_forces();
  void check_box_reach() const;
  ContactTotals evaluate_unchanged(std::vector<ContactRecord>* records) const;
  SystemState state_;
  ContactTotals last_totals_;
  SimulationSettings settings_;
  SphereFrames frames_;
  ContactList list_;
  WallContacts wall_contacts_;
  ForcedBodies forced_;  ///< the bodies the last force pass pushed, if few (kicks; next zeroing)
  mutable ForceScratch scratch_;
  // The copies evaluate_unchanged measures on, kept between calls: assigning into them reuses
  // their memory (a fresh copy per call allocated and page-faulted the whole list and state:
  // 0.4-0.9 ms of the guard's 1 ms check on the 2,048-sphere gas, against 60 us when reused).
  mutable SystemState measure_state_;
  mutable ContactList measure_list_;
  mutable WallContacts measure_walls_;
};

}  // namespace superdem
