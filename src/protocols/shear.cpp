#include "protocols/shear.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <tuple>

#include "io/error.hpp"
#include "io/json_reader.hpp"
#include "protocols/driver.hpp"

namespace superdem {

namespace {

const char* names[] = {"fill", "shear", "average", "done"};
constexpr int per_bin = 15;  // count, sum m, sum m v (3), sum m v v (9), sum volume

/// Mean of the block means and its standard error.
MeanError block_mean(const std::vector<double>& values) {
  MeanError r;
  const std::size_t n = values.size();
  if (n == 0) return r;
  r.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (n < 2) return r;
  double var = 0.0;
  for (double v : values) var += (v - r.mean) * (v - r.mean);
  r.error = std::sqrt(var / (n - 1) / n);
  return r;
}

/// Block means of series[first, last) in `blocks` equal runs of samples.
std::vector<double> blocks_of(const std::vector<double>& series, std::size_t first, std::size_t last, std::size_t blocks) {
  std::vector<double> out;
  const std::size_t n = last - first;
  if (blocks == 0 || n < blocks) return out;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t lo = first + b * n / blocks, hi = first + (b + 1) * n / blocks;
    out.push_back(std::accumulate(series.begin() + lo, series.begin() + hi, 0.0) / (hi - lo));
  }
  return out;
}

nlohmann::json me_json(const MeanError& m) { return {{"mean", m.mean}, {"error", m.error}}; }

/// Per block |mean tau| / mean P (ShearProtocol's mu~; shear.hpp).
std::vector<double> friction_blocks(const std::vector<double>& tau, const std::vector<double>& p, std::size_t first,
                                    std::size_t last, std::size_t blocks) {
  const std::vector<double> t = blocks_of(tau, first, last, blocks), q = blocks_of(p, first, last, blocks);
  std::vector<double> out(t.size());
  for (std::size_t b = 0; b < t.size(); ++b) out[b] = std::abs(t[b]) / q[b];
  return out;
}

/// Least-squares line y = c + s x; returns the slope (NaN with fewer than 2 points).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return NAN;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxy / sxx;
}

}  // namespace

MeanError wall_friction(const std::vector<double>& tau, const std::vector<double>& p, std::size_t first,
                        std::size_t last, std::size_t blocks) {
  return block_mean(friction_blocks(tau, p, first, last, blocks));
}

std::string ShearProtocol::phase_name() const { return names[static_cast<int>(phase_)]; }

double ShearProtocol::progress() const {
  switch (phase_) {
    case ShearPhase::fill: return 0.1;
    case ShearPhase::shear: return 0.2 + 0.3 * std::min(1.0, strain_ / std::max(settings_.max_transient_strain, 1e-9));
    case ShearPhase::average:
      return 0.5 + 0.5 * std::min(1.0, (strain_ - average_started_strain_) / settings_.average_strain);
    case ShearPhase::done: return 1.0;
  }
  return 0.0;
}

double ShearProtocol::servo_gamma(const Engine& sim, double gamma_factor, double gamma_area) {
  double m = INFINITY;
  for (const Shape& s : sim.shapes()) m = std::min(m, s.mass());
  const double tau = std::sqrt(m / sim.settings().contact.kn);
  const double area = sim.box().length.y() * sim.box().length.z();
  return gamma_factor * m / tau * (gamma_area > 0.0 ? area / gamma_area : 1.0);
}

double ShearProtocol::gap(const Engine& sim) const {
  const auto& w = sim.walls();
  return w[1].point.x() - w[0].point.x();
}

void ShearProtocol::check(const Engine& sim) const {
  const Box& box = sim.box();
  const std::vector<Wall>& walls = sim.walls();
  if (walls.size() != 2 || box.periodic[0] || !box.periodic[1] || !box.periodic[2] ||
      walls[0].normal != Vec3::UnitX() || walls[1].normal != -Vec3::UnitX())
    throw Error("/box/x", "the shear protocol needs walls in x and periodic y and z: \"box\": {\"x\": \"walls\", ...}");
  if (box.tilt_xy != 0.0 || box.tilt_xy_rate != 0.0)
    throw Error("/box", "the shear protocol shears with its walls, not with a tilted box");
}

void ShearProtocol::map_slots(const Engine& sim) {
  // Owned slots change only at list rebuilds (migration, in the distributed engine).
  if (sim.list_builds() == slots_built_at_) return;
  const Bodies& b = sim.local_bodies();
  auto map = [&](const std::vector<std::int64_t>& ids, std::vector<int>& slots) {
    slots.clear();
    for (std::size_t k = 0; k < sim.owned_count(); ++k)
      if (std::binary_search(ids.begin(), ids.end(), b.id[k])) slots.push_back(static_cast<int>(k));
  };
  map(frozen_lower_, slots_lower_);
  map(frozen_upper_, slots_upper_);
  const std::vector<double> found =
      sim.sum_over_ranks({static_cast<double>(slots_lower_.size()), static_cast<double>(slots_upper_.size())});
  if (found[0] != static_cast<double>(frozen_lower_.size()) || found[1] != static_cast<double>(frozen_upper_.size()))
    throw Error("protocol", fmt::format("{} + {} frozen wall bodies are in the state, {} + {} expected", found[0], found[1],
                                        frozen_lower_.size(), frozen_upper_.size()));
  slots_built_at_ = sim.list_builds();
}

