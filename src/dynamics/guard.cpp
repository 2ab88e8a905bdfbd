#include "dynamics/guard.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "boundary/periodic.hpp"
#include "io/error.hpp"

namespace superdem {

double parallel_contact_time(const ContactParameters& p, int springs, double m_eff) {
  const double omega0_squared = springs * p.kn / m_eff;
  const double beta = 0.5 * p.gamma_n;
  const double omega_squared = omega0_squared > beta * beta ? omega0_squared - beta * beta : omega0_squared;
  return M_PI / std::sqrt(omega_squared);
}

namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
bool finite(const Quat& q) { return finite(q.vec()) && std::isfinite(q.w()); }

std::string text(const Vec3& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z()); }

struct SafeStep {
  double dt = 0.0;
  std::string basis;
};

/// The safe dt of GuardSettings: t_c/50 of the stiffest touching body pair (or wall contact),
/// capped by the rotation limit. Non-finite entries are skipped (every comparison with NaN is
/// false), so it is usable on a state that just failed the finiteness check.
SafeStep safe_step(const Simulation& sim, const GuardSettings& g) {
  const SystemState& state = sim.state();
  const Bodies& bodies = state.bodies;
  const ContactList& list = sim.contact_list();
  const SphereFrames& frames = sim.frames();
  const ContactParameters& p = sim.settings().contact;
  const SphereOffset* offset = frames.offset.data();

  std::vector<int> touching(list.body_pairs.size(), 0);
  std::vector<Vec3> branch(list.body_pairs.size());
  const PeriodicImages images(state.box);
  for (std::size_t k = 0; k < list.body_pairs.size(); ++k) {
    const BodyPair& bp = list.body_pairs[k];
    branch[k] = images.minimum_image(bodies.position[bp.i] - bodies.position[bp.j]);
  }
  for (std::size_t c = 0; c < list.sphere_a.size(); ++c) {
    const SphereOffset& a = offset[list.sphere_a[c]];
    const SphereOffset& b = offset[list.sphere_b[c]];
    const Vec3 d = branch[list.pair_of[c]] + Vec3(a.x - b.x, a.y - b.y, a.z - b.z);
    if (d.squaredNorm() < (a.radius + b.radius) * (a.radius + b.radius)) ++touching[list.pair_of[c]];
  }
  double best_rate = 0.0;  // n / m_eff
  int best_n = 0;
  double best_m = 0.0;
  std::string who;
  for (std::size_t k = 0; k < touching.size(); ++k) {
    if (touching[k] == 0) continue;
    const BodyPair& bp = list.body_pairs[k];
    const double rate = touching[k] / list.pair_m_eff[k];
    if (rate > best_rate) {
      best_rate = rate;
      best_n = touching[k];
      best_m = list.pair_m_eff[k];
      who = fmt::format("bodies {} and {}", bodies.id[bp.i], bodies.id[bp.j]);
    }
  }
  for (const Wall& wall : state.walls) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const double height = (bodies.position[b] - wall.point).dot(wall.normal);
      int n = 0;
      for (int k = frames.first[b]; k < frames.first[b + 1]; ++k)
        if (offset[k].radius - height - Vec3(offset[k].x, offset[k].y, offset[k].z).dot(wall.normal) > 0.0) ++n;
      const double m = state.shapes[bodies.shape[b]].mass();
      if (n > 0 && n / m > best_rate) {
        best_rate = n / m;
        best_n = n;
        best_m = m;
        who = fmt::format("body {} on a wall", bodies.id[b]);
      }
    }
  }
  SafeStep out;
  if (best_n > 0) {
    out.dt = g.safe_fraction * parallel_contact_time(p, best_n, best_m);
    out.basis = fmt::format("{:.3g} t_c of the stiffest touching pair, {}: {} sphere contact{} in parallel, m_eff {:.4g}",
                            g.safe_fraction, who, best_n, best_n == 1 ? "" : "s", best_m);
  } else if (bodies.size() >= 2 || !state.walls.empty()) {
    double lightest = std::numeric_limits<double>::infinity();
    for (int s : bodies.shape) lightest = std::min(lightest, state.shapes[s].mass());
    const double m_eff = state.walls.empty() ? 0.5 * lightest : lightest;
    out.dt = g.safe_fraction * parallel_contact_time(p, 1, m_eff);
    out.basis = fmt::format("{:.3g} t_c of the lightest pair (nothing touches), m_eff {:.4g}", g.safe_fraction, m_eff);
  }
  if (out.dt == 0.0) {  // a lone body: no contact can ever happen
    out.dt = std::numeric_limits<double>::infinity();
    out.basis = "a lone body";
  }
  double fastest = 0.0;
  std::int64_t spinner = -1;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Shape& shape = state.shapes[bodies.shape[b]];
    if (shape.orientation_free) continue;
    const double w = angular_velocity_of(shape, bodies.orientation[b], bodies.angular_momentum[b]).norm();
    if (w > fastest) {
      fastest = w;
      spinner = bodies.id[b];
    }
  }
  if (fastest > 0.0 && g.max_rotation_per_step / fastest < out.dt) {
    out.dt = g.max_rotation_per_step / fastest;
    out.basis = fmt::format("at most {:.3g} rad per step for the fastest spinning body {} (|omega| {:.4g})",
                            g.max_rotation_per_step, spinner, fastest);
  }
  return out;
}

