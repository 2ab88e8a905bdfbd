#include "io/snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>

#include "io/error.hpp"
#include "io/hdf5_file.hpp"

namespace superdem {

SnapshotFrame write_snapshot(const std::string& folder, const SystemState& state, bool contacts) {
  std::filesystem::create_directories(folder);
  const std::string name = fmt::format("snapshot_{:012d}.h5", state.step);
  const std::string path = folder + "/" + name, partial = path + ".partial";
  std::filesystem::remove(partial);
  const Bodies& b = state.bodies;
  std::vector<std::size_t> order(b.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return b.id[x] < b.id[y]; });
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> shape;
  std::vector<double> position, orientation, velocity;
  for (std::size_t k : order) {
    id.push_back(b.id[k]);
    shape.push_back(b.shape[k]);
    position.insert(position.end(), {b.position[k].x(), b.position[k].y(), b.position[k].z()});
    const Quat& q = b.orientation[k];
    orientation.insert(orientation.end(), {q.w(), q.x(), q.y(), q.z()});
    velocity.insert(velocity.end(), {b.velocity[k].x(), b.velocity[k].y(), b.velocity[k].z()});
  }
  {
    Hdf5File f(partial, Hdf5File::Mode::create);
    f.set_attribute("format", std::string("superdem-snapshot"));
    f.set_attribute("format_version", std::int64_t{1});
    f.set_attribute("step", state.step);
    f.set_attribute("time", state.time);
    f.create_group("bodies");
    f.write("bodies/id", id);
    f.write("bodies/shape", shape);
    f.write("bodies/position", position, 3);
    f.write("bodies/orientation", orientation, 4);
    f.write("bodies/velocity", velocity, 3);
    f.write("box", std::vector<double>{state.box.lo.x(), state.box.lo.y(), state.box.lo.z(), state.box.length.x(),
                                       state.box.length.y(), state.box.length.z(), state.box.tilt_xy});
    if (contacts) {
      std::vector<std::int64_t> pairs;
      std::vector<std::int32_t> spheres;
      for (const ContactSpring& c : state.contact_history) {
        pairs.insert(pairs.end(), {c.body_i, c.body_j});
        spheres.insert(spheres.end(), {c.sphere_i, c.sphere_j});
      }
      f.create_group("contacts");
      f.write("contacts/bodies", pairs, 2);
      f.write("contacts/spheres", spheres, 2);
    }
  }
  std::filesystem::rename(partial, path);
  return {name, state.step, state.time, b.size()};
}

void write_xdmf(const std::string& folder, const std::vector<SnapshotFrame>& frames) {
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"bodies\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const SnapshotFrame& f : frames) {
    const std::size_t n = f.bodies;
    auto item = [&](const std::string& set, const std::string& type, int precision, const std::string& dims) {
      return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/bodies/{}</DataItem>",
                         dims, type, precision, f.file, set);
    };
    xml += fmt::format("   <Grid Name=\"step{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n", f.step, f.time);
    xml += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
    xml += fmt::format("    <Geometry GeometryType=\"XYZ\">{}</Geometry>\n", item("position", "Float", 8, fmt::format("{} 3", n)));
    xml += fmt::format("    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
                       item("id", "Int", 8, std::to_string(n)));
    xml += fmt::format("    <Attribute Name=\"shape\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
                       item("shape", "Int", 4, std::to_string(n)));
    xml += fmt::format("    <Attribute Name=\"orientation\" AttributeType=\"Matrix\" Center=\"Node\">{}</Attribute>\n",
                       item("orientation", "Float", 8, fmt::format("{} 4", n)));
    xml += fmt::format("    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
                       item("velocity", "Float", 8, fmt::format("{} 3", n)));
    xml += "   </Grid>\n";
  }
  xml += "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::string path = folder + "/snapshots.xdmf", partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << xml;
    if (!out) throw Error(partial, "cannot write the XDMF index");
  }
  std::filesystem::rename(partial, path);
}

std::vector<SnapshotFrame> list_snapshots(const std::string& folder) {
  std::vector<SnapshotFrame> frames;
  if (!std::filesystem::exists(folder)) return frames;
  static const std::regex name(R"(snapshot_(\d+)\.h5)");
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string file = entry.path().filename().string();
    std::smatch m;
    if (!std::regex_match(file, m, name)) continue;
    try {
      Hdf5File f(entry.path().string(), Hdf5File::Mode::read);
      frames.push_back({file, f.int_attribute("step"), f.double_attribute("time"), f.read_int64("bodies/id").size()});
    } catch (const Error&) {
      // A damaged snapshot is left out of the index; the data it held is gone either way.
    }
  }
  std::sort(frames.begin(), frames.end(), [](const SnapshotFrame& a, const SnapshotFrame& b) { return a.step < b.step; });
  return frames;
}

}  // namespace superdem