/// The share of the wall's area that the frozen bodies `ids` cover, each counted as the disc of
/// its equal-volume sphere (density 1: volume = mass). A measure of how rough a frozen layer is,
/// not an exact projected area: the 187-sphere cell's layers cover 0.44-0.78 by it, the s = 6
/// cell's 0.45-0.87.
static double layer_coverage(const SystemState& s, const std::vector<std::int64_t>& ids) {
  double covered = 0.0;
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    if (std::binary_search(ids.begin(), ids.end(), s.bodies.id[k])) {
      const double r = std::cbrt(3.0 * s.shapes[s.bodies.shape[k]].mass() / (4.0 * M_PI));
      covered += M_PI * r * r;
    }
  return covered / (s.box.length.y() * s.box.length.z());
}

void ShearProtocol::freeze(Engine& sim) {
  const SystemState s = sim.snapshot();  // global, bodies in id order: the same choice on every rank
  frozen_lower_.clear();
  frozen_upper_.clear();
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const double x = s.bodies.position[k].x();
    if (x - s.walls[0].point.x() < settings_.wall_layer) frozen_lower_.push_back(s.bodies.id[k]);
    else if (s.walls[1].point.x() - x < settings_.wall_layer) frozen_upper_.push_back(s.bodies.id[k]);
  }
  if (frozen_lower_.empty() || frozen_upper_.empty())
    throw Error("/protocol/wall_layer", fmt::format("no body within wall_layer = {} of a wall at the end of the fill",
                                                    settings_.wall_layer));
  if (frozen_lower_.size() + frozen_upper_.size() >= s.bodies.size())
    throw Error("/protocol/wall_layer", "every body would be frozen to a wall: the cell is too thin for wall_layer");
  coverage_lower_ = layer_coverage(s, frozen_lower_);
  coverage_upper_ = layer_coverage(s, frozen_upper_);
  double circumradius = 0.0;  // the largest body's, for the message
  for (const Shape& shape : s.shapes) circumradius = std::max(circumradius, shape.bounding_radius);
  for (const auto& [which, coverage, count] : {std::tuple{"lower", coverage_lower_, frozen_lower_.size()},
                                               std::tuple{"upper", coverage_upper_, frozen_upper_.size()}})
    if (coverage < settings_.min_wall_coverage)
      throw Error("/protocol/wall_layer",
                  fmt::format("the {} rough wall would be {} frozen bodies covering {:.2f} of the wall (equal-volume "
                              "discs over its area), under min_wall_coverage = {}: a layer that sparse is a smooth wall "
                              "with a few posts, which a sliding plug of grains jams against. The layer takes the bodies "
                              "whose centre is within wall_layer = {} a of the flat wall at the end of the fill, and a body "
                              "touching it can have its centre as far away as its circumradius ({:.2f} a for the largest "
                              "body here, on a corner): raise wall_layer to take every body that touches the wall",
                              which, count, coverage, settings_.min_wall_coverage, settings_.wall_layer, circumradius));
  slots_built_at_ = -1;
  map_slots(sim);
  // The layers start at rest with their walls.
  Bodies& b = sim.mutable_local_bodies();
  for (int k : slots_lower_) b.velocity[k].setZero(), b.angular_momentum[k].setZero();
  for (int k : slots_upper_) b.velocity[k].setZero(), b.angular_momentum[k].setZero();
}

