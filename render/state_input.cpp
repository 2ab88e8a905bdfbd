#include "state_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/checkpoint.hpp"
#include "io/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/snapshot_read.hpp"
#include "measure/body_contacts.hpp"

namespace superdem::render {
namespace {

/// A library Shape for a clump read from a text file, for contact detection only: the spheres
/// stay in the file's frame (centre of mass given as the origin, isotropic inertia, so
/// make_shape neither moves nor rotates them) and the mass properties, which never decide
/// whether two spheres touch, are the ideal superball's when s is known, else a ball's.
Shape library_shape(const ShapeGeometry& g, const std::string& name) {
  double mass, moment;
  if (g.superball_s) {
    mass = superball_volume(*g.superball_s, g.half_width);
    moment = superball_principal_moment(*g.superball_s, g.half_width);
  } else {
    double r = 0;
    for (const Sphere& s : g.spheres) r = std::max(r, s.centre.norm() + s.radius);
    mass = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    moment = 0.4 * mass * r * r;
  }
  return make_shape(name, g.spheres, mass, Vec3::Zero(), Mat3(Vec3::Constant(moment).asDiagonal()), g.source);
}

/// Exponent and half-width of shape k from the resolved case (checkpoint `case`), if stated.
void superball_from_case(const nlohmann::json& shape_json, ShapeGeometry& g) {
  const double size = shape_json.value("size", 1.0);
  g.half_width = size;
  if (shape_json.contains("s") && shape_json["s"].is_number()) {
    g.superball_s = shape_json["s"].get<double>();
    return;
  }
  if (!shape_json.contains("file") || !shape_json["file"].is_string()) return;
  // The case names the clump file as the run saw it (relative to where it ran): try it as it
  // is, then from the source tree; its header may state s (the anchors' clumps do).
  const std::string file = shape_json["file"].get<std::string>();
  for (const std::string& candidate : {file, std::string(SUPERDEM_SOURCE_DIR) + "/" + file}) {
    if (!std::filesystem::is_regular_file(candidate)) continue;
    try {
      const ShapeGeometry header = read_clump_file(candidate);
      g.superball_s = header.superball_s;
      g.half_width = header.half_width * size;
    } catch (const Error&) {
    }
    return;
  }
}

std::vector<ShapeGeometry> geometry_of(const std::vector<Shape>& shapes, const std::string& case_json,
                                       const std::string& source) {
  nlohmann::json c;
  try {
    c = nlohmann::json::parse(case_json);
  } catch (const nlohmann::json::exception&) {
    c = nlohmann::json::object();
  }
  std::vector<ShapeGeometry> out;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    ShapeGeometry g;
    g.spheres = shapes[k].spheres;
    g.source = fmt::format("{} (shape {} `{}`)", source, k, shapes[k].name);
    if (c.contains("shapes") && c["shapes"].is_array() && k < c["shapes"].size()) superball_from_case(c["shapes"][k], g);
    out.push_back(std::move(g));
  }
  return out;
}

void apply_s_option(const InputOptions& o, std::vector<ShapeGeometry>& shapes) {
  if (o.s.empty()) return;
  if (o.s.size() != 1 && o.s.size() != shapes.size())
    throw Error("--s", fmt::format("give one exponent for all shapes or one per shape (the input has {})", shapes.size()));
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const double s = o.s.size() == 1 ? o.s[0] : o.s[k];
    if (!(s >= 2)) throw Error("--s", "s must be >= 2");
    shapes[k].superball_s = s;
  }
}

StateInput from_snapshot(const std::string& file, const InputOptions& o) {
  const Snapshot snap = read_snapshot(file);
  StateInput in;
  in.kind = InputKind::snapshot;
  if (!snap.shapes.empty()) {
    if (!o.clump.empty()) throw Error("--clump", "the snapshot holds its shapes; leave --clump out");
    // The exponents are not part of a shape: the run's resolved case states them, when there is one.
    std::string case_json = "{}";
    if (const std::optional<std::string> cp = run_checkpoint_for(file)) case_json = read_checkpoint(*cp).info.case_json;
    in.state = snapshot_state(snap, snap.shapes);
    in.shapes = geometry_of(snap.shapes, case_json, file);
    in.shapes_source = "the snapshot";
  } else if (!o.clump.empty()) {
    ShapeGeometry g = read_clump_file(o.clump);
    in.state = snapshot_state(snap, {library_shape(g, "clump")});
    in.shapes = {std::move(g)};
    in.shapes_source = o.clump;
  } else if (const std::optional<std::string> cp = run_checkpoint_for(file)) {
    const Checkpoint checkpoint = read_checkpoint(*cp);
    in.state = snapshot_state(snap, checkpoint.state.shapes, &checkpoint.state);
    in.shapes = geometry_of(checkpoint.state.shapes, checkpoint.info.case_json, *cp);
    in.shapes_source = *cp;
  } else {
    throw Error(file, "the snapshot holds no shapes and its run folder has no readable checkpoint "
                      "(../checkpoints/checkpoint_*.h5): give the bodies' clump file with --clump");
  }
  in.contacts_in_file = snap.contacts.has_value();
  return in;
}

