// Readers, buried-sphere culling, meshes, colours and the command's errors and determinism.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cli.hpp"
#include "colour.hpp"
#include "io/error.hpp"
#include "scene.hpp"
#include "superball_mesh.hpp"
#include "visibility.hpp"

namespace superdem::render {
namespace {

namespace fs = std::filesystem;

/// A fresh directory per test under the system temporary directory.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("superdem_render_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

const std::string clump_text = "# test clump\n# s = 4.5\n0 0 0 1\n0.5 0 0 0.6\n-0.5 0 0 0.6\n";
const std::string states_text =
    "# box xlo xhi ylo yhi zlo zhi = 0 6 0 6 0 6\n"
    "1 1 1 1 1 0 0 0 0 0 0 0 0 0\n"
    "2 3 1 1 0.7071067811865476 0.7071067811865476 0 0 0 0 0 0 0 0\n"
    "3 5 3 1 1 0 0 0 0 0 0 0 0 0\n";

/// Runs `body`, which must throw superdem::Error at `where`; returns the message.
template <class F>
std::string error_at(F body, const std::string& where) {
  try {
    body();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error, expected one at " << where;
  return {};
}

TEST(RenderInputs, ReadsClumpAndHeader) {
  const fs::path dir = scratch("clump");
  const ShapeGeometry s = read_clump_file(write(dir / "c.txt", clump_text).string());
  ASSERT_EQ(s.spheres.size(), 3u);
  EXPECT_EQ(s.superball_s, 4.5);
  EXPECT_DOUBLE_EQ(s.spheres[1].radius, 0.6);
  // The anchors' header form, and its `n_spheres = ` line that must not be read as s.
  const ShapeGeometry anchor = read_clump_file(SUPERDEM_ANCHORS "/lammps/clumps/superball_s6.txt");
  EXPECT_EQ(anchor.superball_s, 6.0);
  EXPECT_EQ(anchor.spheres.size(), 229u);
}

TEST(RenderInputs, DamagedFilesNameFileAndLine) {
  const fs::path dir = scratch("damaged");
  const std::string missing = (dir / "none.txt").string();
  error_at([&] { read_clump_file(missing); }, missing);
  const std::string bad_number = write(dir / "a.txt", "# c\n0 0 0 1\n0 0 x 1\n").string();
  EXPECT_NE(error_at([&] { read_clump_file(bad_number); }, bad_number + ":3").find("`x`"),
            std::string::npos);
  const std::string columns = write(dir / "b.txt", "0 0 0 1\n0 0 1\n").string();
  error_at([&] { read_clump_file(columns); }, columns + ":2");
  const ShapeGeometry shape = read_clump_file(write(dir / "c.txt", clump_text).string());
  const std::string quaternion = write(dir / "s.txt",
                                       "# box xlo xhi ylo yhi zlo zhi = 0 6 0 6 0 6\n"
                                       "1 1 1 1 1 0 0 0 0 0 0 0 0 0\n"
                                       "2 1 1 1 0.9 0 0 0 0 0 0 0 0 0\n")
                                     .string();
  EXPECT_NE(
      error_at([&] { read_body_states_file(quaternion, shape); }, quaternion + ":3").find("unit"),
      std::string::npos);
  const std::string short_row = write(dir / "t.txt", "1 1 1 1 1 0 0 0 0 0\n").string();
  error_at([&] { read_body_states_file(short_row, shape); }, short_row + ":1");
  const std::string repeated = write(dir / "u.txt", "1 1 1 1 1 0 0 0\n1 2 2 2 1 0 0 0\n").string();
  error_at([&] { read_body_states_file(repeated, shape); }, repeated + ":2");
}

TEST(RenderInputs, ReadsStatesAndBox) {
  const fs::path dir = scratch("states");
  const ShapeGeometry shape = read_clump_file(write(dir / "c.txt", clump_text).string());
  const Packing p = read_body_states_file(write(dir / "s.txt", states_text).string(), shape);
  ASSERT_EQ(p.bodies.size(), 3u);
  EXPECT_EQ(*p.box_length, Vec3(6, 6, 6));
  EXPECT_NEAR(p.bodies[1].orientation.norm(), 1.0, 1e-15);
  EXPECT_EQ(p.bodies[2].id, 3);
}

TEST(RenderInputs, BuriedSpheresAreThoseInsideTheOthers) {
  SphereList spheres = {
      {Vec3(0, 0, 0), 1.0},     // 0: exposed (big)
      {Vec3(0.2, 0, 0), 0.5},   // 1: inside 0
      {Vec3(1.2, 0, 0), 0.5},   // 2: sticks out of 0
      {Vec3(0, 0, 0), 1.0},     // 3: twin of 0, after it
      {Vec3(0, 0, 0.9), 0.15},  // 4: its top pokes out of 0 (0.9 + 0.15 > 1)
  };
  EXPECT_EQ(exposed_spheres(spheres), (std::vector<int>{0, 2, 4}));
  // A small sphere at the centre of six that together cover its surface.
  SphereList cage = {{Vec3(0, 0, 0), 0.3}};
  for (int a = 0; a < 3; ++a)
    for (const double s : {-1.0, 1.0}) cage.push_back({0.4 * s * Vec3::Unit(a), 0.6});
  EXPECT_EQ(exposed_spheres(cage).front(), 1);
  // The anchor s = 6 clump has no buried sphere (a buried sphere adds no volume, so a
  // volume-filling builder never keeps one); a sphere added deep inside it is found buried.
  ShapeGeometry s6 = read_clump_file(SUPERDEM_ANCHORS "/lammps/clumps/superball_s6.txt");
  EXPECT_EQ(exposed_spheres(s6.spheres).size(), 229u);
  s6.spheres.push_back(
      {Vec3(0.55, 0.55, 0.0), 0.2});  // between the centre sphere and the edge spheres
  std::vector<int> exposed = exposed_spheres(s6.spheres);
  EXPECT_EQ(exposed.size(), 229u);
  EXPECT_NE(exposed.back(), 229);
}

TEST(RenderInputs, SuperballMeshLiesOnTheSurfaceWithGradientNormals) {
  for (const double s : {2.0, 3.0, 6.0}) {
    const Mesh m = superball_mesh(s, 1.5, 12);
    ASSERT_EQ(m.positions.size(), 6u * 13 * 13 * 3);
    for (std::size_t v = 0; v < m.positions.size(); v += 3) {
      const Vec3 p(m.positions[v], m.positions[v + 1], m.positions[v + 2]);
      const Vec3 n(m.normals[v], m.normals[v + 1], m.normals[v + 2]);
      const Vec3 q = p / 1.5;
      const double f = std::pow(std::abs(q.x()), s) + std::pow(std::abs(q.y()), s) +
                       std::pow(std::abs(q.z()), s);
      ASSERT_NEAR(f, 1.0, 1e-5);
      auto g = [s](double x) { return std::copysign(std::pow(std::abs(x), s - 1), x); };
      ASSERT_NEAR(n.dot(Vec3(g(q.x()), g(q.y()), g(q.z())).normalized()), 1.0, 1e-6);
    }
    // Outward winding: every triangle's face normal agrees with its vertices' normals.
    for (std::size_t t = 0; t < m.triangles.size(); t += 3) {
      auto P = [&](int k) {
        const auto i = 3 * m.triangles[t + k];
        return Vec3(m.positions[i], m.positions[i + 1], m.positions[i + 2]);
      };
      const auto i0 = 3 * m.triangles[t];
      const Vec3 face = (P(1) - P(0)).cross(P(2) - P(0));
      ASSERT_GT(face.dot(Vec3(m.normals[i0], m.normals[i0 + 1], m.normals[i0 + 2])), 0.0);
    }
  }
}

TEST(RenderInputs, OrientationColourHasTheCubeSymmetry) {
  const Quat q = Quat(0.9, 0.2, -0.3, 0.25).normalized();
  const Rgb c = orientation_colour(q, Vec3::UnitZ());
  // A quarter turn about a body axis and a swap of two body axes are cube symmetries.
  for (const Quat& g : {Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX())),
                        Quat(Eigen::AngleAxisd(M_PI, Vec3(1, 1, 0).normalized())),
                        Quat(Eigen::AngleAxisd(2 * M_PI / 3, Vec3(1, 1, 1).normalized()))}) {
    const Rgb d = orientation_colour(q * g, Vec3::UnitZ());
    EXPECT_NEAR(c.r, d.r, 1e-6);
    EXPECT_NEAR(c.g, d.g, 1e-6);
    EXPECT_NEAR(c.b, d.b, 1e-6);
  }
  const Rgb other =
      orientation_colour(Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())) * q, Vec3::UnitZ());
  EXPECT_GT(std::abs(other.r - c.r) + std::abs(other.g - c.g) + std::abs(other.b - c.b), 0.01);
}