void ShearProtocol::step_once(Engine& sim) {
  const double dt = sim.settings().dt;
  const double area = sim.box().length.y() * sim.box().length.z();
  const double target = settings_.pressure * sim.settings().contact.kn;
  const bool shearing = phase_ == ShearPhase::shear || phase_ == ShearPhase::average;
  // The wall's speed in y rises linearly from 0 to v_upp over ramp_time after the fill.
  const double ramp = settings_.ramp_time > 0.0 ? std::min(1.0, (sim.time() - shear_started_time_) / settings_.ramp_time) : 1.0;
  const double v_y = shearing ? settings_.v_upp * ramp : 0.0;
  const Vec3 v_wall((pressure_now_ - target) * area / (shearing ? gamma_ : fill_gamma_), v_y, 0.0);
  std::vector<Wall>& walls = sim.mutable_walls();
  walls[1].velocity = v_wall;
  walls[1].point += v_wall * dt;  // the wall's drift of this step, before the force evaluation
  Bodies& b = sim.mutable_local_bodies();
  const auto& shapes = sim.shapes();
  // Pre-compensate the first half kick (v += dt/2 F/M, L += dt/2 T) so the drift is rigid.
  auto prepare = [&](const std::vector<int>& slots, const Vec3& v) {
    for (int k : slots) {
      b.velocity[k] = v - (0.5 * dt) * b.force[k] / shapes[b.shape[k]].mass();
      b.angular_momentum[k] = -((0.5 * dt) * b.torque[k]);
    }
  };
  prepare(slots_lower_, Vec3::Zero());
  prepare(slots_upper_, v_wall);
  sim.step(true);
  map_slots(sim);  // a rebuild in the step may have moved (migrated) the frozen bodies
  Vec3 layer_up = Vec3::Zero(), layer_lo = Vec3::Zero();
  for (int k : slots_lower_) {
    layer_lo += b.force[k];
    b.velocity[k].setZero();
    b.angular_momentum[k].setZero();
  }
  for (int k : slots_upper_) {
    layer_up += b.force[k];
    b.velocity[k] = v_wall;
    b.angular_momentum[k].setZero();
  }
  const std::vector<double> layers =
      sim.sum_over_ranks({layer_lo.x(), layer_lo.y(), layer_lo.z(), layer_up.x(), layer_up.y(), layer_up.z()});
  const Vec3 f_lo = sim.last_totals().wall_force[0] + Vec3(layers[0], layers[1], layers[2]);
  const Vec3 f_up = sim.last_totals().wall_force[1] + Vec3(layers[3], layers[4], layers[5]);
  pressure_now_ = f_up.x() / area;
  sum_p_up_ += f_up.x() / area;
  sum_t_up_ += f_up.y() / area;
  sum_p_lo_ += -f_lo.x() / area;
  sum_t_lo_ += -f_lo.y() / area;
  ++interval_steps_;
  if (shearing) strain_ += v_y * dt / gap(sim);
}

void ShearProtocol::sample_profile(const Engine& sim) {
  const SystemState s = sim.snapshot();  // global, bodies in id order; contacts() slots index it
  const double area = s.box.length.y() * s.box.length.z();
  // The block of this sample, by strain into the averaging window.
  const double into = (strain_ - average_started_strain_) / settings_.average_strain;
  const int block = std::clamp(static_cast<int>(std::floor(into * settings_.blocks)), 0, static_cast<int>(settings_.blocks) - 1);
  std::vector<char> frozen(s.bodies.size(), 0);
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    frozen[k] = std::binary_search(frozen_lower_.begin(), frozen_lower_.end(), s.bodies.id[k]) ||
                std::binary_search(frozen_upper_.begin(), frozen_upper_.end(), s.bodies.id[k]);
  std::vector<double>& p = profile_[block];
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    if (frozen[k]) continue;
    const int bin = static_cast<int>(std::floor((s.bodies.position[k].x() - bin_origin_) / settings_.bin_width));
    if (bin < 0 || bin >= bins_) continue;
    const double m = s.shapes[s.bodies.shape[k]].mass();
    const Vec3& v = s.bodies.velocity[k];
    double* q = &p[static_cast<std::size_t>(bin) * per_bin];
    q[0] += 1.0;
    q[1] += m;
    for (int a = 0; a < 3; ++a) q[2 + a] += m * v(a);
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) q[5 + 3 * a + c] += m * v(a) * v(c);
    q[14] += m;  // density 1: the ideal volume is the mass
  }
  // Bulk contact stress: mobile pairs whose branch midpoint lies in the slab's bins.
  const double lo = bin_origin_ + settings_.wall_layer + settings_.bulk_margin;
  const double hi = bin_origin_ + (s_gap_.empty() ? gap(sim) : s_gap_[transient_samples_]) - settings_.wall_layer -
                    settings_.bulk_margin;
  const int bin_lo = static_cast<int>(std::ceil((lo - bin_origin_) / settings_.bin_width));
  const int bin_hi = static_cast<int>(std::floor((hi - bin_origin_) / settings_.bin_width));  // exclusive
  if (bin_hi <= bin_lo) return;
  const double x0 = bin_origin_ + bin_lo * settings_.bin_width, x1 = bin_origin_ + bin_hi * settings_.bin_width;
  Mat3 virial = Mat3::Zero();
  for (const ContactRecord& c : sim.contacts()) {
    if (c.body_j < 0 || frozen[c.body_i] || frozen[c.body_j]) continue;
    const double mid = s.bodies.position[c.body_i].x() - 0.5 * c.branch.x();
    if (mid < x0 || mid >= x1) continue;
    virial += c.branch * c.force.transpose();
  }
  std::vector<double>& u = bulk_[block];
  const double volume = (x1 - x0) * area;
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c) u[3 * a + c] += virial(a, c) / volume;
  u[9] += 1.0;
}

