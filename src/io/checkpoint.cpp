#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <nlohmann/json.hpp>
#include <sstream>

#include "geometry/shape.hpp"
#include "io/error.hpp"
#include "io/hdf5_file.hpp"

namespace superdem {

namespace {

constexpr const char* format_name = "superdem-checkpoint";

/// Running FNV-1a 64 over everything the file holds, in the order it is written.
struct Checksum {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= p[k];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void add(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    add(&n, sizeof n);
    if (!v.empty()) add(v.data(), v.size() * sizeof(T));
  }
  void add(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
  std::string hex() const { return fmt::format("{:016x}", h); }
};

/// The flat arrays of a checkpoint, in the order they are written and checksummed.
struct Arrays {
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> shape, image;
  std::vector<double> position, orientation, velocity, angular_momentum, force, torque;
  std::vector<std::int64_t> contact_bodies;
  std::vector<std::int32_t> contact_spheres;
  std::vector<double> contact_springs;
  std::vector<std::int64_t> wall_bodies;
  std::vector<std::int32_t> wall_spheres_walls;
  std::vector<double> wall_springs;
  std::vector<double> box, walls;
  std::vector<std::int32_t> periodic;
  std::vector<std::int64_t> counters;  // step, forces_current
  std::vector<double> clock;           // time
  std::string rng;
  std::string shapes_json;
  std::vector<std::vector<double>> shape_spheres;