int run(std::vector<std::string> args) {
  args.insert(args.begin(), "superdem-render");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  return run_render_command(static_cast<int>(argv.size()), argv.data());
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RenderCommand, SameInputGivesTheSamePngBytes) {
  const fs::path dir = scratch("same");
  const std::string clump = write(dir / "c.txt", clump_text).string();
  const std::string states = write(dir / "s.txt", states_text).string();
  for (const char* colour_by : {"orientation", "body"}) {
    ASSERT_EQ(run({"packing", states, "--clump", clump, "--colour-by", colour_by, "-o",
                   (dir / "a.png").string(), "--size", "160", "120", "--supersample", "2", "-q"}),
              0);
    ASSERT_EQ(run({"packing", states, "--clump", clump, "--colour-by", colour_by, "-o",
                   (dir / "b.png").string(), "--size", "160", "120", "--supersample", "2", "-q"}),
              0);
    EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "b.png"));
  }
  // A JSON scene file sets the same options.
  write(dir / "scene.json", "{\"clump\": \"" + clump +
                                "\", \"size\": [160, 120], \"supersample\": 2, "
                                "\"colour-by\": \"body\", \"quiet\": true}");
  ASSERT_EQ(run({"packing", states, "--scene", (dir / "scene.json").string(), "-o",
                 (dir / "c.png").string()}),
            0);
  EXPECT_EQ(slurp(dir / "a.png"), slurp(dir / "c.png"));
}