bool ShearProtocol::steady() {
  const double strain_now = strain_;
  if (strain_now < settings_.min_transient_strain || strain_now < 2.0 * settings_.window_strain) return false;
  // The last two complete windows, by strain.
  const double w = settings_.window_strain;
  const double end = std::floor(strain_now / w) * w;
  auto index_of = [&](double strain) {
    return static_cast<std::size_t>(std::lower_bound(s_strain_.begin(), s_strain_.end(), strain) - s_strain_.begin());
  };
  const std::size_t a0 = index_of(end - 2 * w), a1 = index_of(end - w), a2 = index_of(end);
  if (a1 - a0 < 8 || a2 - a1 < 8) return false;
  auto compare = [](const std::vector<double>& first_blocks, const std::vector<double>& second_blocks) {
    const MeanError m1 = block_mean(first_blocks), m2 = block_mean(second_blocks);
    const double tol = 2.0 * std::hypot(m1.error, m2.error);
    return std::make_tuple(std::abs(m1.mean - m2.mean) <= tol, m1, m2, tol);
  };
  const auto [mu_ok, mu1, mu2, mu_tol] =
      compare(friction_blocks(s_t_up_, s_p_up_, a0, a1, 4), friction_blocks(s_t_up_, s_p_up_, a1, a2, 4));
  const auto [gap_ok, g1, g2, g_tol] = compare(blocks_of(s_gap_, a0, a1, 4), blocks_of(s_gap_, a1, a2, 4));
  steady_audit_ = {{"strain", strain_now},
                   {"windows", {end - 2 * w, end - w, end}},
                   {"mu", {{"previous", me_json(mu1)}, {"last", me_json(mu2)}, {"tolerance", mu_tol}, {"agree", mu_ok}}},
                   {"gap", {{"previous", me_json(g1)}, {"last", me_json(g2)}, {"tolerance", g_tol}, {"agree", gap_ok}}},
                   {"rule", "the last two windows of window_strain agree in mean mu~ (upper wall) and mean gap within "
                            "twice their combined block error (4 blocks each)"}};
  return mu_ok && gap_ok;
}

bool ShearProtocol::advance(Engine& sim) {
  if (phase_ == ShearPhase::done) return true;
  if (!checked_) {
    check(sim);
    gamma_ = servo_gamma(sim, settings_.gamma_factor, settings_.gamma_area);
    fill_gamma_ = settings_.fill_gamma_factor > 0.0 ? servo_gamma(sim, settings_.fill_gamma_factor, 0.0) : gamma_;
    checked_ = true;
  }
  if (phase_ != ShearPhase::fill) map_slots(sim);
  sim.mutable_settings().drag_time = 0.0;
  for (std::int64_t k = 0; k < settings_.measure_every; ++k) step_once(sim);
  const double time = sim.time();
  if (time > settings_.max_time)
    throw Error("/protocol/max_time", fmt::format("the shear protocol did not finish by t = {} (phase {})", time, phase_name()));
  const double n = static_cast<double>(interval_steps_);
  const double p_up = sum_p_up_ / n, t_up = sum_t_up_ / n, p_lo = sum_p_lo_ / n, t_lo = sum_t_lo_ / n;
  sum_p_up_ = sum_t_up_ = sum_p_lo_ = sum_t_lo_ = 0.0;
  interval_steps_ = 0;
  const double target = settings_.pressure * sim.settings().contact.kn;
  switch (phase_) {
    case ShearPhase::fill: {
      if (std::abs(p_up / target - 1.0) <= settings_.fill_tolerance) {
        if (fill_in_tolerance_since_ < 0.0) fill_in_tolerance_since_ = time;
      } else {
        fill_in_tolerance_since_ = -1.0;
      }
      if (fill_in_tolerance_since_ >= 0.0 && time - fill_in_tolerance_since_ >= settings_.fill_hold_time) {
        freeze(sim);
        phase_ = ShearPhase::shear;
        shear_started_time_ = time;
        strain_ = 0.0;
      }
      break;
    }
    case ShearPhase::shear:
    case ShearPhase::average: {
      s_strain_.push_back(strain_);
      s_time_.push_back(time);
      s_gap_.push_back(gap(sim));
      s_p_up_.push_back(p_up);
      s_t_up_.push_back(t_up);
      s_p_lo_.push_back(p_lo);
      s_t_lo_.push_back(t_lo);
      if (phase_ == ShearPhase::shear) {
        const bool is_steady = steady();
        const bool ramped = time - shear_started_time_ >= settings_.ramp_time;
        if (ramped && (is_steady || strain_ >= settings_.max_transient_strain)) {
          steady_detected_ = is_steady;
          phase_ = ShearPhase::average;
          average_started_strain_ = strain_;
          average_started_time_ = time;
          transient_samples_ = static_cast<std::int64_t>(s_strain_.size());
          bin_origin_ = sim.walls()[0].point.x();
          bins_ = static_cast<std::int64_t>(std::ceil(gap(sim) / settings_.bin_width));
          profile_.assign(settings_.blocks, std::vector<double>(bins_ * per_bin, 0.0));
          bulk_.assign(settings_.blocks, std::vector<double>(10, 0.0));
          samples_in_average_ = 0;
        }
      } else {
        ++samples_in_average_;
        if (samples_in_average_ % settings_.profile_every == 0) sample_profile(sim);
        if (strain_ - average_started_strain_ >= settings_.average_strain) phase_ = ShearPhase::done;
      }
      break;
    }
    case ShearPhase::done:
      break;
  }
  return phase_ == ShearPhase::done;
}

