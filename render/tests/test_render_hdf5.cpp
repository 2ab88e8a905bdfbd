// Reading superdem's own files: snapshots and checkpoints written by the library, rendered and
// compared with the same bodies rendered from a text states file; contact counts from the file
// against the library's contact detection; damaged and missing files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/checkpoint.hpp"
#include "io/error.hpp"
#include "io/hdf5_file.hpp"
#include "io/snapshot.hpp"
#include "io/snapshot_read.hpp"
#include "scene.hpp"
#include "state_input.hpp"

namespace superdem::render {
namespace {

namespace fs = std::filesystem;

const std::string anchor_clump = SUPERDEM_ANCHORS "/lammps/clumps/superball_s6.txt";
const std::string anchor_states = SUPERDEM_ANCHORS "/lammps/states/bodies_s6.dense.txt";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("superdem_render_hdf5_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CommandRun {
  int status = -1;
  std::string err;
};

CommandRun render(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(SUPERDEM_RENDER_BINARY) + " " + args + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  CommandRun r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  return r;
}

/// The anchors' dense s = 6 packing (125 bodies of 229 spheres) as a library state, in a box
/// with lo = 0 so that the text header `0 L` gives back the same length exactly; the shape has
/// the ideal s = 6 mass properties, so make_shape keeps the file's sphere coordinates.
SystemState anchor_state() {
  const ShapeGeometry g = read_clump_file(anchor_clump);
  const Packing p = read_body_states_file(anchor_states, g);
  SystemState s;
  s.shapes.push_back(make_shape("s6", g.spheres, superball_volume(6.0), Vec3::Zero(),
                                Mat3(Vec3::Constant(superball_principal_moment(6.0)).asDiagonal()), anchor_clump));
  for (const BodyPose& b : p.bodies) s.bodies.add(b.id, 0, b.position, b.orientation, Vec3::Zero(), Vec3::Zero());
  s.box.lo = Vec3::Zero();
  s.box.length = *p.box_length;
  // The touching pairs, as a run would store them: the state a Simulation makes of it.
  return Simulation(s, SimulationSettings{}).snapshot();
}

void write_text_states(const SystemState& s, const fs::path& file) {
  std::ofstream out(file);
  out << fmt::format("# box xlo xhi ylo yhi zlo zhi = {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", s.box.lo.x(),
                     s.box.lo.x() + s.box.length.x(), s.box.lo.y(), s.box.lo.y() + s.box.length.y(), s.box.lo.z(),
                     s.box.lo.z() + s.box.length.z());
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const Vec3& x = s.bodies.position[k];
    const Quat& q = s.bodies.orientation[k];
    out << fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", s.bodies.id[k], x.x(), x.y(), x.z(),
                       q.w(), q.x(), q.y(), q.z());
  }
}

/// A run folder: snapshots/snapshot_<step>.h5 (with contacts), checkpoints/checkpoint_<step>.h5.
struct RunFolder {
  fs::path dir, snapshot, checkpoint, states;
};

RunFolder make_run_folder(const std::string& name) {
  RunFolder r;
  r.dir = scratch(name);
  const SystemState s = anchor_state();
  const SnapshotFrame frame = write_snapshot((r.dir / "snapshots").string(), s, true);
  r.snapshot = r.dir / "snapshots" / frame.file;
  fs::create_directories(r.dir / "checkpoints");
  r.checkpoint = r.dir / "checkpoints" / "checkpoint_000000000000.h5";
  CheckpointInfo info;
  info.code_version = "test";
  info.case_json = R"({"shapes": [{"name": "s6", "s": 6.0, "size": 1.0}]})";
  info.case_digest = digest_hex(info.case_json);
  info.protocol = "{}";
  write_checkpoint(r.checkpoint.string(), s, info);
  r.states = r.dir / "states.txt";
  write_text_states(s, r.states);
  return r;
}

