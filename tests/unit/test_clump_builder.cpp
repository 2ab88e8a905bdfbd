// The committed clumps (clumps/*.txt): containment, symmetry and isotropic inertia, the bar of
// counts, file round trips; the builder: s = 2, bit-for-bit reproduction of a committed file,
// option validation and --check.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "geometry/clump_builder.hpp"
#include "geometry/clump_io.hpp"
#include "io/shape_file.hpp"
#include "geometry/clump_report.hpp"
#include "geometry/cube_symmetry.hpp"
#include "geometry/superball.hpp"
#include "geometry/union_volume.hpp"
#include "io/error.hpp"

namespace superdem {
namespace {

const std::filesystem::path clump_dir = std::filesystem::path(SUPERDEM_SOURCE_DIR) / "clumps";

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::filesystem::path> committed_clumps() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(clump_dir)) {
    if (entry.path().extension() == ".txt") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

double number(const ClumpFile& c, const std::string& key) {
  return std::stod(c.metadata.at(key));
}

TEST(CommittedClumps, EverySphereIsInsideItsSuperball) {
  const auto files = committed_clumps();
  ASSERT_GE(files.size(), 11u);
  for (const auto& file : files) {
    const ClumpFile c = read_clump_file(file.string());
    const double s = number(c, "s"), a = number(c, "a");
    EXPECT_EQ(int(number(c, "n_spheres")), int(c.spheres.size())) << file;
    // Independent of the support-function code: sample every sphere's surface (Fibonacci
    // lattice) against the implicit function.
    for (std::size_t i = 0; i < c.spheres.size(); ++i) {
      const Sphere& sp = c.spheres[i];
      double worst = 0.0;
      for (int k = 0; k < 1000; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / 1000, phi = k * 2.399963229728653;
        const Vec3 d(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
        worst = std::max(worst, superball_implicit(sp.centre + sp.radius * d, s, a));
      }
      EXPECT_LE(worst, 1.0 + 1e-12) << file << " sphere " << i;
    }
    EXPECT_TRUE(spheres_outside(c.spheres, s, a).empty()) << file;
  }
}

TEST(CommittedClumps, SymmetricOnesHaveDiagonalIsotropicInertia) {
  for (const auto& file : committed_clumps()) {
    if (file.stem() == "s2star") continue;
    const ClumpFile c = read_clump_file(file.string());
    EXPECT_TRUE(is_cube_symmetric(c.spheres)) << file;
    // The sphere set's own second moments (each sphere a point mass plus its 2/5 m r² term):
    // diagonal and isotropic iff the set has the cube symmetry.
    Mat3 tensor = Mat3::Zero();
    for (const Sphere& sp : c.spheres) {
      const double m = sp.radius * sp.radius * sp.radius;
      tensor += m * ((sp.centre.squaredNorm() + 0.4 * sp.radius * sp.radius) * Mat3::Identity() -
                     sp.centre * sp.centre.transpose());
    }
    const double scale = tensor.trace() / 3.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(tensor(i, j) / scale, i == j ? 1.0 : 0.0, 1e-10) << file;
    }
  }
}

TEST(CommittedClumps, UnionInertiaIsDiagonalAndIsotropic) {
  // The union integrated over all of space (not the chamber shortcut) for one cheap clump.
  const ClumpFile c = read_clump_file((clump_dir / "s3_f0.95.txt").string());
  const UnionMoments u = union_moments(c.spheres);
  EXPECT_LT(u.centroid.norm(), 1e-10);
  const double scale = u.inertia.trace() / 3.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(u.inertia(i, j) / scale, i == j ? 1.0 : 0.0, 1e-10);
  }
  EXPECT_NEAR(u.volume / superball_volume(3.0), number(c, "fill"), 1e-10);
}

struct Bar {
  const char* file;
  double s, fill;
  int at_most;
};

TEST(CommittedClumps, MeetTheBar) {
  const std::vector<Bar> bar{{"s2.5_f0.9866", 2.5, 0.9866, 29}, {"s2.5_f0.95", 2.5, 0.95, 9},
                             {"s3_f0.976", 3.0, 0.9760, 37},    {"s3_f0.95", 3.0, 0.95, 17},
                             {"s4.5_f0.9674", 4.5, 0.9674, 61}, {"s4.5_f0.95", 4.5, 0.95, 41},
                             {"s6_f0.9633", 6.0, 0.9633, 89},   {"s6_f0.95", 6.0, 0.95, 61}};
  for (const Bar& b : bar) {
    const ClumpFile c = read_clump_file((clump_dir / (std::string(b.file) + ".txt")).string());
    EXPECT_EQ(number(c, "s"), b.s) << b.file;
    EXPECT_LE(int(c.spheres.size()), b.at_most) << b.file;
    EXPECT_TRUE(is_cube_symmetric(c.spheres)) << b.file;
    // Recompute the fill from the spheres (chamber members generate the clump).
    SphereList generators;
    for (const Sphere& sp : c.spheres) {
      if (in_chamber(sp.centre)) generators.push_back(sp);
    }
    const UnionMoments u = symmetric_union_moments(generators);
    const double fill = u.volume / superball_volume(b.s);
    EXPECT_GE(fill - u.volume_error / superball_volume(b.s), b.fill) << b.file;
    EXPECT_NEAR(fill, number(c, "fill"), 1e-12) << b.file;
  }
}

TEST(CommittedClumps, FidelityVariants) {
  const ClumpFile two = read_clump_file((clump_dir / "s2star.txt").string());
  EXPECT_EQ(two.spheres.size(), 73u);
  EXPECT_FALSE(is_cube_symmetric(two.spheres));
  const ClumpFile three = read_clump_file((clump_dir / "s3star.txt").string());
  EXPECT_LE(three.spheres.size(), 125u);
  EXPECT_GT(three.spheres.size(), 100u);
  EXPECT_GT(number(three, "fill"),
            number(read_clump_file((clump_dir / "s3_f0.976.txt").string()), "fill"));
  const ClumpFile one = read_clump_file((clump_dir / "s2.txt").string());
  ASSERT_EQ(one.spheres.size(), 1u);
  EXPECT_EQ(number(one, "fill"), 1.0);
}

TEST(ClumpIo, TextRoundTripsExactly) {
  const ClumpFile c = read_clump_file((clump_dir / "s2star.txt").string());
  const ClumpReport report = analyse_clump(c.spheres, 2.0, 1.0, 20);
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() / "superdem-clump-roundtrip.txt";
  write_file(scratch.string(), clump_text(c.spheres, report, "test"));
  const ClumpFile again = read_clump_file(scratch.string());
  ASSERT_EQ(again.spheres.size(), c.spheres.size());
  for (std::size_t i = 0; i < c.spheres.size(); ++i) {
    EXPECT_EQ(again.spheres[i].centre, c.spheres[i].centre);
    EXPECT_EQ(again.spheres[i].radius, c.spheres[i].radius);
  }
  EXPECT_EQ(again.metadata.at("command"), "test");
  EXPECT_EQ(std::stod(again.metadata.at("mass")), superball_volume(2.0));
  write_file(scratch.string(), "# nothing\n1 2 3\n");
  EXPECT_THROW(read_clump_file(scratch.string()), Error);
  std::filesystem::remove(scratch);
}

TEST(ClumpBuilder, SphereIsOneSphereWithFillExactlyOne) {
  ClumpOptions o;
  o.s = 2.0;
  o.target_fill = 1.0;
  const BuiltClump c = build_clump(o);
  ASSERT_EQ(c.spheres.size(), 1u);
  EXPECT_EQ(c.spheres[0].radius, 1.0);
  EXPECT_EQ(c.spheres[0].centre, Vec3::Zero());
  EXPECT_EQ(analyse_clump(c.spheres, 2.0, 1.0, 10).fill, 1.0);
}

TEST(ClumpBuilder, ReproducesACommittedFileBitForBit) {
  const auto out = std::filesystem::temp_directory_path() / "superdem_test_s3_f0.95.txt";
  std::vector<std::string> args{"clump", "--s", "3", "--fill", "0.95", "-o", out.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ASSERT_EQ(clump_command(int(argv.size()), argv.data()), 0);
  EXPECT_EQ(slurp(out), slurp(clump_dir / "s3_f0.95.txt"));
  std::filesystem::remove(out);
}

TEST(ClumpBuilder, SphereCountModeStaysWithinTheCount) {
  ClumpOptions o;
  o.s = 4.5;
  o.max_spheres = 20;
  const BuiltClump c = build_clump(o);
  EXPECT_LE(c.spheres.size(), 20u);
  EXPECT_TRUE(is_cube_symmetric(c.spheres));
  EXPECT_GT(c.fill, 0.85);
}

TEST(ClumpBuilder, RejectsBadOptionsBeforeWork) {
  auto expect_where = [](ClumpOptions o, const std::string& where) {
    try {
      validate(o);
      ADD_FAILURE() << "no error for " << where;
    } catch (const Error& e) {
      EXPECT_EQ(e.where(), where);
    }
  };
  ClumpOptions o;
  o.target_fill = 0.95;
  o.s = 1.5;
  expect_where(o, "--s");
  o.s = 3.0;
  o.target_fill = 1.2;
  expect_where(o, "--fill");
  o.target_fill = 0.0;
  expect_where(o, "--fill");  // neither fill nor count
  o.max_spheres = -3;
  expect_where(o, "--spheres");
  o.max_spheres = 10;
  o.a = -1.0;
  expect_where(o, "--size");
}

TEST(ClumpCheck, ReportsSpheresOutsideByIndex) {
  SphereList spheres{{Vec3::Zero(), 1.0}, {Vec3(0.5, 0.0, 0.0), 0.6}, {Vec3(0.3, 0.3, 0.3), 0.4}};
  const auto outside = spheres_outside(spheres, 3.0, 1.0);
  ASSERT_EQ(outside.size(), 1u);
  EXPECT_EQ(outside[0].index, 1);
  EXPECT_NEAR(outside[0].excess, 0.1, 1e-12);
  const auto file = std::filesystem::temp_directory_path() / "superdem_test_outside.txt";
  write_file(file.string(), "# s = 3\n0 0 0 1\n0.5 0 0 0.6\n");
  std::vector<std::string> args{"clump", "--check", file.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  EXPECT_EQ(clump_command(int(argv.size()), argv.data()), 1);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace superdem