nlohmann::json ShearProtocol::result(const Engine& sim) const {
  nlohmann::json j;
  const double kn = sim.settings().contact.kn;
  const double target = settings_.pressure * kn;
  const double area = sim.box().length.y() * sim.box().length.z();
  j["settings"] = shear_settings_json(settings_);
  j["servo"] = {{"gamma", gamma_},
                {"fill_gamma", fill_gamma_},
                {"rule", "dx/dt = (P - Pxx) A / Gamma, Gamma = gamma_factor m / sqrt(m / kn) A / gamma_area (gamma_area "
                         "0: no A / gamma_area), m the lightest shape's mass"}};
  j["rough_walls"] = {{"frozen_lower", frozen_lower_.size()},
                      {"frozen_upper", frozen_upper_.size()},
                      {"coverage_lower", coverage_lower_},
                      {"coverage_upper", coverage_upper_},
                      {"coverage_rule", "the frozen bodies' equal-volume discs over the wall area"},
                      {"rule", "bodies whose centre lies within wall_layer of a flat wall at the end of the fill, moved "
                               "rigidly with it"}};
  j["steady_state"] = {{"detected", steady_detected_},
                       {"strain_at_start_of_average", average_started_strain_},
                       {"time_shear_began", shear_started_time_},
                       {"time_average_began", average_started_time_},
                       {"audit", steady_audit_}};
  j["samples"] = {{"strain", s_strain_}, {"gap", s_gap_},       {"p_upper", s_p_up_}, {"tau_upper", s_t_up_},
                  {"p_lower", s_p_lo_},  {"tau_lower", s_t_lo_}, {"time", s_time_}};
  if (phase_ != ShearPhase::done) return j;
  const std::size_t first = static_cast<std::size_t>(transient_samples_), last = s_strain_.size();
  const std::size_t nb = static_cast<std::size_t>(settings_.blocks);
  const MeanError gap_me = block_mean(blocks_of(s_gap_, first, last, nb));
  nlohmann::json wall;
  wall["p_upper"] = me_json(block_mean(blocks_of(s_p_up_, first, last, nb)));
  wall["tau_upper"] = me_json(block_mean(blocks_of(s_t_up_, first, last, nb)));
  wall["p_lower"] = me_json(block_mean(blocks_of(s_p_lo_, first, last, nb)));
  wall["tau_lower"] = me_json(block_mean(blocks_of(s_t_lo_, first, last, nb)));
  wall["mu_upper"] = me_json(wall_friction(s_t_up_, s_p_up_, first, last, nb));
  wall["mu_lower"] = me_json(wall_friction(s_t_lo_, s_p_lo_, first, last, nb));
  wall["p_upper_kn_units"] = wall["p_upper"]["mean"].get<double>() / kn;
  wall["rule"] = "force of the grains on the frozen layer plus its flat wall, per area; tau is the y component "
                 "(upper: as exerted on the wall, lower: minus it, so both have the sign of sigma_xy); mu per block "
                 "= |mean tau| / mean P, then averaged over the blocks";
  j["wall_stress"] = wall;
  j["gap"] = me_json(gap_me);
  // Profiles and the bulk slab.
  std::vector<double> all(bins_ * per_bin, 0.0);
  for (const auto& p : profile_)
    for (std::size_t k = 0; k < all.size(); ++k) all[k] += p[k];
  double profile_samples = 0.0;
  for (const auto& u : bulk_) profile_samples += u[9];
  const double lo = bin_origin_ + settings_.wall_layer + settings_.bulk_margin;
  const double hi = bin_origin_ + s_gap_[first] - settings_.wall_layer - settings_.bulk_margin;
  const int bin_lo = static_cast<int>(std::ceil((lo - bin_origin_) / settings_.bin_width));
  const int bin_hi = static_cast<int>(std::floor((hi - bin_origin_) / settings_.bin_width));
  auto bin_centre = [&](int k) { return (k + 0.5) * settings_.bin_width; };
  nlohmann::json prof = nlohmann::json::array();
  for (int k = 0; k < bins_; ++k) {
    const double* q = &all[static_cast<std::size_t>(k) * per_bin];
    const double phi = profile_samples > 0 ? q[14] / (profile_samples * settings_.bin_width * area) : 0.0;
    prof.push_back({{"x", bin_centre(k)},
                    {"count", profile_samples > 0 ? q[0] / profile_samples : 0.0},
                    {"v_y", q[1] > 0 ? q[3] / q[1] : 0.0},
                    {"packing_fraction", phi}});
  }
  j["profile"] = {{"bins", prof},
                  {"bin_width", settings_.bin_width},
                  {"x_from", "the lower flat wall"},
                  {"bulk_bins", {bin_lo, bin_hi}},
                  {"rule", "mobile bodies by centre; v_y mass-weighted; packing fraction = ideal volume of the bodies "
                           "whose centre is in the bin / bin volume"}};
  // Per block: shear rate, bulk stress, mu.
  std::vector<double> rate_b, sxx_b, sxy_b, syx_b, mu_bulk_b, kin_xx_b, kin_xy_b, phi_b;
  for (std::size_t b = 0; b < nb; ++b) {
    const auto& p = profile_[b];
    const auto& u = bulk_[b];
    if (u[9] <= 0.0) continue;
    std::vector<double> xs, vs;
    Mat3 kinetic = Mat3::Zero();
    double volume_in = 0.0;
    for (int k = bin_lo; k < bin_hi && k < bins_; ++k) {
      const double* q = &p[static_cast<std::size_t>(k) * per_bin];
      if (q[1] <= 0.0) continue;
      xs.push_back(bin_centre(k));
      vs.push_back(q[3] / q[1]);
      Vec3 mv(q[2], q[3], q[4]);
      Mat3 mvv;
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) mvv(a, c) = q[5 + 3 * a + c];
      kinetic += mvv - mv * mv.transpose() / q[1];
      volume_in += q[14];
    }
    const double slab_volume = (bin_hi - bin_lo) * settings_.bin_width * area;
    kinetic /= (u[9] * slab_volume);
    Mat3 contact;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) contact(a, c) = u[3 * a + c] / u[9];
    const Mat3 sigma = contact + kinetic;
    rate_b.push_back(slope(xs, vs));
    sxx_b.push_back(sigma(0, 0));
    sxy_b.push_back(sigma(0, 1));
    syx_b.push_back(sigma(1, 0));
    mu_bulk_b.push_back(std::abs(sigma(0, 1)) / sigma(0, 0));
    kin_xx_b.push_back(kinetic(0, 0));
    kin_xy_b.push_back(kinetic(0, 1));
    phi_b.push_back(volume_in / (u[9] * slab_volume));
  }
  const MeanError rate = block_mean(rate_b);
  const double scale = 2.0 * std::sqrt(1.0 / target);  // I = 2 gammadot a sqrt(rho / Pxx)
  std::vector<double> i_b;
  for (double r : rate_b) i_b.push_back(scale * std::abs(r));
  const double nominal = settings_.v_upp / gap_me.mean;
  j["bulk"] = {{"sigma_xx", me_json(block_mean(sxx_b))},
               {"sigma_xy", me_json(block_mean(sxy_b))},
               {"sigma_yx", me_json(block_mean(syx_b))},
               {"mu", me_json(block_mean(mu_bulk_b))},
               {"kinetic_xx", me_json(block_mean(kin_xx_b))},
               {"kinetic_xy", me_json(block_mean(kin_xy_b))},
               {"packing_fraction", me_json(block_mean(phi_b))},
               {"slab", {bin_lo * settings_.bin_width, bin_hi * settings_.bin_width}},
               {"blocks_used", rate_b.size()},
               {"rule", "contacts between mobile bodies with the branch midpoint in the slab, branch (x) force / V, "
                        "plus the kinetic part about each bin's mean velocity; sigma_xy = sum R_x F_y / V"}};
  j["shear_rate"] = {{"bulk", me_json(rate)},
                     {"nominal", nominal},
                     {"rule", "bulk: least-squares slope of the bins' v_y over the bulk slab; nominal: v_upp / gap"}};
  j["inertial_number"] = {{"bulk", me_json(block_mean(i_b))}, {"nominal", scale * nominal}};
  j["mu"] = j["wall_stress"]["mu_upper"];
  // Wall slip: a mass-weighted line through the mobile bins within 4 a beyond each frozen layer,
  // extrapolated to the layer's edge (wall_layer from the flat wall), against the wall velocity.
  auto near_wall_line = [&](double from, double to, double at) {
    double sw = 0.0, sx = 0.0, sv = 0.0;
    std::vector<double> xs, vs, ws;
    for (int k = 0; k < bins_; ++k) {
      const double c = bin_centre(k);
      const double* q = &all[static_cast<std::size_t>(k) * per_bin];
      if (c < from || c >= to || q[1] <= 0.0) continue;
      xs.push_back(c), vs.push_back(q[3] / q[1]), ws.push_back(q[1]);
      sw += q[1], sx += q[1] * c, sv += q[3];
    }
    if (xs.size() < 2) return static_cast<double>(NAN);
    const double mx = sx / sw, mv = sv / sw;
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t k = 0; k < xs.size(); ++k) sxy += ws[k] * (xs[k] - mx) * (vs[k] - mv), sxx += ws[k] * (xs[k] - mx) * (xs[k] - mx);
    return mv + sxy / sxx * (at - mx);
  };
  const double edge_lo = settings_.wall_layer, edge_up = gap_me.mean - settings_.wall_layer;
  const double slip_lo = 0.0 - near_wall_line(edge_lo, edge_lo + 4.0, edge_lo);
  const double slip_up = settings_.v_upp - near_wall_line(edge_up - 4.0, edge_up, edge_up);
  // The first mobile layer next to each frozen layer (bins by centre, 2 a beyond wall_layer).
  auto layer_velocity = [&](double from, double to) {
    double m = 0.0, mv = 0.0;
    for (int k = 0; k < bins_; ++k) {
      const double c = bin_centre(k);
      if (c < from || c >= to) continue;
      const double* q = &all[static_cast<std::size_t>(k) * per_bin];
      m += q[1], mv += q[3];
    }
    return m > 0.0 ? mv / m : NAN;
  };
  const double v_first_lo = layer_velocity(settings_.wall_layer, settings_.wall_layer + 2.0);
  const double v_first_up = layer_velocity(gap_me.mean - settings_.wall_layer - 2.0, gap_me.mean - settings_.wall_layer);
  j["first_layer"] = {{"v_lower", v_first_lo},
                      {"v_upper", v_first_up},
                      {"relative_lower", v_first_lo - 0.0},
                      {"relative_upper", v_first_up - settings_.v_upp},
                      {"bulk_rate_times_2a", 2.0 * std::abs(rate.mean)},
                      {"rule", "mass-weighted v_y of the mobile bodies whose centre is within 2 a beyond each frozen "
                               "layer, against the wall's velocity (0 and v_upp)"}};
  j["wall_slip"] = {{"lower", slip_lo},
                    {"upper", slip_up},
                    {"over_v_upp", {slip_lo / settings_.v_upp, slip_up / settings_.v_upp}},
                    {"rule", "wall velocity minus a mass-weighted line through the mobile bins within 4 a beyond the frozen "
                             "layer, extrapolated to its edge (wall_layer from the flat wall)"}};
  return j;
}

