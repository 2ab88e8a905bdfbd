// The structure finder (structure.hpp) on constructed configurations whose answer is known:
// clumps of the study's s = 6 shape (229 spheres) placed face to face, edge to face and in
// chains, each pair set to a small overlap by bisection on the sphere geometry.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/checkpoint.hpp"
#include "io/error.hpp"
#include "io/snapshot.hpp"
#include "measure/body_contacts.hpp"
#include "measure/contact_topology.hpp"
#include "scene.hpp"
#include "structure.hpp"

namespace superdem::render {
namespace {

namespace fs = std::filesystem;

const std::string clump_file = SUPERDEM_SOURCE_DIR "/clumps/s6_f0.9633.txt";

Shape s6_shape() {
  const ShapeGeometry g = read_clump_file(clump_file);
  return make_shape("s6", g.spheres, superball_volume(6.0), Vec3::Zero(),
                    Mat3(Vec3::Constant(superball_principal_moment(6.0)).asDiagonal()), clump_file);
}

Quat about(const Vec3& axis, double degrees) {
  return Quat(Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, axis.normalized()));
}

/// Largest sphere overlap between body a at the origin and body b at d * n.
double max_overlap(const Shape& s, const Quat& qa, const Quat& qb, const Vec3& n, double d) {
  const Mat3 ra = qa.toRotationMatrix(), rb = qb.toRotationMatrix();
  double worst = -INFINITY;
  for (const Sphere& x : s.spheres)
    for (const Sphere& y : s.spheres)
      worst = std::max(worst, x.radius + y.radius - (ra * x.centre - d * n - rb * y.centre).norm());
  return worst;
}

/// The centre distance at which the largest overlap is `overlap` (bisection; the overlap falls
/// as the bodies part).
double touching_distance(const Shape& s, const Quat& qa, const Quat& qb, const Vec3& n, double overlap = 2e-3) {
  double lo = 1.0, hi = 4.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (max_overlap(s, qa, qb, n, mid) > overlap ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Built {
  SystemState state;
  BodyContacts contacts;
  ContactTopology topology;
};

Built measure(SystemState s) {
  Simulation sim(std::move(s), SimulationSettings{});
  Built b;
  b.contacts = group_body_contacts(sim.contacts());
  b.state = sim.state();
  b.topology = contact_topology(b.state, b.contacts);
  return b;
}

SystemState empty_state(const Vec3& box) {
  SystemState s;
  s.shapes.push_back(s6_shape());
  s.box.lo = Vec3::Zero();
  s.box.length = box;
  return s;
}

std::vector<std::int64_t> ids_of(const Built& b, const StructureChoice& c) {
  std::vector<std::int64_t> ids;
  for (int slot : c.bodies) ids.push_back(b.state.bodies.id[slot]);
  return ids;
}

TEST(RenderStructure, CubeDisorientationIsTheTwistModuloTheCube) {
  const Quat q = about(Vec3(0.3, -0.2, 0.9), 37.0);
  EXPECT_NEAR(cube_disorientation_deg(q, q * about(Vec3::UnitX(), 12.0)), 12.0, 1e-9);
  EXPECT_NEAR(cube_disorientation_deg(q, q * about(Vec3::UnitZ(), 90.0)), 0.0, 1e-6);  // a cube symmetry
  EXPECT_NEAR(cube_disorientation_deg(q, q * about(Vec3::UnitY(), 80.0)), 10.0, 1e-9);
  EXPECT_NEAR(cube_disorientation_deg(q, about(Vec3(1, 0, 0), 0.0) * q), 0.0, 1e-6);
}

// Five face-face pairs, the second body twisted about the contact normal by 0, 2, 4, 6 and 30
// degrees, all at the same centre distance: the separation term ties, the median twist is 4
// degrees, so the 4-degree pair is the most typical.
TEST(RenderStructure, MostTypicalFaceFacePairIsTheMedianTwist) {
  const Shape shape = s6_shape();
  const std::vector<double> twists = {0, 2, 4, 6, 30};
  double d = INFINITY;
  for (double t : twists)
    d = std::min(d, touching_distance(shape, Quat::Identity(), about(Vec3::UnitX(), t), Vec3::UnitX()));
  SystemState s = empty_state(Vec3(12, 50, 12));
  for (std::size_t k = 0; k < twists.size(); ++k) {
    const Vec3 base(3.0, 5.0 + 9.0 * k, 6.0);
    s.bodies.add(static_cast<std::int64_t>(10 * k + 1), 0, base, Quat::Identity(), Vec3::Zero(), Vec3::Zero());
    s.bodies.add(static_cast<std::int64_t>(10 * k + 2), 0, base + d * Vec3::UnitX(), about(Vec3::UnitX(), twists[k]),
                 Vec3::Zero(), Vec3::Zero());
  }
  const Built b = measure(s);
  ASSERT_EQ(b.contacts.pairs.size(), 5u);
  EXPECT_EQ(b.topology.count(ContactTopologyClass::face_face), 5);
  const StructureChoice c = find_structure(b.state, b.contacts, b.topology, StructureKind::face_face);
  EXPECT_EQ(ids_of(b, c), (std::vector<std::int64_t>{21, 22}));
  EXPECT_NEAR(c.disorientation_deg, 4.0, 1e-9);
  EXPECT_NEAR(c.median_disorientation_deg, 4.0, 1e-9);
  EXPECT_NEAR(c.disorientation_iqr_deg, 4.0, 1e-9);
  EXPECT_NEAR(c.separation, d, 1e-12);
  EXPECT_EQ(c.candidates, 5);
  // The class peak is the bin holding d (all five are in it), at its centre.
  EXPECT_NEAR(c.peak_r, (std::floor(d / 0.05) + 0.5) * 0.05, 1e-9);
}

// One aligned face-face pair and one edge-face pair (the second cube turned 45 degrees about z,
// its edge on the first cube's +x face), far apart: each kind finds its own pair, and there is
// no face-face-face chain.
TEST(RenderStructure, FindsTheEdgeFaceAndTheFaceFacePair) {
  const Shape shape = s6_shape();
  const Quat edge = about(Vec3::UnitZ(), 45.0);
  const double d_ff = touching_distance(shape, Quat::Identity(), Quat::Identity(), Vec3::UnitX());
  const double d_ef = touching_distance(shape, Quat::Identity(), edge, Vec3::UnitX());
  EXPECT_GT(d_ef, d_ff + 0.2);  // the edge reaches about 1.26 a, the face 1 a
  SystemState s = empty_state(Vec3(12, 12, 20));
  s.bodies.add(1, 0, Vec3(3, 6, 4), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(2, 0, Vec3(3 + d_ff, 6, 4), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(3, 0, Vec3(3, 6, 13), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(4, 0, Vec3(3 + d_ef, 6, 13), edge, Vec3::Zero(), Vec3::Zero());
  const Built b = measure(s);
  ASSERT_EQ(b.contacts.pairs.size(), 2u);
  const StructureChoice ff = find_structure(b.state, b.contacts, b.topology, StructureKind::face_face);
  EXPECT_EQ(ids_of(b, ff), (std::vector<std::int64_t>{1, 2}));
  EXPECT_NEAR(ff.separation, d_ff, 1e-12);
  const StructureChoice ef = find_structure(b.state, b.contacts, b.topology, StructureKind::edge_face);
  EXPECT_EQ(ids_of(b, ef), (std::vector<std::int64_t>{3, 4}));
  EXPECT_NEAR(ef.separation, d_ef, 1e-12);
  EXPECT_NEAR(ef.disorientation_deg, 45.0, 1e-9);
  ASSERT_EQ(ef.normals.size(), 1u);
  EXPECT_GT(std::abs(ef.normals[0].x()), 0.99);
  try {
    find_structure(b.state, b.contacts, b.topology, StructureKind::face_face_face);
    ADD_FAILURE() << "a chain was found where there is none";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no face-face-face chain"), std::string::npos) << e.what();
  }
}

// A straight chain of three aligned cubes along x, and one more face-face pair: the chain is
// the only face-face-face candidate, listed (outer, middle, outer), across the periodic boundary.
TEST(RenderStructure, FindsTheFaceFaceFaceChainAcrossTheBoundary) {
  const Shape shape = s6_shape();
  const double d = touching_distance(shape, Quat::Identity(), Quat::Identity(), Vec3::UnitX());
  SystemState s = empty_state(Vec3(12, 12, 12));
  s.bodies.add(7, 0, Vec3(11.5, 3, 3), Quat::Identity(), Vec3::Zero(), Vec3::Zero());  // the middle
  s.bodies.add(5, 0, Vec3(11.5 - d, 3, 3), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(9, 0, Vec3(11.5 + d - 12, 3, 3), Quat::Identity(), Vec3::Zero(), Vec3::Zero());  // wrapped
  s.bodies.add(1, 0, Vec3(3, 8, 8), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(2, 0, Vec3(3, 8, 8 + d), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  const Built b = measure(s);
  ASSERT_EQ(b.contacts.pairs.size(), 3u);
  const StructureChoice c = find_structure(b.state, b.contacts, b.topology, StructureKind::face_face_face);
  const std::vector<std::int64_t> ids = ids_of(b, c);
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[1], 7);
  EXPECT_EQ(std::min(ids[0], ids[2]), 5);
  EXPECT_EQ(std::max(ids[0], ids[2]), 9);
  EXPECT_NEAR(c.separation, 2 * d, 1e-9);
  EXPECT_EQ(c.candidates, 1);
  // Positions unwrapped: the outer bodies 2 d apart on a straight line through the middle one.
  EXPECT_NEAR((c.positions[2] - c.positions[0]).norm(), 2 * d, 1e-9);
  EXPECT_NEAR((c.positions[0] + c.positions[2] - 2 * c.positions[1]).norm(), 0.0, 1e-9);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The command on a snapshot of the edge-face configuration: the image and its report, which
// names the pair; asking for a class that is absent is one error line and exit 2.
TEST(RenderStructure, CommandWritesImageAndReport) {
  const Shape shape = s6_shape();
  const Quat edge = about(Vec3::UnitZ(), 45.0);
  const double d_ef = touching_distance(shape, Quat::Identity(), edge, Vec3::UnitX());
  SystemState s = empty_state(Vec3(12, 12, 12));
  s.bodies.add(3, 0, Vec3(4, 6, 6), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(4, 0, Vec3(4 + d_ef, 6, 6), edge, Vec3::Zero(), Vec3::Zero());
  const fs::path dir = fs::temp_directory_path() / "superdem_render_structure_cmd";
  fs::remove_all(dir);
  const SystemState snap = Simulation(s, SimulationSettings{}).snapshot();
  const std::string file = (dir / "snapshots" / write_snapshot((dir / "snapshots").string(), snap, false).file).string();
  fs::create_directories(dir / "checkpoints");
  CheckpointInfo info{"test", R"({"shapes": [{"name": "s6", "s": 6.0, "size": 1.0}]})", "0", "{}"};
  write_checkpoint((dir / "checkpoints" / "checkpoint_000000000000.h5").string(), snap, info);
  const fs::path png = dir / "ef.png", err = dir / "err.txt";
  auto run = [&](const std::string& kind) {
    const std::string cmd = std::string(SUPERDEM_RENDER_BINARY) + " structure " + file + " --kind " + kind +
                            " --size 200 --supersample 1 -q -o " + png.string() + " 2> " + err.string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  ASSERT_EQ(run("edge-face"), 0) << slurp(err);
  EXPECT_TRUE(fs::exists(png));
  const nlohmann::json report = nlohmann::json::parse(slurp(dir / "ef.json"));
  EXPECT_EQ(report["kind"], "edge-face");
  EXPECT_EQ(report["body_ids"], (std::vector<std::int64_t>{3, 4}));
  EXPECT_NEAR(report["separation"].get<double>(), d_ef, 1e-9);
  fs::remove(png);
  EXPECT_EQ(run("face-face"), 2);
  const std::string message = slurp(err);
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_NE(message.find("no face-face contact"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(png));
}

}  // namespace
}  // namespace superdem::render
