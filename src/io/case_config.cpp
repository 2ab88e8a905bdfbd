#include "io/case_config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "geometry/superball.hpp"
#include "geometry/union_volume.hpp"
#include "io/body_states.hpp"
#include "io/checkpoint.hpp"
#include "io/json_reader.hpp"
#include "io/shape_file.hpp"
#include "protocols/packing.hpp"
#include "protocols/shear.hpp"

namespace superdem {

namespace {

std::string resolve(const std::string& base_dir, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  return p.lexically_normal().string();
}

Shape read_shape(const JsonReader& r, const std::string& base_dir, nlohmann::json& resolved) {
  const std::string name = r.string("name");
  resolved["name"] = name;
  if (r.has("sphere")) {
    const double radius = r.number("sphere", 1e-6, 1e6);
    resolved["sphere"] = radius;
    r.finish();
    return make_sphere_shape(name, radius);
  }
  const std::string file = resolve(base_dir, r.string("file"));
  resolved["file"] = file;
  ClumpFile clump = read_clump_file(file);
  const double size = r.number_or("size", 1.0, 1e-6, 1e6);
  resolved["size"] = size;
  std::optional<double> s = clump.superball_s;
  if (r.has("s")) s = r.number("s", 2.0, 100.0);
  const std::string default_mass = s ? "ideal" : (clump.mass && clump.inertia ? "file" : "");
  const std::string mass_mode = r.choice_or("mass", default_mass.empty() ? "ideal" : default_mass,
                                            {"ideal", "file", "union", "explicit"});
  resolved["mass"] = mass_mode;
  for (Sphere& sp : clump.spheres) {
    sp.centre *= size;
    sp.radius *= size;
  }
  double mass;
  Vec3 moments;
  if (mass_mode == "union") {
    // The union of the spheres at density 1, overlaps counted once (geometry/union_volume.hpp).
    const UnionMoments u = union_moments(clump.spheres);
    resolved["union_volume"] = u.volume;
    resolved["union_volume_error"] = u.volume_error;
    r.finish();
    return make_shape(name, clump.spheres, u.volume, u.centroid, u.inertia, r.path());
  }
  if (mass_mode == "ideal") {
    if (!s) throw Error(r.child_path("s"), "mass \"ideal\" needs the superball exponent s (in the case or the file header)");
    resolved["s"] = *s;
    mass = superball_volume(*s, size);
    moments = Vec3::Constant(superball_principal_moment(*s, size));
  } else if (mass_mode == "file") {
    if (!clump.mass || !clump.inertia) throw Error(file, "the header states no mass and inertia (mass \"file\")");
    const double scale3 = size * size * size;
    mass = *clump.mass * scale3;
    moments = *clump.inertia * scale3 * size * size;
  } else {
    mass = r.number("body_mass", 1e-12, 1e12);
    const std::vector<double> m = r.numbers("principal_moments", 3, 1e-12, 1e12);
    moments = Vec3(m[0], m[1], m[2]);
    resolved["body_mass"] = mass;
    resolved["principal_moments"] = m;
  }
  r.finish();
  return make_shape(name, clump.spheres, mass, Vec3::Zero(), Mat3(moments.asDiagonal()), r.path());
}

}  // namespace

CaseConfig read_case(const nlohmann::json& json, const std::string& base_dir) {
  const JsonReader r(json, "");
  CaseConfig c;
  nlohmann::json& out = c.resolved;
  c.name = r.string_or("name", "case");
  out["name"] = c.name;

  for (const JsonReader& s : r.objects("shapes")) {
    nlohmann::json shape_out;
    c.shapes.push_back(read_shape(s, base_dir, shape_out));
    out["shapes"].push_back(shape_out);
  }
  auto shape_index = [&](const std::string& name, const std::string& where) {
    for (std::size_t k = 0; k < c.shapes.size(); ++k)
      if (c.shapes[k].name == name) return static_cast<int>(k);
    throw Error(where, "no shape named \"" + name + "\"");
  };
  for (std::size_t a = 0; a < c.shapes.size(); ++a)
    for (std::size_t b = a + 1; b < c.shapes.size(); ++b)
      if (c.shapes[a].name == c.shapes[b].name) throw Error("/shapes/" + std::to_string(b) + "/name", "duplicate shape name");

  if (r.has("start")) {
    const JsonReader start = r.object("start");
    c.start_file = resolve(base_dir, start.string("file"));
    c.groups.push_back({shape_index(start.string("shape"), start.child_path("shape")), 0});
    out["start"] = {{"file", *c.start_file}, {"shape", c.shapes[c.groups[0].shape].name}};
    start.finish();
  } else {
    for (const JsonReader& g : r.objects("bodies")) {
      BodyGroup group{shape_index(g.string("shape"), g.child_path("shape")), g.integer("count", 1, 10'000'000)};
      c.groups.push_back(group);
      out["bodies"].push_back({{"shape", c.shapes[group.shape].name}, {"count", group.count}});
      g.finish();
    }
  }

  c.box_from_start_file = c.start_file && !r.has("box");
  const nlohmann::json no_box = nlohmann::json::object();
  const JsonReader box = c.box_from_start_file ? JsonReader(no_box, "/box") : r.object("box");
  if (box.has("size") == box.has("packing_fraction") && !c.box_from_start_file)
    throw Error("/box", "give exactly one of \"size\" ([Lx, Ly, Lz]) and \"packing_fraction\"");
  if (box.has("size")) {
    const std::vector<double> l = box.numbers("size", 3, 1e-3, 1e9);
    c.box.length = Vec3(l[0], l[1], l[2]);
    out["box"]["size"] = l;
  } else if (box.has("packing_fraction")) {
    c.packing_fraction = box.number("packing_fraction", 1e-6, 0.74);
    out["box"]["packing_fraction"] = *c.packing_fraction;
  }
  c.walls_x = box.choice_or("x", "periodic", {"periodic", "walls"}) == "walls";
  c.box.periodic = {!c.walls_x, true, true};
  out["box"]["x"] = c.walls_x ? "walls" : "periodic";
  box.finish();

  ContactParameters& p = c.settings.contact;
  if (r.has("contact")) {
    const JsonReader k = r.object("contact");
    p.kn = k.number_or("kn", p.kn, 1e-9, 1e15);
    p.kt = k.number_or("kt", 0.5 * p.kn, 0.0, 1e15);
    p.gamma_n = k.number_or("gamma_n", p.gamma_n, 0.0, 1e9);
    p.gamma_t = k.number_or("gamma_t", 0.5 * p.gamma_n, 0.0, 1e9);
    p.mu = k.number_or("mu", p.mu, 0.0, 10.0);
    p.lever_arm = k.choice_or("lever_arm", "contact_point", {"contact_point", "sphere_radius"}) == "contact_point"
                      ? LeverArm::contact_point
                      : LeverArm::sphere_radius;
    k.finish();
  }
  out["contact"] = {{"kn", p.kn}, {"kt", p.kt}, {"gamma_n", p.gamma_n}, {"gamma_t", p.gamma_t}, {"mu", p.mu},
                    {"lever_arm", p.lever_arm == LeverArm::contact_point ? "contact_point" : "sphere_radius"}};

  c.dt_over_contact_time = r.number_or("dt_over_contact_time", 0.02, 1e-6, 0.5);
  const double tc = lightest_pair_contact_time(c);
  c.settings.dt = r.has("dt") ? r.number("dt", 1e-12, 1.0) : c.dt_over_contact_time * tc;
  out["dt"] = c.settings.dt;
  out["contact_time"] = tc;
  c.settings.skin = r.number_or("skin", c.settings.skin, 1e-6, 10.0);
  out["skin"] = c.settings.skin;
  const std::string rotation = r.choice_or("rotation", "no_squish", {"no_squish", "richardson", "explicit_euler"});
  c.settings.rotation = rotation == "no_squish"    ? RotationScheme::no_squish
                        : rotation == "richardson" ? RotationScheme::richardson
                                                   : RotationScheme::explicit_euler;
  out["rotation"] = rotation;
  if (r.has("protocol")) {
    const nlohmann::json& protocol = r.raw("protocol");
    if (!protocol.is_object()) throw Error("/protocol", "must be an object, e.g. {\"type\": \"packing\"}");
    const JsonReader p(protocol, "/protocol");
    if (!p.has("type")) throw Error("/protocol/type", "missing: the protocol's type (\"packing\" or \"shear\")");
    const std::string type = p.choice_or("type", "packing", {"packing", "shear"});
    if (type == "packing") {
      if (c.walls_x) throw Error("/protocol", "the packing protocol compresses a periodic box: /box/x must be \"periodic\"");
      c.protocol = packing_settings_json(read_packing_settings(protocol, "/protocol"));
    } else {
      if (!c.walls_x) throw Error("/box/x", "the shear protocol shears between walls: /box/x must be \"walls\"");
      c.protocol = shear_settings_json(read_shear_settings(protocol, "/protocol"));
    }
    out["protocol"] = c.protocol;
  }
  if (r.has("steps") && r.has("duration")) throw Error("/steps", "give only one of \"steps\" and \"duration\"");
  c.steps_given = r.has("steps") || r.has("duration");
  if (!c.steps_given && c.protocol.is_null())
    throw Error("/steps", "give \"steps\" or \"duration\" (or a \"protocol\", which decides when the run ends)");
  c.steps = r.has("steps")      ? r.integer("steps", 0, 1'000'000'000'000)
            : r.has("duration") ? static_cast<std::int64_t>(std::llround(r.number("duration", 0.0, 1e12) / c.settings.dt))
                                : std::numeric_limits<std::int64_t>::max();
  if (c.steps_given) out["steps"] = c.steps;
  c.seed = static_cast<std::uint64_t>(r.integer_or("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  out["seed"] = c.seed;
  c.log_interval = r.integer_or("log_interval", 1000, 1, 1'000'000'000);
  out["log_interval"] = c.log_interval;
  if (r.has("initial")) {
    const JsonReader i = r.object("initial");
    c.initial_speed = i.number_or("speed", 0.0, 0.0, 1e6);
    c.initial_spin = i.number_or("spin", 0.0, 0.0, 1e6);
    i.finish();
  }
  out["initial"] = {{"speed", c.initial_speed}, {"spin", c.initial_spin}};
  if (r.has("checkpoint")) {
    const JsonReader k = r.object("checkpoint");
    c.checkpoint_every_steps = k.integer_or("every_steps", 0, 0, 1'000'000'000'000);
    c.checkpoint_every_minutes = k.number_or("every_minutes", 30.0, 0.0, 1e6);
    c.checkpoint_keep = static_cast<int>(k.integer_or("keep", 2, 1, 1000));
    k.finish();
  }
  out["checkpoint"] = {{"every_steps", c.checkpoint_every_steps}, {"every_minutes", c.checkpoint_every_minutes},
                       {"keep", c.checkpoint_keep}};
  if (r.has("snapshots")) {
    const JsonReader k = r.object("snapshots");
    c.snapshot_every_steps = k.integer_or("every_steps", 0, 0, 1'000'000'000'000);
    c.snapshot_contacts = k.boolean_or("contacts", false);
    k.finish();
  }
  out["snapshots"] = {{"every_steps", c.snapshot_every_steps}, {"contacts", c.snapshot_contacts}};
  if (r.has("guard")) {
    const JsonReader g = r.object("guard");
    c.guard_enabled = g.boolean_or("enabled", true);
    c.guard.interval = g.integer_or("every_steps", c.guard.interval, 1, 1'000'000'000);
    c.guard.overlap_fraction = g.number_or("overlap_fraction", c.guard.overlap_fraction, 1e-6, 1.0);
    c.guard.energy_growth = g.number_or("energy_growth", c.guard.energy_growth, 1e-9, 1e9);
    g.finish();
  }
  out["guard"] = {{"enabled", c.guard_enabled},
                  {"every_steps", c.guard.interval},
                  {"overlap_fraction", c.guard.overlap_fraction},
                  {"energy_growth", c.guard.energy_growth}};
  r.finish();
  return c;
}

std::string case_digest(const CaseConfig& config) {
  nlohmann::json physics = config.resolved;
  for (const char* key : {"steps", "log_interval", "checkpoint", "snapshots", "guard"}) physics.erase(key);
  return digest_hex(physics.dump());
}

double lightest_pair_contact_time(const CaseConfig& config) {
  double lightest = std::numeric_limits<double>::infinity();
  for (const BodyGroup& g : config.groups) lightest = std::min(lightest, config.shapes[g.shape].mass());
  const double m_eff = config.walls_x ? lightest : 0.5 * lightest;  // a wall contact is the lighter pair
  const ContactParameters& p = config.settings.contact;
  if (p.kn / m_eff <= 0.25 * p.gamma_n * p.gamma_n)
    throw Error("/contact/gamma_n", "the contact is overdamped for the lightest body: no rebound, no contact time");
  return contact_time(p, m_eff);
}

double total_body_volume(const SystemState& state) {
  double v = 0.0;
  for (int s : state.bodies.shape) v += state.shapes[s].mass();
  return v;
}

namespace {

Quat random_orientation(std::mt19937_64& rng) {
  // Uniform on SO(3): a normalised 4D Gaussian (Shoemake's method, in its Gaussian form).
  std::normal_distribution<double> normal(0.0, 1.0);
  Quat q(normal(rng), normal(rng), normal(rng), normal(rng));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace

SystemState initial_state(const CaseConfig& config) {
  SystemState state;
  state.shapes = config.shapes;
  state.rng.seed(config.seed);
  state.box = config.box;
  if (config.start_file) {
    const BodyStatesFile file = read_body_states(*config.start_file);
    const int shape = config.groups.front().shape;
    const Shape& sh = state.shapes[shape];
    if (config.box_from_start_file) {
      if (!file.box) throw Error(*config.start_file, "the header gives no box; give \"box\" in the case");
      state.box.lo = file.box->first;
      state.box.length = file.box->second - file.box->first;
    }
    for (const BodyStateRecord& b : file.bodies) {
      // Space-frame angular momentum from the angular velocity: L = R I R^T w.
      const Vec3 body_w = b.orientation.conjugate() * b.angular_velocity;
      const Vec3 L = b.orientation * body_w.cwiseProduct(sh.inertia());
      state.bodies.add(b.id, shape, b.position, b.orientation, b.velocity, L);
    }
    return state;
  }
  double volume = 0.0;
  for (const BodyGroup& g : config.groups) volume += g.count * config.shapes[g.shape].mass();
  if (config.packing_fraction) state.box.length = Vec3::Constant(std::cbrt(volume / *config.packing_fraction));
  state.box.lo = Vec3::Zero();

  // Random sequential placement, bounding spheres apart (and off the walls): the densest start
  // this allows is far below jamming, which is what a dilute start should be.
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::pair<Vec3, double>> placed;
  std::int64_t next_id = 1;
  for (const BodyGroup& g : config.groups) {
    const Shape& sh = state.shapes[g.shape];
    for (std::int64_t k = 0; k < g.count; ++k) {
      bool ok = false;
      Vec3 x;
      for (int attempt = 0; attempt < 100000 && !ok; ++attempt) {
        for (int a = 0; a < 3; ++a) x(a) = state.box.lo(a) + unit(state.rng) * state.box.length(a);
        if (config.walls_x && (x.x() - state.box.lo.x() < sh.bounding_radius ||
                               state.box.lo.x() + state.box.length.x() - x.x() < sh.bounding_radius))
          continue;
        ok = true;
        for (const auto& [y, radius] : placed) {
          Vec3 d = x - y;
          for (int a = 0; a < 3; ++a)
            if (state.box.periodic[a]) d(a) -= std::nearbyint(d(a) / state.box.length(a)) * state.box.length(a);
          if (d.norm() < radius + sh.bounding_radius) {
            ok = false;
            break;
          }
        }
      }
      if (!ok)
        throw Error("/box", fmt::format("could not place body {} without overlap: the box is too full for a random start",
                                        next_id));
      placed.push_back({x, sh.bounding_radius});
      const Quat q = random_orientation(state.rng);
      const Vec3 v = config.initial_speed * Vec3(normal(state.rng), normal(state.rng), normal(state.rng));
      const Vec3 w = config.initial_spin * Vec3(normal(state.rng), normal(state.rng), normal(state.rng));
      const Vec3 L = q * (q.conjugate() * w).cwiseProduct(sh.inertia());
      state.bodies.add(next_id++, g.shape, x, q, v, L);
    }
  }
  // Zero total momentum, so the box does not drift.
  Vec3 momentum = Vec3::Zero();
  double mass = 0.0;
  for (std::size_t b = 0; b < state.bodies.size(); ++b) {
    const double m = state.shapes[state.bodies.shape[b]].mass();
    momentum += m * state.bodies.velocity[b];
    mass += m;
  }
  for (Vec3& v : state.bodies.velocity) v -= momentum / mass;
  if (config.walls_x) {
    state.walls.push_back({Vec3::UnitX(), state.box.lo, Vec3::Zero()});
    state.walls.push_back({-Vec3::UnitX(), state.box.lo + state.box.length, Vec3::Zero()});
  }
  return state;
}

}  // namespace superdem