nlohmann::json ShearProtocol::state_json() const {
  nlohmann::json j = {{"type", "shear"},
                      {"phase", phase_name()},
                      {"pressure_now", pressure_now_},
                      {"fill_in_tolerance_since", fill_in_tolerance_since_},
                      {"strain", strain_},
                      {"average_started_strain", average_started_strain_},
                      {"shear_started_time", shear_started_time_},
                      {"average_started_time", average_started_time_},
                      {"frozen_lower", frozen_lower_},
                      {"frozen_upper", frozen_upper_},
                      {"coverage", {coverage_lower_, coverage_upper_}},
                      {"sums", {sum_p_up_, sum_t_up_, sum_p_lo_, sum_t_lo_}},
                      {"interval_steps", interval_steps_},
                      {"s_strain", s_strain_},
                      {"s_gap", s_gap_},
                      {"s_p_up", s_p_up_},
                      {"s_t_up", s_t_up_},
                      {"s_p_lo", s_p_lo_},
                      {"s_t_lo", s_t_lo_},
                      {"s_time", s_time_},
                      {"samples_in_average", samples_in_average_},
                      {"transient_samples", transient_samples_},
                      {"steady_detected", steady_detected_},
                      {"steady_audit", steady_audit_},
                      {"bin_origin", bin_origin_},
                      {"bins", bins_},
                      {"profile", profile_},
                      {"bulk", bulk_}};
  return j;
}