std::optional<GuardViolation> find_non_finite(const Simulation& sim) {
  const Bodies& b = sim.state().bodies;
  std::size_t count = 0, first = b.size();
  std::string what;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const char* field = nullptr;
    std::string value;
    if (!finite(b.position[k])) field = "position", value = text(b.position[k]);
    else if (!finite(b.orientation[k])) field = "orientation", value = text(b.orientation[k].vec());
    else if (!finite(b.velocity[k])) field = "velocity", value = text(b.velocity[k]);
    else if (!finite(b.angular_momentum[k])) field = "angular momentum", value = text(b.angular_momentum[k]);
    else if (!finite(b.force[k])) field = "force", value = text(b.force[k]);
    else if (!finite(b.torque[k])) field = "torque", value = text(b.torque[k]);
    if (!field) continue;
    if (count++ == 0) {
      first = k;
      what = fmt::format("non-finite {} {}", field, value);
    }
  }
  if (count == 0) return std::nullopt;
  GuardViolation v;
  v.kind = GuardCheck::non_finite;
  v.body_id = b.id[first];
  v.seen = count == 1 ? what : fmt::format("{} ({} bodies non-finite in all)", what, count);
  return v;
}

std::optional<GuardViolation> find_deep_overlap(const Simulation& sim, const GuardSettings& g) {
  const SystemState& state = sim.state();
  const Bodies& bodies = state.bodies;
  const ContactList& list = sim.contact_list();
  const SphereFrames& frames = sim.frames();
  const SphereOffset* offset = frames.offset.data();
  double worst = 0.0;  // overlap / smaller radius
  std::int64_t worst_candidate = -1;
  int worst_wall = -1, worst_wall_sphere = -1;
  const PeriodicImages images(state.box);
  // Only the candidates that touched in the last force evaluation can overlap: the positions
  // are those it was evaluated at (the check runs between steps), so the others are skipped
  // (55,200 candidates, 3,517 touching in the dense s = 3 scene).
  const std::int64_t evaluated = state.step;
  for (std::size_t c = 0; c < list.sphere_a.size(); ++c) {
    if (list.last_touch[c] != evaluated) continue;
    const BodyPair& bp = list.body_pairs[list.pair_of[c]];
    const SphereOffset& a = offset[list.sphere_a[c]];
    const SphereOffset& b = offset[list.sphere_b[c]];
    const Vec3 d = images.minimum_image(bodies.position[bp.i] - bodies.position[bp.j]) +
                   Vec3(a.x - b.x, a.y - b.y, a.z - b.z);
    const double ratio = (a.radius + b.radius - d.norm()) / std::min(a.radius, b.radius);
    if (ratio > worst) {
      worst = ratio;
      worst_candidate = static_cast<std::int64_t>(c);
    }
  }
  for (std::size_t w = 0; w < state.walls.size(); ++w) {
    const Wall& wall = state.walls[w];
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const double height = (bodies.position[b] - wall.point).dot(wall.normal);
      // Beyond its bounding radius no sphere overlaps (and the frames move only the spheres
      // that can touch, SphereFrames::update_listed).
      if (height > state.shapes[bodies.shape[b]].bounding_radius) continue;
      for (int k = frames.first[b]; k < frames.first[b + 1]; ++k) {
        const SphereOffset& s = offset[k];
        const double ratio = (s.radius - height - Vec3(s.x, s.y, s.z).dot(wall.normal)) / s.radius;
        if (ratio > worst) {
          worst = ratio;
          worst_candidate = -1;
          worst_wall = static_cast<int>(w);
          worst_wall_sphere = k;
        }
      }
    }
  }
  if (!(worst > g.overlap_fraction)) return std::nullopt;

  GuardViolation v;
  v.kind = GuardCheck::overlap;
  const ContactParameters& p = sim.settings().contact;
  if (worst_candidate >= 0) {
    const std::size_t c = static_cast<std::size_t>(worst_candidate);
    const BodyPair& bp = list.body_pairs[list.pair_of[c]];
    const SphereOffset& a = offset[list.sphere_a[c]];
    const SphereOffset& b = offset[list.sphere_b[c]];
    const Vec3 oa(a.x, a.y, a.z), ob(b.x, b.y, b.z);
    const Vec3 raw = bodies.position[bp.i] - bodies.position[bp.j];
    const Vec3 branch = minimum_image(state.box, raw);
    const Vec3 d = branch + oa - ob;
    const Vec3 n = d / d.norm();
    const double overlap = a.radius + b.radius - d.norm();
    // Approach speed at the contact point (the middle of the overlap), as the force pass takes it.
    const Vec3 lever_i = oa - (a.radius - 0.5 * overlap) * n, lever_j = lever_i + branch;
    const Shape& si = state.shapes[bodies.shape[bp.i]];
    const Shape& sj = state.shapes[bodies.shape[bp.j]];
    Vec3 v_j = bodies.velocity[bp.j];
    v_j.x() += y_image_shift(state.box, raw) * state.box.tilt_xy_rate;
    const Vec3 v_rel = bodies.velocity[bp.i] +
                       angular_velocity_of(si, bodies.orientation[bp.i], bodies.angular_momentum[bp.i]).cross(lever_i) -
                       v_j - angular_velocity_of(sj, bodies.orientation[bp.j], bodies.angular_momentum[bp.j]).cross(lever_j);
    const double approach = -v_rel.dot(n);
    // The deepest an undamped single spring would go at that speed: v / omega0.
    const double physical = std::max(approach, 0.0) * std::sqrt(list.pair_m_eff[list.pair_of[c]] / p.kn);
    v.body_id = bodies.id[bp.i];
    v.other_body_id = bodies.id[bp.j];
    v.seen = fmt::format("sphere {} (r {:.4g}) overlaps sphere {} of body {} (r {:.4g}) by {:.4g} a = {:.3g} of the "
                         "smaller radius (limit {:.3g}); ",
                         frames.sphere_in_shape[list.sphere_a[c]], a.radius, frames.sphere_in_shape[list.sphere_b[c]],
                         v.other_body_id, b.radius, overlap, worst, g.overlap_fraction);
    v.seen += approach > 0 ? fmt::format("approach speed {:.4g}, at which a free impact goes {:.3g} a deep", approach, physical)
                           : fmt::format("separating at {:.4g}", -approach);
    if (physical > g.overlap_fraction * std::min(a.radius, b.radius))
      v.seen += " (the impact itself is that violent: a smaller dt will not prevent it)";
  } else {
    int body = 0;
    while (frames.first[body + 1] <= worst_wall_sphere) ++body;
    const SphereOffset& s = offset[worst_wall_sphere];
    const double approach = -bodies.velocity[body].dot(state.walls[worst_wall].normal);
    v.body_id = bodies.id[body];
    v.seen = fmt::format("sphere {} (r {:.4g}) overlaps wall {} by {:.4g} a = {:.3g} of its radius (limit {:.3g}); "
                         "body approach speed {:.4g}",
                         frames.sphere_in_shape[worst_wall_sphere], s.radius, worst_wall, worst * s.radius, worst,
                         g.overlap_fraction, approach);
  }
  return v;
}