TEST(RenderHdf5, SnapshotReadsWhatTheLibraryWrote) {
  const RunFolder r = make_run_folder("read");
  const SystemState s = anchor_state();
  const Snapshot snap = read_snapshot(r.snapshot.string());
  ASSERT_EQ(snap.bodies.size(), 125u);
  EXPECT_EQ(snap.bodies.id, s.bodies.id);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    EXPECT_EQ(snap.bodies.position[k], s.bodies.position[k]);
    EXPECT_EQ(snap.bodies.orientation[k].coeffs(), s.bodies.orientation[k].coeffs());
  }
  EXPECT_EQ(snap.box.length, s.box.length);
  ASSERT_TRUE(snap.contacts);
  ASSERT_EQ(snap.contacts->size(), s.contact_history.size());
  EXPECT_GT(snap.contacts->size(), 100u);  // a dense packing: hundreds of touching sphere pairs
  ASSERT_EQ(run_checkpoint_for(r.snapshot.string()), r.checkpoint.string());
  // The renderer's input: shapes from the run's checkpoint (today's layout carries none) or from
  // the snapshot (if its writer stores them), s from the run's case either way.
  const StateInput in = read_state_input(r.snapshot.string(), {});
  EXPECT_EQ(in.kind, InputKind::snapshot);
  EXPECT_EQ(in.shapes_source, snap.shapes.empty() ? r.checkpoint.string() : std::string("the snapshot"));
  ASSERT_EQ(in.shapes.size(), 1u);
  EXPECT_EQ(in.shapes[0].superball_s, 6.0);
  EXPECT_EQ(in.shapes[0].spheres.size(), 229u);
}

TEST(RenderHdf5, ContactCountsFromTheFileMatchTheLibrarysDetection) {
  const RunFolder r = make_run_folder("counts");
  const StateInput from_file = read_state_input(r.snapshot.string(), {});
  ASSERT_TRUE(from_file.contacts_in_file);
  const StateInput from_text = read_state_input(r.states.string(), {anchor_clump, {}});
  ASSERT_FALSE(from_text.contacts_in_file);
  const std::vector<int> a = contact_counts(from_file), b = contact_counts(from_text);
  EXPECT_EQ(a, b);
  // Brute force: a body pair touches if any two of their spheres overlap (minimum image).
  const SystemState& s = from_text.state;
  std::vector<int> brute(s.bodies.size(), 0);
  const SphereList& sp = s.shapes[0].spheres;
  for (std::size_t i = 0; i < s.bodies.size(); ++i)
    for (std::size_t j = i + 1; j < s.bodies.size(); ++j) {
      Vec3 d = s.bodies.position[i] - s.bodies.position[j];
      for (int k = 0; k < 3; ++k) d[k] -= s.box.length[k] * std::round(d[k] / s.box.length[k]);
      if (d.norm() > 2 * s.shapes[0].bounding_radius) continue;
      const Mat3 ri = s.bodies.orientation[i].toRotationMatrix(), rj = s.bodies.orientation[j].toRotationMatrix();
      bool touch = false;
      for (const Sphere& x : sp)
        for (const Sphere& y : sp)
          if (!touch && (d + ri * x.centre - rj * y.centre).norm() < x.radius + y.radius) touch = true;
      if (touch) ++brute[i], ++brute[j];
    }
  EXPECT_EQ(a, brute);
  EXPECT_GT(*std::max_element(a.begin(), a.end()), 3);
}

TEST(RenderHdf5, SnapshotCheckpointAndTextRenderTheSameBytes) {
  const RunFolder r = make_run_folder("bytes");
  const std::string common = " --size 320 --supersample 2 -q";
  for (const std::string colour : {"orientation", "contacts"}) {
    const std::string style = common + " --colour-by " + colour;
    const fs::path a = r.dir / ("snapshot_" + colour + ".png"), b = r.dir / ("text_" + colour + ".png"),
                   c = r.dir / ("checkpoint_" + colour + ".png");
    CommandRun run = render("packing " + r.snapshot.string() + style + " -o " + a.string(), r.dir);
    ASSERT_EQ(run.status, 0) << run.err;
    run = render("packing " + r.states.string() + " --clump " + anchor_clump + style + " -o " + b.string(), r.dir);
    ASSERT_EQ(run.status, 0) << run.err;
    run = render("packing " + r.checkpoint.string() + style + " -o " + c.string(), r.dir);
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string png = slurp(a);
    EXPECT_GT(png.size(), 10000u);
    EXPECT_EQ(png, slurp(b)) << colour << ": snapshot and text states differ";
    EXPECT_EQ(png, slurp(c)) << colour << ": snapshot and checkpoint differ";
  }
  // Superball meshes need s, which the snapshot path takes from the checkpoint's case.
  const CommandRun run = render("packing " + r.snapshot.string() + common + " --draw superballs -o " +
                             (r.dir / "meshes.png").string(),
                         r.dir);
  EXPECT_EQ(run.status, 0) << run.err;
}