void ShearProtocol::restore(const nlohmann::json& state) {
  try {
    const std::string phase = state.at("phase").get<std::string>();
    const auto it = std::find(std::begin(names), std::end(names), phase);
    if (it == std::end(names)) throw Error("protocol", "unknown phase \"" + phase + "\"");
    phase_ = static_cast<ShearPhase>(it - std::begin(names));
    pressure_now_ = state.at("pressure_now").get<double>();
    fill_in_tolerance_since_ = state.at("fill_in_tolerance_since").get<double>();
    strain_ = state.at("strain").get<double>();
    average_started_strain_ = state.at("average_started_strain").get<double>();
    shear_started_time_ = state.at("shear_started_time").get<double>();
    average_started_time_ = state.at("average_started_time").get<double>();
    frozen_lower_ = state.at("frozen_lower").get<std::vector<std::int64_t>>();
    frozen_upper_ = state.at("frozen_upper").get<std::vector<std::int64_t>>();
    const std::vector<double> coverage = state.at("coverage").get<std::vector<double>>();
    if (coverage.size() != 2) throw Error("protocol", "the checkpoint's shear state has no pair of wall coverages");
    coverage_lower_ = coverage[0], coverage_upper_ = coverage[1];
    const auto sums = state.at("sums").get<std::vector<double>>();
    if (sums.size() != 4) throw Error("protocol", "the checkpoint's shear sums are damaged");
    sum_p_up_ = sums[0], sum_t_up_ = sums[1], sum_p_lo_ = sums[2], sum_t_lo_ = sums[3];
    interval_steps_ = state.at("interval_steps").get<std::int64_t>();
    s_strain_ = state.at("s_strain").get<std::vector<double>>();
    s_gap_ = state.at("s_gap").get<std::vector<double>>();
    s_p_up_ = state.at("s_p_up").get<std::vector<double>>();
    s_t_up_ = state.at("s_t_up").get<std::vector<double>>();
    s_p_lo_ = state.at("s_p_lo").get<std::vector<double>>();
    s_t_lo_ = state.at("s_t_lo").get<std::vector<double>>();
    s_time_ = state.at("s_time").get<std::vector<double>>();
    samples_in_average_ = state.at("samples_in_average").get<std::int64_t>();
    transient_samples_ = state.at("transient_samples").get<std::int64_t>();
    steady_detected_ = state.at("steady_detected").get<bool>();
    steady_audit_ = state.at("steady_audit");
    bin_origin_ = state.at("bin_origin").get<double>();
    bins_ = state.at("bins").get<std::int64_t>();
    profile_ = state.at("profile").get<std::vector<std::vector<double>>>();
    bulk_ = state.at("bulk").get<std::vector<std::vector<double>>>();
    if (!std::is_sorted(frozen_lower_.begin(), frozen_lower_.end()) ||
        !std::is_sorted(frozen_upper_.begin(), frozen_upper_.end()))
      throw Error("protocol", "the checkpoint's frozen wall bodies are not in id order");
    slots_lower_.clear();
    slots_upper_.clear();
    slots_built_at_ = -1;
    checked_ = false;
  } catch (const nlohmann::json::exception& e) {
    throw Error("protocol", std::string("the checkpoint's shear state is damaged: ") + e.what());
  }
}