  void checksum(Checksum& c) const {
    c.add(id); c.add(shape); c.add(image); c.add(position); c.add(orientation); c.add(velocity);
    c.add(angular_momentum); c.add(force); c.add(torque); c.add(contact_bodies); c.add(contact_spheres);
    c.add(contact_springs); c.add(wall_bodies); c.add(wall_spheres_walls); c.add(wall_springs); c.add(box);
    c.add(walls); c.add(periodic); c.add(counters); c.add(clock); c.add(rng); c.add(shapes_json);
    for (const auto& s : shape_spheres) c.add(s);
  }
};

void push(std::vector<double>& v, const Vec3& x) { v.insert(v.end(), {x.x(), x.y(), x.z()}); }
Vec3 vec_at(const std::vector<double>& v, std::size_t k) { return Vec3(v[3 * k], v[3 * k + 1], v[3 * k + 2]); }

Arrays flatten(const SystemState& s) {
  Arrays a;
  const Bodies& b = s.bodies;
  std::vector<std::size_t> order(b.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return b.id[x] < b.id[y]; });
  for (std::size_t k : order) {
    a.id.push_back(b.id[k]);
    a.shape.push_back(b.shape[k]);
    a.image.insert(a.image.end(), {b.image[k].x(), b.image[k].y(), b.image[k].z()});
    push(a.position, b.position[k]);
    const Quat& q = b.orientation[k];
    a.orientation.insert(a.orientation.end(), {q.w(), q.x(), q.y(), q.z()});
    push(a.velocity, b.velocity[k]);
    push(a.angular_momentum, b.angular_momentum[k]);
    push(a.force, b.force[k]);
    push(a.torque, b.torque[k]);
  }
  for (const ContactSpring& c : s.contact_history) {
    a.contact_bodies.insert(a.contact_bodies.end(), {c.body_i, c.body_j});
    a.contact_spheres.insert(a.contact_spheres.end(), {c.sphere_i, c.sphere_j});
    push(a.contact_springs, c.spring);
  }
  for (const WallSpring& w : s.wall_history) {
    a.wall_bodies.push_back(w.body);
    a.wall_spheres_walls.insert(a.wall_spheres_walls.end(), {w.sphere, w.wall});
    push(a.wall_springs, w.spring);
  }
  push(a.box, s.box.lo);
  push(a.box, s.box.length);
  a.box.insert(a.box.end(), {s.box.tilt_xy, s.box.tilt_xy_rate});
  a.periodic = {s.box.periodic[0], s.box.periodic[1], s.box.periodic[2]};
  for (const Wall& w : s.walls) {
    push(a.walls, w.normal);
    push(a.walls, w.point);
    push(a.walls, w.velocity);
  }
  a.counters = {s.step, s.forces_current ? 1 : 0};
  a.clock = {s.time};
  std::ostringstream rng;
  rng << s.rng;
  a.rng = rng.str();
  nlohmann::json shapes = nlohmann::json::array();
  for (const Shape& sh : s.shapes) {
    // Doubles go through the spheres arrays; the JSON holds names, flags and indices, and the
    // mass properties as 17-digit text, which round-trips exactly.
    shapes.push_back({{"name", sh.name},
                      {"mass", fmt::format("{:.17g}", sh.mass())},
                      {"principal_moments", {fmt::format("{:.17g}", sh.inertia().x()), fmt::format("{:.17g}", sh.inertia().y()),
                                             fmt::format("{:.17g}", sh.inertia().z())}},
                      {"contact_spheres", sh.contact_spheres}});
    std::vector<double> spheres;
    for (const Sphere& sp : sh.spheres) spheres.insert(spheres.end(), {sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius});
    a.shape_spheres.push_back(spheres);
  }
  a.shapes_json = shapes.dump();
  return a;
}

void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw Error(path, "cannot open for fsync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw Error(path, "fsync failed");
}

}  // namespace

std::string digest_hex(const std::string& bytes) {
  Checksum c;
  c.add(bytes.data(), bytes.size());
  return c.hex();
}

void write_checkpoint(const std::string& path, const SystemState& state, const CheckpointInfo& info) {
  const Arrays a = flatten(state);
  Checksum sum;
  a.checksum(sum);
  sum.add(info.case_json);
  sum.add(info.case_digest);
  sum.add(info.protocol);
  const std::string partial = path + ".partial";
  std::filesystem::remove(partial);  // a leftover of a crash mid-write is never a checkpoint
  {
    Hdf5File f(partial, Hdf5File::Mode::create);
    f.set_attribute("format", std::string(format_name));
    f.set_attribute("format_version", checkpoint_format_version);
    f.set_attribute("code_version", info.code_version);
    f.set_attribute("case_digest", info.case_digest);
    f.set_attribute("step", state.step);
    f.set_attribute("time", state.time);
    f.set_attribute("checksum", sum.hex());
    f.write_string("case", info.case_json);
    f.write_string("protocol", info.protocol);
    f.create_group("bodies");
    f.write("bodies/id", a.id);
    f.write("bodies/shape", a.shape);
    f.write("bodies/image", a.image, 3);
    f.write("bodies/position", a.position, 3);
    f.write("bodies/orientation", a.orientation, 4);
    f.write("bodies/velocity", a.velocity, 3);
    f.write("bodies/angular_momentum", a.angular_momentum, 3);
    f.write("bodies/force", a.force, 3);
    f.write("bodies/torque", a.torque, 3);
    f.create_group("contacts");
    f.write("contacts/bodies", a.contact_bodies, 2);
    f.write("contacts/spheres", a.contact_spheres, 2);
    f.write("contacts/spring", a.contact_springs, 3);
    f.create_group("wall_contacts");
    f.write("wall_contacts/body", a.wall_bodies);
    f.write("wall_contacts/sphere_wall", a.wall_spheres_walls, 2);
    f.write("wall_contacts/spring", a.wall_springs, 3);
    f.create_group("box");
    f.write("box/geometry", a.box);
    f.write("box/periodic", a.periodic);
    f.write("walls", a.walls, 9);
    f.write("counters", a.counters);
    f.write("clock", a.clock);
    f.write_string("rng", a.rng);
    f.create_group("shapes");
    f.write_string("shapes/properties", a.shapes_json);
    for (std::size_t k = 0; k < a.shape_spheres.size(); ++k) f.write(fmt::format("shapes/spheres_{}", k), a.shape_spheres[k], 4);
  }
  fsync_path(partial, false);
  std::filesystem::rename(partial, path);
  const std::string folder = std::filesystem::absolute(path).parent_path().string();
  fsync_path(folder, true);
}

Checkpoint read_checkpoint(const std::string& path, const std::optional<std::string>& expected_case_digest) {
  if (!std::filesystem::exists(path)) throw Error(path, "no such checkpoint file");
  Hdf5File f(path, Hdf5File::Mode::read);
  if (!f.has_attribute("format") || f.string_attribute("format") != format_name)
    throw Error(path, "not a superdem checkpoint (no \"format\" = \"superdem-checkpoint\" attribute)");
  const std::int64_t version = f.int_attribute("format_version");
  if (version > checkpoint_format_version)
    throw Error(path, fmt::format("written in checkpoint format {} by a newer superdem ({}); this one reads format {}",
                                  version, f.string_attribute("code_version"), checkpoint_format_version));
  if (version < 1) throw Error(path, fmt::format("unknown checkpoint format {}", version));
  Checkpoint out;
  out.info.code_version = f.string_attribute("code_version");
  out.info.case_digest = f.string_attribute("case_digest");
  if (expected_case_digest && *expected_case_digest != out.info.case_digest)
    throw Error(path, "a checkpoint of another case (its case digest " + out.info.case_digest + " is not this case's " +
                          *expected_case_digest + ")");
  Arrays a;
  a.id = f.read_int64("bodies/id");
  a.shape = f.read_int32("bodies/shape");
  a.image = f.read_int32("bodies/image", 3);
  a.position = f.read_doubles("bodies/position", 3);
  a.orientation = f.read_doubles("bodies/orientation", 4);
  a.velocity = f.read_doubles("bodies/velocity", 3);
  a.angular_momentum = f.read_doubles("bodies/angular_momentum", 3);
  a.force = f.read_doubles("bodies/force", 3);
  a.torque = f.read_doubles("bodies/torque", 3);
  a.contact_bodies = f.read_int64("contacts/bodies", 2);
  a.contact_spheres = f.read_int32("contacts/spheres", 2);
  a.contact_springs = f.read_doubles("contacts/spring", 3);
  a.wall_bodies = f.read_int64("wall_contacts/body");
  a.wall_spheres_walls = f.read_int32("wall_contacts/sphere_wall", 2);
  a.wall_springs = f.read_doubles("wall_contacts/spring", 3);
  a.box = f.read_doubles("box/geometry");
  a.periodic = f.read_int32("box/periodic");
  a.walls = f.read_doubles("walls", 9);
  a.counters = f.read_int64("counters");
  a.clock = f.read_doubles("clock");
  a.rng = f.read_string("rng");
  a.shapes_json = f.read_string("shapes/properties");
  out.info.case_json = f.read_string("case");
  out.info.protocol = f.read_string("protocol");
  nlohmann::json shapes;
  try {
    shapes = nlohmann::json::parse(a.shapes_json);
  } catch (const nlohmann::json::exception&) {
    throw Error(path, "damaged: the shapes record is not valid JSON");
  }
  for (std::size_t k = 0; k < shapes.size(); ++k) a.shape_spheres.push_back(f.read_doubles(fmt::format("shapes/spheres_{}", k), 4));
  Checksum sum;
  a.checksum(sum);
  sum.add(out.info.case_json);
  sum.add(out.info.case_digest);
  sum.add(out.info.protocol);
  if (sum.hex() != f.string_attribute("checksum"))
    throw Error(path, "damaged: the content does not match its checksum (" + sum.hex() + " vs " +
                          f.string_attribute("checksum") + ")");

  const std::size_t n = a.id.size();
  if (a.shape.size() != n || a.position.size() != 3 * n || a.orientation.size() != 4 * n || a.counters.size() != 2 ||
      a.box.size() != 8 || a.periodic.size() != 3 || a.clock.size() != 1)
    throw Error(path, "damaged: inconsistent dataset sizes");
  SystemState& s = out.state;
  try {
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const nlohmann::json& j = shapes[k];
      SphereList spheres;
      const auto& raw = a.shape_spheres[k];
      for (std::size_t m = 0; m + 3 < raw.size(); m += 4) spheres.push_back({Vec3(raw[m], raw[m + 1], raw[m + 2]), raw[m + 3]});
      const Vec3 moments(std::stod(j["principal_moments"][0].get<std::string>()),
                         std::stod(j["principal_moments"][1].get<std::string>()),
                         std::stod(j["principal_moments"][2].get<std::string>()));
      // The stored spheres are in the principal frame already: make_shape keeps them as they are.
      Shape shape = make_shape(j["name"].get<std::string>(), spheres, std::stod(j["mass"].get<std::string>()), Vec3::Zero(),
                               Mat3(moments.asDiagonal()), path);
      if (shape.contact_spheres != j["contact_spheres"].get<std::vector<int>>())
        throw Error(path, "shape " + std::to_string(k) + ": its exposed spheres differ from the stored ones");
      s.shapes.push_back(std::move(shape));
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, std::string("damaged shapes record: ") + e.what());
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (a.shape[k] < 0 || a.shape[k] >= static_cast<int>(s.shapes.size())) throw Error(path, "a body refers to no shape");
    const Quat q(a.orientation[4 * k], a.orientation[4 * k + 1], a.orientation[4 * k + 2], a.orientation[4 * k + 3]);
    s.bodies.add(a.id[k], a.shape[k], vec_at(a.position, k), q, vec_at(a.velocity, k), vec_at(a.angular_momentum, k));
    s.bodies.image[k] = Eigen::Vector3i(a.image[3 * k], a.image[3 * k + 1], a.image[3 * k + 2]);
    s.bodies.force[k] = vec_at(a.force, k);
    s.bodies.torque[k] = vec_at(a.torque, k);
  }
  for (std::size_t k = 0; k < a.contact_bodies.size() / 2; ++k)
    s.contact_history.push_back({a.contact_bodies[2 * k], a.contact_bodies[2 * k + 1], a.contact_spheres[2 * k],
                                 a.contact_spheres[2 * k + 1], vec_at(a.contact_springs, k)});
  for (std::size_t k = 0; k < a.wall_bodies.size(); ++k)
    s.wall_history.push_back({a.wall_bodies[k], a.wall_spheres_walls[2 * k], a.wall_spheres_walls[2 * k + 1], vec_at(a.wall_springs, k)});
  s.box.lo = Vec3(a.box[0], a.box[1], a.box[2]);
  s.box.length = Vec3(a.box[3], a.box[4], a.box[5]);
  s.box.tilt_xy = a.box[6];
  s.box.tilt_xy_rate = a.box[7];
  s.box.periodic = {a.periodic[0] != 0, a.periodic[1] != 0, a.periodic[2] != 0};
  for (std::size_t k = 0; k + 8 < a.walls.size(); k += 9)
    s.walls.push_back({Vec3(a.walls[k], a.walls[k + 1], a.walls[k + 2]), Vec3(a.walls[k + 3], a.walls[k + 4], a.walls[k + 5]),
                       Vec3(a.walls[k + 6], a.walls[k + 7], a.walls[k + 8])});
  s.step = a.counters[0];
  s.forces_current = a.counters[1] != 0;
  s.time = a.clock[0];
  std::istringstream rng(a.rng);
  rng >> s.rng;
  if (!rng) throw Error(path, "damaged: the random-number state does not parse");
  return out;
}

}  // namespace superdem