TEST(RenderCommand, DamagedInputExitsTwoAndLeavesNoImage) {
  const fs::path dir = scratch("errors");
  const std::string clump = write(dir / "c.txt", clump_text).string();
  const std::string bad = write(dir / "s.txt",
                                "# box xlo xhi ylo yhi zlo zhi = 0 6 0 6 0 6\n"
                                "1 1 1 1 1 0 0 0 0 0 0 0 0 0\n"
                                "2 1 1 1 1 0 0 0 0 0 0 0 0\n")
                              .string();
  const fs::path out = dir / "out.png";
  EXPECT_EQ(run({"packing", bad, "--clump", clump, "-o", out.string(), "-q"}), 2);
  EXPECT_EQ(run({"packing", (dir / "missing.txt").string(), "--clump", clump, "-o", out.string()}),
            2);
  write(dir / "scene.json", "{\"colour_by\": \"body\"}");  // a misspelt key
  EXPECT_EQ(run({"packing", bad, "--clump", clump, "--scene", (dir / "scene.json").string(), "-o",
                 out.string()}),
            2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()),
            3);  // c, s, scene

  // The real process: exit status 2 and one line on stderr naming file:line.
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = std::string(SUPERDEM_RENDER_BINARY) + " packing " + bad + " --clump " +
                          clump + " -o " + out.string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string message = slurp(err);
  EXPECT_NE(message.find(bad + ":3: expected 14 columns"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace superdem::render