StateInput from_checkpoint(const std::string& file, const InputOptions& o) {
  if (!o.clump.empty()) throw Error("--clump", "a checkpoint holds its shapes; leave --clump out");
  Checkpoint checkpoint = read_checkpoint(file);
  StateInput in;
  in.kind = InputKind::checkpoint;
  in.shapes = geometry_of(checkpoint.state.shapes, checkpoint.info.case_json, file);
  in.state = std::move(checkpoint.state);
  in.shapes_source = "the checkpoint";
  in.contacts_in_file = true;  // a checkpoint's contact history is every touching pair
  return in;
}

StateInput from_text(const std::string& file, const InputOptions& o) {
  if (o.clump.empty()) throw Error("--clump", "give the clump file of the bodies' shape (a text states file has none)");
  const ShapeGeometry g = read_clump_file(o.clump);
  const Packing p = read_body_states_file(file, g);
  StateInput in;
  in.kind = InputKind::text;
  in.shapes = p.shapes;
  in.shapes_source = o.clump;
  SystemState& s = in.state;
  s.shapes = {library_shape(g, "clump")};
  for (const BodyPose& b : p.bodies) s.bodies.add(b.id, 0, b.position, b.orientation, Vec3::Zero(), Vec3::Zero());
  if (p.box_lo && p.box_length) {
    s.box.lo = *p.box_lo;
    s.box.length = *p.box_length;
  } else {
    // No box in the file: an open region around the bodies (no periodic images, no walls).
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (const BodyPose& b : p.bodies) lo = lo.cwiseMin(b.position), hi = hi.cwiseMax(b.position);
    const double r = s.shapes[0].bounding_radius + 1.0;
    s.box.lo = lo - Vec3::Constant(r);
    s.box.length = hi - lo + Vec3::Constant(2 * r);
    s.box.periodic = {false, false, false};
  }
  return in;
}

}  // namespace

bool is_hdf5_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  if (!in.read(head, 8)) return false;
  return std::equal(head, head + 8, "\x89HDF\r\n\x1a\n");
}

StateInput read_state_input(const std::string& file, const InputOptions& o) {
  if (!std::filesystem::exists(file)) throw Error(file, "no such input file");
  if (std::filesystem::is_directory(file)) throw Error(file, "is a folder; give a snapshot, checkpoint or states file");
  StateInput in;
  const bool hdf5 = is_hdf5_file(file);
  const std::string ext = std::filesystem::path(file).extension().string();
  if (hdf5 || ext == ".h5" || ext == ".hdf5") {
    // The format attribute decides; a damaged file fails here with Hdf5File's message.
    std::string format;
    {
      Hdf5File f(file, Hdf5File::Mode::read);
      if (!f.has_attribute("format"))
        throw Error(file, "an HDF5 file but neither a superdem snapshot nor a checkpoint (no `format` attribute)");
      format = f.string_attribute("format");
    }
    if (format == "superdem-snapshot")
      in = from_snapshot(file, o);
    else if (format == "superdem-checkpoint")
      in = from_checkpoint(file, o);
    else
      throw Error(file, "an HDF5 file of format `" + format + "`, neither a superdem snapshot nor a checkpoint");
  } else {
    in = from_text(file, o);
  }
  apply_s_option(o, in.shapes);
  return in;
}

Packing packing_of(const StateInput& in) {
  Packing p;
  p.shapes = in.shapes;
  const Box& box = in.state.box;
  if (box.periodic[0] && box.periodic[1] && box.periodic[2]) {
    if (box.tilt_xy != 0.0) throw Error("box", "a tilted (sheared) box cannot be drawn yet");
    p.box_lo = box.lo;
    p.box_length = box.length;
  }
  const Bodies& b = in.state.bodies;
  for (std::size_t k = 0; k < b.size(); ++k) {
    BodyPose pose;
    pose.id = b.id[k];
    pose.shape = b.shape[k];
    pose.species = b.shape[k];
    pose.position = b.position[k];
    // Normalised once for drawing, as the text reader does (which has done it already).
    pose.orientation = in.kind == InputKind::text ? b.orientation[k] : b.orientation[k].normalized();
    p.bodies.push_back(pose);
  }
  return p;
}

std::vector<int> contact_counts(const StateInput& in) {
  const SystemState& s = in.state;
  std::vector<int> count(s.bodies.size(), 0);
  if (in.contacts_in_file) {
    std::map<std::int64_t, std::size_t> slot;
    for (std::size_t k = 0; k < s.bodies.size(); ++k) slot[s.bodies.id[k]] = k;
    std::set<std::pair<std::int64_t, std::int64_t>> pairs;
    for (const ContactSpring& c : s.contact_history) pairs.insert(std::minmax(c.body_i, c.body_j));
    for (const auto& [i, j] : pairs) ++count[slot.at(i)], ++count[slot.at(j)];
    return count;
  }
  SystemState copy = s;
  copy.contact_history.clear();
  copy.forces_current = false;
  const Simulation sim(std::move(copy), SimulationSettings{});
  const BodyContacts contacts = group_body_contacts(sim.contacts());
  for (const BodyContact& c : contacts.pairs) ++count[c.body_i], ++count[c.body_j];
  return count;
}

}  // namespace superdem::render