// A snapshot that carries its shapes in the checkpoint's layout (`shapes/properties`,
// `shapes/spheres_<k>`; the layout proposed for snapshots) needs no run folder: written here by
// hand, away from any checkpoint, with two shapes (a bidisperse mixture).
TEST(RenderHdf5, SnapshotWithItsShapesNeedsNoRunFolder) {
  const fs::path dir = scratch("with_shapes");
  const SystemState s = anchor_state();
  const fs::path file = dir / "snapshot_000000000000.h5";
  {
    Hdf5File f(file.string(), Hdf5File::Mode::create);
    f.set_attribute("format", std::string("superdem-snapshot"));
    f.set_attribute("format_version", std::int64_t{1});
    f.set_attribute("step", std::int64_t{0});
    f.set_attribute("time", 0.0);
    f.create_group("bodies");
    std::vector<std::int64_t> id;
    std::vector<std::int32_t> shape;
    std::vector<double> x, q, v;
    for (std::size_t k = 0; k < s.bodies.size(); ++k) {
      id.push_back(s.bodies.id[k]);
      shape.push_back(k % 2 == 0 ? 0 : 1);
      x.insert(x.end(), {s.bodies.position[k].x(), s.bodies.position[k].y(), s.bodies.position[k].z()});
      const Quat& o = s.bodies.orientation[k];
      q.insert(q.end(), {o.w(), o.x(), o.y(), o.z()});
      v.insert(v.end(), {0.0, 0.0, 0.0});
    }
    f.write("bodies/id", id);
    f.write("bodies/shape", shape);
    f.write("bodies/position", x, 3);
    f.write("bodies/orientation", q, 4);
    f.write("bodies/velocity", v, 3);
    f.write("box", std::vector<double>{0, 0, 0, s.box.length.x(), s.box.length.y(), s.box.length.z(), 0});
    f.create_group("shapes");
    const Shape& sh = s.shapes[0];
    const std::string m = fmt::format("{:.17g}", sh.mass()), i = fmt::format("{:.17g}", sh.inertia().x());
    f.write_string("shapes/properties",
                   fmt::format(R"([{{"name": "big", "mass": "{}", "principal_moments": ["{}", "{}", "{}"]}},)"
                               R"( {{"name": "small", "mass": "{}", "principal_moments": ["{}", "{}", "{}"]}}])",
                               m, i, i, i, m, i, i, i));
    std::vector<double> big, small;
    for (const Sphere& sp : sh.spheres) {
      big.insert(big.end(), {sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius});
      small.insert(small.end(), {0.8 * sp.centre.x(), 0.8 * sp.centre.y(), 0.8 * sp.centre.z(), 0.8 * sp.radius});
    }
    f.write("shapes/spheres_0", big, 4);
    f.write("shapes/spheres_1", small, 4);
  }
  const Snapshot snap = read_snapshot(file.string());
  ASSERT_EQ(snap.shapes.size(), 2u);
  EXPECT_EQ(snap.shapes[1].name, "small");
  EXPECT_DOUBLE_EQ(snap.shapes[1].spheres[3].radius, 0.8 * s.shapes[0].spheres[3].radius);
  const StateInput in = read_state_input(file.string(), {});
  EXPECT_EQ(in.shapes_source, "the snapshot");
  EXPECT_EQ(packing_of(in).bodies[1].species, 1);  // species = shape index
  const CommandRun run = render("packing " + file.string() + " --colour-by species --size 200 -q -o " +
                                    (dir / "mixture.png").string(),
                                dir);
  EXPECT_EQ(run.status, 0) << run.err;
  // Superball meshes need s, which such a file does not state: the error says how to give it.
  const CommandRun meshes = render("packing " + file.string() + " --draw superballs --size 200 -q -o " +
                                       (dir / "never.png").string(),
                                   dir);
  EXPECT_EQ(meshes.status, 2);
  EXPECT_NE(meshes.err.find("--s"), std::string::npos) << meshes.err;
  const CommandRun with_s = render("packing " + file.string() + " --draw superballs --s 6 --size 200 -q -o " +
                                       (dir / "meshes.png").string(),
                                   dir);
  EXPECT_EQ(with_s.status, 0) << with_s.err;
}

