#include "io/snapshot_read.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <unordered_map>

#include "io/checkpoint.hpp"
#include "io/error.hpp"
#include "io/hdf5_file.hpp"

namespace superdem {

namespace {

constexpr const char* format_name = "superdem-snapshot";
constexpr std::int64_t format_version = 1;

void require_finite(const std::vector<double>& v, const std::string& where) {
  for (double x : v)
    if (!std::isfinite(x)) throw Error(where, "damaged: holds a value that is not finite");
}

/// The `shapes/` group in the checkpoint's layout (checkpoint.cpp writes it; a snapshot may).
std::vector<Shape> read_shapes(const Hdf5File& f) {
  const std::string& path = f.path();
  nlohmann::json shapes;
  try {
    shapes = nlohmann::json::parse(f.read_string("shapes/properties"));
  } catch (const nlohmann::json::exception&) {
    throw Error(path + ":shapes/properties", "damaged: not valid JSON");
  }
  if (!shapes.is_array()) throw Error(path + ":shapes/properties", "damaged: not a JSON array");
  std::vector<Shape> out;
  try {
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const nlohmann::json& j = shapes[k];
      const std::vector<double> raw = f.read_doubles(fmt::format("shapes/spheres_{}", k), 4);
      require_finite(raw, fmt::format("{}:shapes/spheres_{}", path, k));
      SphereList spheres;
      for (std::size_t m = 0; m + 3 < raw.size(); m += 4) spheres.push_back({Vec3(raw[m], raw[m + 1], raw[m + 2]), raw[m + 3]});
      const Vec3 moments(std::stod(j.at("principal_moments").at(0).get<std::string>()),
                         std::stod(j.at("principal_moments").at(1).get<std::string>()),
                         std::stod(j.at("principal_moments").at(2).get<std::string>()));
      // Stored in the principal frame already (as in a checkpoint): make_shape keeps them.
      out.push_back(make_shape(j.at("name").get<std::string>(), spheres, std::stod(j.at("mass").get<std::string>()),
                               Vec3::Zero(), Mat3(moments.asDiagonal()), path));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ":shapes/properties", std::string("damaged shapes record: ") + e.what());
  } catch (const std::logic_error&) {  // std::stod on a field that is not a number
    throw Error(path + ":shapes/properties", "damaged shapes record: a mass or moment is not a number");
  }
  return out;
}

}  // namespace

Snapshot read_snapshot(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path, "no such snapshot file");
  if (std::filesystem::is_directory(path)) throw Error(path, "is a folder, not a snapshot file");
  Hdf5File f(path, Hdf5File::Mode::read);
  if (!f.has_attribute("format") || f.string_attribute("format") != format_name)
    throw Error(path, "not a superdem snapshot (no \"format\" = \"superdem-snapshot\" attribute)");
  const std::int64_t version = f.int_attribute("format_version");
  if (version > format_version)
    throw Error(path, fmt::format("written in snapshot format {} by a newer superdem; this one reads format {}", version,
                                  format_version));
  if (version < 1) throw Error(path, fmt::format("unknown snapshot format {}", version));
  Snapshot s;
  s.path = path;
  s.step = f.int_attribute("step");
  s.time = f.double_attribute("time");
  const std::vector<std::int64_t> id = f.read_int64("bodies/id");
  const std::vector<std::int32_t> shape = f.read_int32("bodies/shape");
  const std::vector<double> position = f.read_doubles("bodies/position", 3);
  const std::vector<double> orientation = f.read_doubles("bodies/orientation", 4);
  const std::vector<double> velocity = f.read_doubles("bodies/velocity", 3);
  const std::vector<double> box = f.read_doubles("box");
  const std::size_t n = id.size();
  if (shape.size() != n || position.size() != 3 * n || orientation.size() != 4 * n || velocity.size() != 3 * n)
    throw Error(path, fmt::format("damaged: the bodies' datasets disagree on the number of bodies ({} ids, {} shapes, "
                                  "{} positions, {} orientations, {} velocities)",
                                  n, shape.size(), position.size() / 3, orientation.size() / 4, velocity.size() / 3));
  if (box.size() != 7) throw Error(path + ":box", fmt::format("damaged: expected 7 values, found {}", box.size()));
  require_finite(position, path + ":bodies/position");
  require_finite(orientation, path + ":bodies/orientation");
  require_finite(velocity, path + ":bodies/velocity");
  require_finite(box, path + ":box");
  s.box.lo = Vec3(box[0], box[1], box[2]);
  s.box.length = Vec3(box[3], box[4], box[5]);
  s.box.tilt_xy = box[6];
  if (!(s.box.length.minCoeff() > 0)) throw Error(path + ":box", "damaged: a box edge is not positive");
  std::unordered_map<std::int64_t, std::size_t> slot_of;
  for (std::size_t k = 0; k < n; ++k) {
    if (!slot_of.emplace(id[k], k).second) throw Error(path + ":bodies/id", fmt::format("body id {} repeats", id[k]));
    if (shape[k] < 0) throw Error(path + ":bodies/shape", fmt::format("body {} has a negative shape index", id[k]));
    const Quat q(orientation[4 * k], orientation[4 * k + 1], orientation[4 * k + 2], orientation[4 * k + 3]);
    if (std::abs(q.norm() - 1.0) > 1e-6)
      throw Error(path + ":bodies/orientation", fmt::format("body {}: not a unit quaternion (|q| = {})", id[k], q.norm()));
    s.bodies.add(id[k], shape[k], Vec3(position[3 * k], position[3 * k + 1], position[3 * k + 2]), q,
                 Vec3(velocity[3 * k], velocity[3 * k + 1], velocity[3 * k + 2]), Vec3::Zero());
  }
  if (f.exists("contacts")) {
    const std::vector<std::int64_t> pairs = f.read_int64("contacts/bodies", 2);
    const std::vector<std::int32_t> spheres = f.read_int32("contacts/spheres", 2);
    if (pairs.size() != spheres.size())
      throw Error(path + ":contacts", "damaged: contacts/bodies and contacts/spheres differ in length");
    std::vector<SnapshotContact> contacts;
    for (std::size_t c = 0; c < pairs.size() / 2; ++c) {
      const SnapshotContact k{pairs[2 * c], pairs[2 * c + 1], spheres[2 * c], spheres[2 * c + 1]};
      if (!slot_of.count(k.body_i) || !slot_of.count(k.body_j) || k.body_i == k.body_j || k.sphere_i < 0 || k.sphere_j < 0)
        throw Error(path + ":contacts", fmt::format("damaged: contact {} names bodies {} and {} (spheres {}, {})", c,
                                                    k.body_i, k.body_j, k.sphere_i, k.sphere_j));
      contacts.push_back(k);
    }
    s.contacts = std::move(contacts);
  }
  if (f.exists("shapes")) {
    s.shapes = read_shapes(f);
    for (std::size_t k = 0; k < n; ++k)
      if (shape[k] >= static_cast<int>(s.shapes.size()))
        throw Error(path + ":bodies/shape", fmt::format("body {} names shape {}, the file has {}", id[k], shape[k], s.shapes.size()));
  }
  return s;
}