ShearSettings read_shear_settings(const nlohmann::json& object, const std::string& path) {
  const JsonReader r(object, path);
  ShearSettings s;
  r.choice_or("type", "shear", {"shear"});
  s.pressure = r.number_or("pressure", s.pressure, 1e-12, 1.0);
  s.v_upp = r.number_or("v_upp", s.v_upp, 1e-12, 1e6);
  s.ramp_time = r.number_or("ramp_time", s.ramp_time, 0.0, 1e9);
  s.wall_layer = r.number_or("wall_layer", s.wall_layer, 1e-6, 1e6);
  s.gamma_factor = r.number_or("gamma_factor", s.gamma_factor, 1e-9, 1e9);
  s.gamma_area = r.number_or("gamma_area", s.gamma_area, 0.0, 1e12);
  s.fill_gamma_factor = r.number_or("fill_gamma_factor", s.fill_gamma_factor, 0.0, 1e9);
  s.min_wall_coverage = r.number_or("min_wall_coverage", s.min_wall_coverage, 0.0, 10.0);
  s.fill_tolerance = r.number_or("fill_tolerance", s.fill_tolerance, 1e-6, 1.0);
  s.fill_hold_time = r.number_or("fill_hold_time", s.fill_hold_time, 0.0, 1e9);
  s.window_strain = r.number_or("window_strain", s.window_strain, 1e-6, 1e6);
  s.min_transient_strain = r.number_or("min_transient_strain", s.min_transient_strain, 0.0, 1e6);
  s.max_transient_strain = r.number_or("max_transient_strain", s.max_transient_strain, 0.0, 1e6);
  s.average_strain = r.number_or("average_strain", s.average_strain, 1e-6, 1e6);
  s.blocks = r.integer_or("blocks", s.blocks, 2, 1000);
  s.measure_every = r.integer_or("measure_every", s.measure_every, 1, 1'000'000);
  s.profile_every = r.integer_or("profile_every", s.profile_every, 1, 1'000'000);
  s.bin_width = r.number_or("bin_width", s.bin_width, 1e-3, 1e6);
  s.bulk_margin = r.number_or("bulk_margin", s.bulk_margin, 0.0, 1e6);
  s.max_time = r.number_or("max_time", s.max_time, 0.0, 1e12);
  r.finish();
  if (s.max_transient_strain < s.min_transient_strain)
    throw Error(path + "/max_transient_strain", "must be at least min_transient_strain");
  return s;
}

nlohmann::json shear_settings_json(const ShearSettings& s) {
  return {{"type", "shear"},
          {"pressure", s.pressure},
          {"v_upp", s.v_upp},
          {"ramp_time", s.ramp_time},
          {"wall_layer", s.wall_layer},
          {"gamma_factor", s.gamma_factor},
          {"gamma_area", s.gamma_area},
          {"fill_gamma_factor", s.fill_gamma_factor},
          {"min_wall_coverage", s.min_wall_coverage},
          {"fill_tolerance", s.fill_tolerance},
          {"fill_hold_time", s.fill_hold_time},
          {"window_strain", s.window_strain},
          {"min_transient_strain", s.min_transient_strain},
          {"max_transient_strain", s.max_transient_strain},
          {"average_strain", s.average_strain},
          {"blocks", s.blocks},
          {"measure_every", s.measure_every},
          {"profile_every", s.profile_every},
          {"bin_width", s.bin_width},
          {"bulk_margin", s.bulk_margin},
          {"max_time", s.max_time}};
}

namespace {

class ShearDriver final : public ProtocolDriver<ShearProtocol> {
 public:
  explicit ShearDriver(const nlohmann::json& settings)
      : ProtocolDriver(ShearProtocol(read_shear_settings(settings, "/protocol"))) {}
  nlohmann::json result(const Engine& sim) const override { return protocol_.result(sim); }
};

}  // namespace

std::unique_ptr<RunDriver> make_shear_driver(const nlohmann::json& settings) {
  return std::make_unique<ShearDriver>(settings);
}

}  // namespace superdem