double mechanical_energy(const Simulation& sim) {
  const Observation o = sim.observe();
  return o.kinetic.total() + o.elastic_energy;
}

}  // namespace

RuntimeGuard::RuntimeGuard(const Simulation& sim, GuardSettings settings) : settings_(settings) {
  if (settings_.interval < 1) throw Error("guard/interval", "the check interval must be at least one step");
  if (!(settings_.overlap_fraction > 0.0)) throw Error("guard/overlap_fraction", "must be positive");
  if (!(settings_.energy_growth > 0.0)) throw Error("guard/energy_growth", "must be positive");
  if (!(settings_.safe_fraction > 0.0)) throw Error("guard/safe_fraction", "must be positive");
  rebase(sim);
}

void RuntimeGuard::rebase(const Simulation& sim) {
  take_last_good(sim);
  has_energy_reference_ = !settings_.energy_may_grow;
  if (has_energy_reference_) lowest_energy_ = mechanical_energy(sim), lowest_energy_step_ = sim.state().step;
}

bool RuntimeGuard::puts_energy_in(const Simulation& sim) {
  const SystemState& s = sim.state();
  if (sim.settings().gravity != Vec3::Zero() || s.box.tilt_xy_rate != 0.0) return true;
  return std::any_of(s.walls.begin(), s.walls.end(), [](const Wall& w) { return w.velocity != Vec3::Zero(); });
}