std::optional<std::string> run_checkpoint_for(const std::string& snapshot_path) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::absolute(snapshot_path).parent_path().parent_path() / "checkpoints";
  if (!fs::is_directory(folder)) return std::nullopt;
  static const std::regex name(R"(checkpoint_(\d+)\.h5)");
  std::vector<std::pair<std::int64_t, std::string>> found;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string file = entry.path().filename().string();
    std::smatch m;
    if (std::regex_match(file, m, name)) found.push_back({std::stoll(m[1]), entry.path().string()});
  }
  std::sort(found.rbegin(), found.rend());
  for (const auto& [step, file] : found) {
    try {
      read_checkpoint(file);
      return file;
    } catch (const Error&) {
      // A damaged checkpoint is skipped, as a resuming run skips it.
    }
  }
  return std::nullopt;
}

SystemState snapshot_state(const Snapshot& snapshot, const std::vector<Shape>& shapes, const SystemState* like) {
  SystemState s;
  s.shapes = shapes;
  s.bodies = snapshot.bodies;
  s.box = snapshot.box;
  if (like) {
    s.box.periodic = like->box.periodic;
    s.walls = like->walls;
  }
  s.step = snapshot.step;
  s.time = snapshot.time;
  for (std::size_t k = 0; k < s.bodies.size(); ++k)
    if (s.bodies.shape[k] >= static_cast<int>(shapes.size()))
      throw Error(snapshot.path, fmt::format("body {} names shape {}, but the run has {} shape(s)", s.bodies.id[k],
                                             s.bodies.shape[k], shapes.size()));
  if (snapshot.contacts) {
    std::unordered_map<std::int64_t, std::size_t> slot_of;
    for (std::size_t k = 0; k < s.bodies.size(); ++k) slot_of.emplace(s.bodies.id[k], k);
    auto spheres_of = [&](std::int64_t id) { return static_cast<std::int32_t>(shapes[s.bodies.shape[slot_of.at(id)]].spheres.size()); };
    for (const SnapshotContact& c : *snapshot.contacts) {
      if (c.sphere_i >= spheres_of(c.body_i) || c.sphere_j >= spheres_of(c.body_j))
        throw Error(snapshot.path + ":contacts", fmt::format("contact of bodies {} and {} names sphere {} or {}, beyond their shapes",
                                                             c.body_i, c.body_j, c.sphere_i, c.sphere_j));
      s.contact_history.push_back({c.body_i, c.body_j, c.sphere_i, c.sphere_j, Vec3::Zero()});
    }
  }
  return s;
}

}  // namespace superdem
