#include "dynamics/simulation.hpp"

#include <fmt/format.h>

#include "boundary/periodic.hpp"
#include "io/error.hpp"

namespace superdem {

Simulation::Simulation(SystemState state, SimulationSettings settings)
    : state_(std::move(state)), settings_(settings), list_(settings.skin) {
  if (!(settings_.dt > 0.0)) throw Error("dt", "the time step must be positive");
  if (!(settings_.skin > 0.0)) throw Error("skin", "the skin must be positive");
  check_box_reach();
  wrap_into_box(state_.box, state_.bodies);
  frames_.layout(state_);
  frames_.update(state_);
  list_.build(state_, frames_, state_.step - 1);
  if (state_.forces_current) {
    // A checkpoint: forces and springs are those of the uninterrupted run after its last step.
    list_.restore_springs(state_, frames_, state_.contact_history, state_.step);
    for (const WallSpring& w : state_.wall_history)
      wall_contacts_.entries[{w.body, w.sphere, w.wall}] = {w.spring, state_.step};
  } else {
    // A fresh start: springs start empty and are not advanced by the set-up evaluation.
    compute_forces(state_, frames_, list_, wall_contacts_, settings_.contact, settings_.dt, state_.step,
                   {.update_springs = false, .observe = false}, scratch_);
    add_body_forces();
    state_.forces_current = true;
  }
  state_.contact_history.clear();
  state_.wall_history.clear();
}

void Simulation::step(bool measure) {
  Bodies& bodies = state_.bodies;
  const double dt = settings_.dt;
  // (The kicks visit only the bodies with a force or torque when the last pass listed them.)
  kick(bodies, state_.shapes, 0.5 * dt, all_bodies, forced_.listed());  // 1
  list_.note_drift(drift(bodies, state_.shapes, dt, settings_.rotation), state_.box);  // 2
  state_.box.tilt_xy += state_.box.tilt_xy_rate * dt;        // 3 (homogeneous shear)
  list_.note_wrap(wrap_into_box(state_.box, bodies), state_.box);
  const std::int64_t evaluation = state_.step + 1;
  if (list_.needs_rebuild(state_)) {                         // 4, 5: all frames, a new list
    frames_.update(state_);
    list_.build(state_, frames_, state_.step);
  } else {
    frames_.update_listed(state_, 0, bodies.size(), list_.listed_spheres);  // 5: what the list reads
  }
  ContactTotals totals = compute_forces(state_, frames_, list_, wall_contacts_, settings_.contact, dt, evaluation,
                                        {.update_springs = true, .observe = measure, .forced = &forced_},
                                        scratch_);  // 6
  if (measure) last_totals_ = std::move(totals);
  add_body_forces();
  kick(bodies, state_.shapes, 0.5 * dt, all_bodies, forced_.listed());  // 7
  state_.step = evaluation;
  state_.time += dt;
}

KineticEnergy global_kinetic_energy(const Engine& engine) {
  const KineticEnergy local = kinetic_energy(engine.local_bodies(), engine.shapes(), engine.owned_count());
  const std::vector<double> sum = engine.sum_over_ranks({local.translational, local.rotational});
  return {sum[0], sum[1]};
}

bool add_body_forces(SystemState& state, const SimulationSettings& settings, std::size_t count) {
  Bodies& bodies = state.bodies;
  if (settings.gravity != Vec3::Zero())
    for (std::size_t b = 0; b < count; ++b) bodies.force[b] += state.shapes[bodies.shape[b]].mass() * settings.gravity;
  if (settings.drag_time > 0.0) {
    // The half-step velocities of this evaluation; I omega = L for the torque.
    const double rate = 1.0 / settings.drag_time;
    for (std::size_t b = 0; b < count; ++b) {
      bodies.force[b] -= (rate * state.shapes[bodies.shape[b]].mass()) * bodies.velocity[b];
      bodies.torque[b] -= rate * bodies.angular_momentum[b];
    }
  }
  return settings.gravity != Vec3::Zero() || settings.drag_time > 0.0;
}

void scale_box_affinely(SystemState& state, const Vec3& factor) {
  Box& box = state.box;
  const Vec3 centre = box.lo + 0.5 * box.length;
  for (Vec3& x : state.bodies.position) x = centre + (x - centre).cwiseProduct(factor);
  box.length = box.length.cwiseProduct(factor);
  box.lo = centre - 0.5 * box.length;
  for (Wall& w : state.walls) w.point = centre + (w.point - centre).cwiseProduct(factor);
}

void Simulation::add_body_forces() {
  if (superdem::add_body_forces(state_, settings_, state_.bodies.size())) forced_.all = true;
}

void Simulation::scale_box(const Vec3& factor) {
  list_.forget_moves();
  scale_box_affinely(state_, factor);
  check_box_reach();
}

void Simulation::check_box_reach() const {
  // Minimum image must be the nearest image for every pair within reach (DESIGN.md invariant).
  const double reach = list_.required_reach(state_);
  for (int a = 0; a < 3; ++a) {
    if (state_.box.periodic[a] && state_.box.length(a) <= 2.0 * reach)
      throw Error("box", fmt::format("periodic length {} along {} must exceed twice the contact reach {} "
                                     "(two bounding radii + skin)",
                                     state_.box.length(a), "xyz"[a], reach));
  }
}

ContactTotals Simulation::evaluate_unchanged(std::vector<ContactRecord>* records) const {
  // The force pass on copies, tagged as the next evaluation so that live springs count, with
  // springs not advanced: measuring changes nothing.
  measure_state_ = state_;
  measure_list_ = list_;
  measure_walls_ = wall_contacts_;
  return compute_forces(measure_state_, frames_, measure_list_, measure_walls_, settings_.contact, settings_.dt,
                        state_.step + 1, {.update_springs = false, .observe = true, .records = records}, scratch_);
}

Observation Simulation::observe() const {
  Observation o;
  o.step = state_.step;
  o.time = state_.time;
  o.kinetic = kinetic_energy(state_.bodies, state_.shapes);
  const ContactTotals totals = evaluate_unchanged(nullptr);
  o.elastic_energy = totals.elastic_energy;
  o.sphere_contacts = totals.sphere_contacts;
  o.body_contacts = totals.body_contacts;
  o.wall_contacts = totals.wall_contacts;
  Mat3 kinetic = Mat3::Zero();
  const Bodies& bodies = state_.bodies;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double m = state_.shapes[bodies.shape[b]].mass();
    kinetic += m * bodies.velocity[b] * bodies.velocity[b].transpose();
    o.momentum += m * bodies.velocity[b];
    Vec3 x = bodies.position[b];
    x += bodies.image[b].cast<double>().cwiseProduct(state_.box.length);
    x.x() += bodies.image[b].y() * state_.box.tilt_xy;
    o.angular_momentum += x.cross(m * bodies.velocity[b]) + bodies.angular_momentum[b];
  }
  o.stress = (kinetic + totals.virial) / state_.box.volume();
  o.pressure = o.stress.trace() / 3.0;
  return o;
}

std::vector<ContactRecord> Simulation::contacts() const {
  std::vector<ContactRecord> records;
  evaluate_unchanged(&records);
  return records;
}

SystemState Simulation::snapshot() const {
  SystemState s;
  snapshot_into(s, true);
  return s;
}

void Simulation::snapshot_into(SystemState& s, bool canonical) const {
  s = state_;
  list_.touching_springs(state_, frames_, state_.step, s.contact_history, canonical);
  for (const auto& [key, entry] : wall_contacts_.entries) {  // (in key order: the canonical one)
    if (entry.last_touch != state_.step) continue;
    s.wall_history.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), entry.spring});
  }
  s.forces_current = true;
}

}  // namespace superdem
