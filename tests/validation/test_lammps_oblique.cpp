// The two-clump oblique collision with friction against LAMMPS (tests/data/lammps_oblique:
// deck, data and output). With LAMMPS' lever arm and quaternion scheme the trajectories must
// agree to rounding amplified by the collision; with superdem's defaults (contact-point lever,
// NO_SQUISH) to the size of the lever-arm difference.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "dynamics/simulation.hpp"
#include "io/body_states.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

struct ReferenceRow {
  Vec3 x, v, L;
  Quat q;
  int contacts;
  std::array<std::pair<int, Vec3>, 3> spheres;
};

std::map<std::pair<int, int>, ReferenceRow> read_reference() {
  std::ifstream in(std::string(SUPERDEM_TEST_DATA) + "/lammps_oblique/reference.txt");
  std::map<std::pair<int, int>, ReferenceRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    int step, id;
    ReferenceRow r;
    double qw, qx, qy, qz, wx, wy, wz, lq[4];
    f >> step >> id >> r.x.x() >> r.x.y() >> r.x.z() >> qw >> qx >> qy >> qz >> r.v.x() >> r.v.y() >> r.v.z() >> r.L.x() >>
        r.L.y() >> r.L.z() >> wx >> wy >> wz >> r.contacts >> lq[0] >> lq[1] >> lq[2] >> lq[3];
    r.q = Quat(qw, qx, qy, qz);
    for (auto& s : r.spheres) f >> s.first >> s.second.x() >> s.second.y() >> s.second.z();
    rows[{step, id}] = r;
  }
  return rows;
}

struct Deviation {
  double x = 0, v = 0, L = 0, sphere = 0;
  int contacts_max = 0, contact_mismatches = 0;
};

Deviation compare(LeverArm lever, RotationScheme rotation) {
  const auto reference = read_reference();
  EXPECT_EQ(reference.size(), 2u * 201u);
  Shape s3 = scenes::anchor_clump("superball_s3");
  // LAMMPS builds mass and inertia from its atoms (README of the test data).
  s3.mass_properties.mass = 5.6965835435566614;
  s3.mass_properties.principal_moments = Vec3::Constant(1.9327651889061503);
  SystemState s;
  s.shapes = {s3};
  s.box.lo = Vec3::Constant(-30);
  s.box.length = Vec3::Constant(60);
  for (const BodyStateRecord& b : read_body_states(std::string(SUPERDEM_TEST_DATA) + "/lammps_oblique/initial.txt").bodies)
    s.bodies.add(b.id, 0, b.position, b.orientation, b.velocity, b.angular_velocity * s3.inertia().x());
  SimulationSettings settings;
  settings.dt = 1e-4;
  settings.skin = 0.2;
  settings.contact.mu = 0.5;
  settings.contact.lever_arm = lever;
  settings.rotation = rotation;
  Simulation sim(s, settings);
  Deviation d;
  for (int step = 0; step <= 4000; step += 20) {
    if (step > 0) sim.run(20);
    const Bodies& b = sim.state().bodies;
    const int contacts = static_cast<int>(sim.observe().sphere_contacts);
    for (int k = 0; k < 2; ++k) {
      const ReferenceRow& r = reference.at({step, k + 1});
      Vec3 x = b.position[k];  // no wraps happen: the bodies stay near the origin
      d.x = std::max(d.x, (x - r.x).norm());
      d.v = std::max(d.v, (b.velocity[k] - r.v).norm());
      d.L = std::max(d.L, (b.angular_momentum[k] - r.L).norm());
      for (const auto& [index, position] : r.spheres) {
        const Vec3 mine = x + b.orientation[k] * s3.spheres[index].centre;
        d.sphere = std::max(d.sphere, (mine - position).norm());
      }
      if (k == 0) {
        d.contacts_max = std::max(d.contacts_max, r.contacts);
        if (r.contacts != contacts) ++d.contact_mismatches;
      }
    }
  }
  return d;
}

}  // namespace

TEST(LammpsOblique, SameSchemeMatchesLammpsToRounding) {
  const Deviation d = compare(LeverArm::sphere_radius, RotationScheme::richardson);
  std::printf("vs LAMMPS (its lever arm, Richardson): max |dx| %.2e |dv| %.2e |dL| %.2e sphere %.2e; contacts max %d, "
              "mismatched output steps %d\n",
              d.x, d.v, d.L, d.sphere, d.contacts_max, d.contact_mismatches);
  EXPECT_EQ(d.contacts_max, 7);
  EXPECT_EQ(d.contact_mismatches, 0);
  EXPECT_LT(d.x, 1e-10);
  EXPECT_LT(d.sphere, 1e-10);
  EXPECT_LT(d.v, 1e-9);
  EXPECT_LT(d.L, 1e-9);
}

TEST(LammpsOblique, DefaultSchemeAgreesToTheLeverArmDifference) {
  // The contact-point lever differs from LAMMPS' by half the overlap (about 5e-3 here): the
  // spins after the collision differ at that relative order, no more.
  const Deviation d = compare(LeverArm::contact_point, RotationScheme::no_squish);
  std::printf("vs LAMMPS (superdem defaults): max |dx| %.2e |dv| %.2e |dL| %.2e sphere %.2e; mismatched steps %d\n", d.x,
              d.v, d.L, d.sphere, d.contact_mismatches);
  EXPECT_LT(d.x, 2e-3);
  EXPECT_LT(d.v, 2e-2);
  EXPECT_LT(d.L, 5e-2);
}