/// One line on stderr, exit 2, no image.
void expect_one_line_error(const std::string& args, const std::string& needle, const fs::path& dir) {
  const fs::path out = dir / "never.png";
  const CommandRun run = render(args + " -o " + out.string(), dir);
  EXPECT_EQ(run.status, 2) << args << "\n" << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_NE(run.err.find(needle), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderHdf5, DamagedOrMissingFilesGiveOneLineAndExitTwo) {
  const RunFolder r = make_run_folder("damaged");
  const fs::path dir = r.dir;
  const std::string missing = (dir / "snapshots" / "snapshot_000000000099.h5").string();
  expect_one_line_error("packing " + missing, missing + ": no such input file", dir);
  expect_one_line_error("structure " + missing + " --kind face-face", missing + ": no such input file", dir);

  // Truncated to half its length.
  const std::string bytes = slurp(r.snapshot);
  const fs::path truncated = dir / "truncated.h5";
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_one_line_error("packing " + truncated.string(), truncated.string(), dir);

  // Its first bytes overwritten (the HDF5 superblock).
  std::string smashed = bytes;
  std::fill(smashed.begin(), smashed.begin() + 64, 'x');
  const fs::path garbage = dir / "garbage.h5";
  std::ofstream(garbage, std::ios::binary) << smashed;
  expect_one_line_error("packing " + garbage.string(), garbage.string() + ": not a readable HDF5 file", dir);

  // A well-formed HDF5 file without the orientations.
  const fs::path partial = dir / "no_orientation.h5";
  {
    Hdf5File f(partial.string(), Hdf5File::Mode::create);
    f.set_attribute("format", std::string("superdem-snapshot"));
    f.set_attribute("format_version", std::int64_t{1});
    f.set_attribute("step", std::int64_t{0});
    f.set_attribute("time", 0.0);
    f.create_group("bodies");
    f.write("bodies/id", std::vector<std::int64_t>{1});
    f.write("bodies/shape", std::vector<std::int32_t>{0});
    f.write("bodies/position", std::vector<double>{0, 0, 0}, 3);
    f.write("bodies/velocity", std::vector<double>{0, 0, 0}, 3);
    f.write("box", std::vector<double>{0, 0, 0, 10, 10, 10, 0});
  }
  expect_one_line_error("packing " + partial.string(), "bodies/orientation: missing dataset", dir);

  // A snapshot outside a run folder: no shapes anywhere, and none given.
  const fs::path alone = scratch("alone") / "snapshot.h5";
  fs::copy_file(r.snapshot, alone);
  expect_one_line_error("packing " + alone.string(), "give the bodies' clump file with --clump", dir);
  // ... with --clump it renders.
  const CommandRun ok = render("packing " + alone.string() + " --clump " + anchor_clump + " --size 64 -q -o " +
                            (dir / "alone.png").string(),
                        dir);
  EXPECT_EQ(ok.status, 0) << ok.err;

  // A damaged checkpoint (one byte of its data flipped) is refused by its checksum.
  std::string cp = slurp(r.checkpoint);
  const std::size_t at = cp.size() - 200;
  cp[at] = static_cast<char>(cp[at] ^ 0x5a);
  const fs::path flipped = dir / "flipped.h5";
  std::ofstream(flipped, std::ios::binary) << cp;
  const CommandRun run = render("packing " + flipped.string() + " -o " + (dir / "never.png").string(), dir);
  EXPECT_EQ(run.status, 2) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

}  // namespace
}  // namespace superdem::render