std::optional<GuardViolation> RuntimeGuard::check(const Simulation& sim) {
  std::optional<GuardViolation> v = find_non_finite(sim);
  if (!v) v = find_deep_overlap(sim, settings_);
  // The energy is computed only where it is checked: it is an observe(), a force pass on copies,
  // about half of a check's cost, and a run that may gain energy has no use for it.
  const bool check_energy = !settings_.energy_may_grow;
  double energy = 0.0;
  if (!v && check_energy) {
    energy = mechanical_energy(sim);
    if (has_energy_reference_ && energy > lowest_energy_ * (1.0 + settings_.energy_growth)) {
      // The body carrying the most kinetic energy is named: a blow-up or a bad rotation shows there first.
      const SystemState& s = sim.state();
      double most = -1.0;
      std::size_t who = 0;
      for (std::size_t b = 0; b < s.bodies.size(); ++b) {
        const Shape& shape = s.shapes[s.bodies.shape[b]];
        const Vec3 pi = s.bodies.orientation[b].conjugate() * s.bodies.angular_momentum[b];
        const double e = 0.5 * shape.mass() * s.bodies.velocity[b].squaredNorm() +
                         0.5 * pi.cwiseProduct(pi).cwiseQuotient(shape.inertia()).sum();
        if (e > most) most = e, who = b;
      }
      GuardViolation g;
      g.kind = GuardCheck::energy_growth;
      g.body_id = s.bodies.size() ? s.bodies.id[who] : -1;
      g.seen = fmt::format("kinetic + elastic energy {:.6g} grew by {:.3g} of its lowest checked value {:.6g} (step {}) "
                           "with no energy put in (limit {:.3g}); this body carries the most kinetic energy, {:.4g}",
                           energy, energy / lowest_energy_ - 1.0, lowest_energy_, lowest_energy_step_,
                           settings_.energy_growth, most);
      v = g;
    }
  }
  if (v) {
    const SafeStep safe = safe_step(sim, settings_);
    v->step = sim.state().step;
    v->dt = sim.settings().dt;
    v->safe_dt = safe.dt;
    v->safe_dt_basis = safe.basis;
    v->last_good_step = last_good_.step;
    static constexpr const char* names[] = {"non-finite value", "overlap too deep", "energy growth"};
    v->message = fmt::format("guard: {} at step {}, body {}: {}; dt {:.4g}, safe dt {:.4g} ({}); last good state: step {}",
                             names[static_cast<int>(v->kind)], v->step, v->body_id, v->seen, v->dt, v->safe_dt,
                             v->safe_dt_basis, v->last_good_step);
    return v;
  }
  // (While energy may grow there is no reference: the first check after the caller says it may
  // not takes one, so energy put in before that is not counted as growth.)
  if (check_energy && (!has_energy_reference_ || energy < lowest_energy_)) {
    lowest_energy_ = energy;
    lowest_energy_step_ = sim.state().step;
  }
  has_energy_reference_ = check_energy;
  take_last_good(sim);
  return std::nullopt;
}

void RuntimeGuard::take_last_good(const Simulation& sim) {
  sim.snapshot_into(last_good_, false);
  last_good_canonical_ = false;
}

const SystemState& RuntimeGuard::last_good() const {
  if (!last_good_canonical_) sort_springs(last_good_.contact_history), last_good_canonical_ = true;
  return last_good_;
}

}  // namespace superdem
