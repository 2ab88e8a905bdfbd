// The distributed engine against the serial Simulation, run in the same process on every rank.
// The claim under test (docs/parallel.md): the trajectory, with every tangential spring, is
// bitwise identical to the serial one on any number of ranks; global sums agree to rounding
// (bitwise on one rank) and are identical on every rank. Run by ctest on 1, 2 and 4 ranks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "boundary/periodic.hpp"
#include "mpi_support.hpp"

using namespace superdem;
using namespace superdem::mpi_test;

namespace {

SimulationSettings frictional(double dt = 1e-4) {
  SimulationSettings s;
  s.dt = dt;
  s.skin = 0.02;
  s.contact.mu = 0.5;
  return s;
}

/// Sum of |m v| over bodies: the scale of momentum rounding.
double momentum_scale(const SystemState& s) {
  double total = 0;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) total += s.shapes[s.bodies.shape[b]].mass() * s.bodies.velocity[b].norm();
  return total;
}

}  // namespace

// A dense frictional packing of 512 s = 3 clumps (69 spheres each) given a uniform drift
// (20, 14, 8): the packing slides through the periodic box as a whole, so its contacts (and
// their tangential springs) persist while their bodies cross rank and periodic boundaries and
// migrate; the list is rebuilt every few steps.
TEST(Distributed, DriftingDensePackingMatchesSerialBitForBit) {
  // Shifted so that bodies sit on the periodic faces (the file's packing leaves 0.77 a there).
  const SystemState start = anchor_state("bodies_s3.dense.txt", "superball_s3", Vec3(20.0, 14.0, 8.0), Vec3(0.7, 0.7, 0.7));
  const SimulationSettings settings = frictional();
  Simulation serial(start, settings);
  DistributedSimulation parallel(start, settings);
  const Observation o0 = parallel.observe();
  const Observation s0 = serial.observe();
  // Owners at the start, to count migrations of bodies in contact.
  std::vector<int> first_owner;
  {
    SystemState wrapped = start;
    wrap_into_box(wrapped.box, wrapped.bodies);
    for (const Vec3& x : wrapped.bodies.position) first_owner.push_back(parallel.decomposition().owner_of(wrapped.box, x));
  }
  for (int segment = 0; segment < 2; ++segment) {
    serial.run(200);
    parallel.run(200);
    const SystemState got = parallel.snapshot();
    const SystemState want = serial.snapshot();
    ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(want))) << "segment " << segment;
    if (segment == 1) expect_same_state(got, want);
  }
  const SystemState final_state = parallel.snapshot();
  const Observation o1 = parallel.observe();
  const Observation s1 = serial.observe();
  const std::vector<ContactRecord> got_contacts = parallel.contacts();
  const std::vector<ContactRecord> want_contacts = serial.contacts();
  const std::int64_t migrated = sum_over_ranks(parallel.counters().migrated);
  const std::int64_t ghosts = sum_over_ranks(static_cast<std::int64_t>(parallel.ghost_count()));
  ASSERT_TRUE(same_on_every_rank(state_hash(final_state)));
  ASSERT_TRUE(same_on_every_rank(contacts_hash(got_contacts)));
  ASSERT_TRUE(same_on_every_rank(fnv(&o1, sizeof(double) * 2) ^ fnv(o1.momentum.data(), 24) ^ fnv(&o1.pressure, 8)));

  // Every contact, with its forces, bitwise as the serial engine computes it, in its order.
  EXPECT_EQ(contacts_hash(got_contacts), contacts_hash(want_contacts));
  EXPECT_EQ(got_contacts.size(), want_contacts.size());

  // Global sums: bitwise on one rank, to rounding on several.
  const double tol = ranks() == 1 ? 0.0 : 1e-12;
  EXPECT_EQ(o1.sphere_contacts, s1.sphere_contacts);
  EXPECT_EQ(o1.body_contacts, s1.body_contacts);
  EXPECT_NEAR(o1.kinetic.total(), s1.kinetic.total(), tol * s1.kinetic.total());
  EXPECT_NEAR(o1.elastic_energy, s1.elastic_energy, tol * s1.elastic_energy);
  EXPECT_NEAR(o1.pressure, s1.pressure, tol * std::abs(s1.pressure));
  if (ranks() == 1) {
    EXPECT_TRUE(same_bits(o1.pressure, s1.pressure));
    EXPECT_TRUE(same_bits(o1.kinetic.total(), s1.kinetic.total()));
    EXPECT_TRUE(same_bits(o0.elastic_energy, s0.elastic_energy));
  }

  // Momentum is conserved (pairwise equal and opposite forces; no walls, no drag).
  const double scale = momentum_scale(start);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(o1.momentum(a), o0.momentum(a), 1e-13 * scale) << "axis " << a;

  // The test means something only if bodies in contact crossed boundaries.
  EXPECT_EQ(final_state.bodies.size(), start.bodies.size());
  std::set<std::int64_t> ids(final_state.bodies.id.begin(), final_state.bodies.id.end());
  EXPECT_EQ(ids.size(), start.bodies.size());
  int wrapped = 0, moved_in_contact = 0, cross_rank_springs = 0;
  std::set<std::int64_t> touching;
  for (const ContactSpring& c : final_state.contact_history) {
    touching.insert(c.body_i);
    touching.insert(c.body_j);
  }
  for (std::size_t b = 0; b < final_state.bodies.size(); ++b) {
    if (final_state.bodies.image[b] != Eigen::Vector3i::Zero()) ++wrapped;
    const int owner = parallel.decomposition().owner_of(final_state.box, final_state.bodies.position[b]);
    if (owner != first_owner[b] && touching.count(final_state.bodies.id[b])) ++moved_in_contact;
  }
  for (const ContactSpring& c : final_state.contact_history) {
    const auto slot = [&](std::int64_t id) {
      return std::lower_bound(final_state.bodies.id.begin(), final_state.bodies.id.end(), id) - final_state.bodies.id.begin();
    };
    const int oi = parallel.decomposition().owner_of(final_state.box, final_state.bodies.position[slot(c.body_i)]);
    const int oj = parallel.decomposition().owner_of(final_state.box, final_state.bodies.position[slot(c.body_j)]);
    if (oi != oj && c.spring.norm() > 0) ++cross_rank_springs;
  }
  EXPECT_GT(wrapped, 20);  // crossed the periodic boundary
  EXPECT_GT(final_state.contact_history.size(), 1000u);
  if (ranks() > 1) {
    EXPECT_GT(migrated, 20);
    EXPECT_GT(moved_in_contact, 20);
    EXPECT_GT(cross_rank_springs, 100);
    EXPECT_GT(ghosts, 0);
  }
  if (rank() == 0)
    std::printf("ranks %d, grid %dx%dx%d: %lld migrations, %lld ghosts, %d wrapped bodies, %d bodies changed rank in "
                "contact, %d springs across ranks, %zu springs, %lld rebuilds\n",
                ranks(), parallel.decomposition().grid()[0], parallel.decomposition().grid()[1],
                parallel.decomposition().grid()[2], static_cast<long long>(migrated), static_cast<long long>(ghosts),
                wrapped, moved_in_contact, cross_rank_springs, final_state.contact_history.size(),
                static_cast<long long>(parallel.counters().rebuilds));
}

// The same drifting packing on a chain of sub-domains along z (grid 1 x 1 x ranks): on 4 ranks
// a rank's neighbours are not all the other ranks, so the rebuild vote and the lost-body check
// take their collectives (on 2 ranks they travel in the neighbour messages). Between rebuilds
// only the ghosts the list refers to are refreshed; a stale one would change the bits.
TEST(Distributed, ChainOfSubDomainsVotesByCollectiveAndMatchesSerial) {
  const SystemState start = anchor_state("bodies_s3.dense.txt", "superball_s3", Vec3(20.0, 14.0, 8.0), Vec3(0.7, 0.7, 0.7));
  const SimulationSettings settings = frictional();
  Simulation serial(start, settings);
  DistributedSimulation parallel(start, settings, MPI_COMM_WORLD, {1, 1, ranks()});
  if (ranks() == 4) {
    EXPECT_EQ(parallel.neighbours().size(), 2u) << "a chain: two neighbours, not every rank";
  }
  serial.run(150);
  parallel.run(150);
  const SystemState got = parallel.snapshot();
  const SystemState want = serial.snapshot();
  ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(want)));
  expect_same_state(got, want);
  EXPECT_GT(parallel.counters().rebuilds, 3);
  if (ranks() > 1) {
    EXPECT_GT(sum_over_ranks(parallel.counters().migrated), 0);  // the drift along z carries bodies across the cuts
    // Fewer ghosts are refreshed than held: only those in the list.
    EXPECT_LE(parallel.listed_ghosts(), parallel.ghost_count());
    EXPECT_GT(sum_over_ranks(static_cast<std::int64_t>(parallel.listed_ghosts())), 0);
  }
}

// One 229-sphere s = 6 clump whose spheres straddle the periodic x boundary and the y split,
// hence (on 2 x 2 ranks) four sub-domains, pressed face to face by four neighbours that slide
// along z: frictional contacts whose springs build up while the clump's centre crosses the
// periodic boundary and the rank boundary.
TEST(Distributed, ClumpStraddlingSubDomainsAndAPeriodicBoundary) {
  SystemState s;
  s.shapes = {scenes::anchor_clump("superball_s6")};
  const Shape& shape = s.shapes[0];
  s.box.lo = Vec3::Zero();
  s.box.length = Vec3(12.0, 12.0, 8.0);
  const Vec3 centre(0.003, 6.002, 4.0);
  const Vec3 drift(-0.5, -0.5, 0.0);
  const double reach_x = 2.0 * shape.half_extent.x(), reach_y = 2.0 * shape.half_extent.y();
  s.bodies.add(0, 0, centre, Quat::Identity(), drift, Vec3::Zero());
  const Vec3 offsets[4] = {{reach_x, 0, 0}, {-reach_x, 0, 0}, {0, reach_y, 0}, {0, -reach_y, 0}};
  for (int k = 0; k < 4; ++k) {
    const Vec3 towards = -0.2 * offsets[k].normalized();
    const Vec3 slide(0.0, 0.0, k % 2 ? 0.3 : -0.3);
    s.bodies.add(k + 1, 0, centre + offsets[k], Quat::Identity(), drift + towards + slide, Vec3::Zero());
  }
  const SimulationSettings settings = frictional();
  const std::array<int, 3> grid = planar_grid(ranks());
  Simulation serial(s, settings);
  DistributedSimulation parallel(s, settings, MPI_COMM_WORLD, grid);

  // The set-up really straddles: sphere centres in >= 3 sub-domains (2 x 2 ranks) and on both
  // sides of the periodic x boundary.
  std::set<int> owners;
  double lowest_x = 1e9, highest_x = -1e9;
  for (const Sphere& sp : shape.spheres) {
    const Vec3 x = centre + sp.centre;
    lowest_x = std::min(lowest_x, x.x());
    highest_x = std::max(highest_x, x.x());
    Bodies one;
    one.add(0, 0, x, Quat::Identity(), Vec3::Zero(), Vec3::Zero());
    wrap_into_box(s.box, one);
    owners.insert(Decomposition(grid, 0).owner_of(s.box, one.position[0]));
  }
  EXPECT_LT(lowest_x, s.box.lo.x());
  EXPECT_GT(highest_x, s.box.lo.x());
  if (ranks() == 4) {
    EXPECT_GE(owners.size(), 3u);
  }

  std::size_t most_springs = 0;
  double largest_spring = 0.0;
  for (int segment = 0; segment < 6; ++segment) {
    serial.run(25);
    parallel.run(25);
    const SystemState got = parallel.snapshot();
    const SystemState want = serial.snapshot();
    ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(want))) << "after step " << got.step;
    most_springs = std::max(most_springs, got.contact_history.size());
    for (const ContactSpring& c : got.contact_history) largest_spring = std::max(largest_spring, c.spring.norm());
  }
  const SystemState final_state = parallel.snapshot();
  expect_same_state(final_state, serial.snapshot());
  const std::vector<ContactRecord> got_contacts = parallel.contacts();
  EXPECT_EQ(contacts_hash(got_contacts), contacts_hash(serial.contacts()));
  EXPECT_GT(most_springs, 20u);      // face-to-face contacts: many sphere pairs
  EXPECT_GT(largest_spring, 1e-5);   // the sliding built the springs up
  // The clump's centre crossed the periodic x boundary (and with it the rank boundary).
  EXPECT_EQ(final_state.bodies.image[0].x(), -1);
  EXPECT_EQ(final_state.bodies.image[0].y(), 0);
  const Observation o = parallel.observe();
  const double scale = momentum_scale(s);
  const Vec3 p0 = [&] {
    Vec3 p = Vec3::Zero();
    for (std::size_t b = 0; b < s.bodies.size(); ++b) p += shape.mass() * s.bodies.velocity[b];
    return p;
  }();
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(o.momentum(a), p0(a), 1e-13 * scale);
}

// A box bounded by walls in x (periodic in y and z), bodies under gravity toward the lower wall,
// the box compressed affinely between steps and the drag changed between steps, as the
// protocols do: walls are known to every rank, wall springs migrate with their bodies.
TEST(Distributed, WallsGravityDragAndAShrinkingBoxMatchSerial) {
  SystemState s;
  s.shapes = {scenes::anchor_clump("superball_s3")};
  const Shape& shape = s.shapes[0];
  s.box.lo = Vec3::Zero();
  s.box.length = Vec3(20.0, 12.0, 8.0);
  s.box.periodic = {false, true, true};
  s.walls = {Wall{Vec3::UnitX(), Vec3::Zero(), Vec3::Zero()}, Wall{-Vec3::UnitX(), Vec3(20.0, 0, 0), Vec3::Zero()}};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::int64_t id = 0;
  // Layers along x face to face (identity orientations: 2.25 apart leaves a gap of about 0.25),
  // the first touching the lower wall and the fifth on x = 10, a sub-domain boundary on 2 and 4
  // ranks; in y and z the bounding spheres are apart.
  const double spacing = 2.0 * shape.bounding_radius + 0.05;
  const double x_first = shape.half_extent.x() - 0.002, x_spacing = (10.0 - x_first) / 4.0;
  for (double x = x_first; x < 19.0 - shape.bounding_radius; x += x_spacing)
    for (double y = 1.3; y < 12.0 - 1.2; y += spacing)
      for (double z = 1.3; z < 8.0 - 1.2; z += spacing)
        s.bodies.add(id++, 0, Vec3(x, y, z), Quat::Identity(), 2.0 * Vec3(g(rng), g(rng), g(rng)),
                     0.5 * Vec3(g(rng), g(rng), g(rng)));
  SimulationSettings settings = frictional(2e-4);
  settings.gravity = Vec3(-20.0, 0.0, 0.0);
  Simulation serial(s, settings);
  DistributedSimulation parallel(s, settings);
  if (ranks() > 1) {
    EXPECT_GT(parallel.decomposition().grid()[0], 1) << "x should be split";
  }
  std::int64_t wall_contacts_seen = 0;
  for (int k = 0; k < 600; ++k) {
    if (k % 5 == 0) {
      serial.scale_box(Vec3::Constant(0.9995));
      parallel.scale_box(Vec3::Constant(0.9995));
    }
    const double drag = k < 300 ? 0.5 : 0.0;
    serial.mutable_settings().drag_time = drag;
    parallel.mutable_settings().drag_time = drag;
    serial.step(k % 50 == 0);
    parallel.step(k % 50 == 0);
    if (k % 50 == 0) {
      const ContactTotals& a = parallel.last_totals();
      const ContactTotals& b = serial.last_totals();
      EXPECT_EQ(a.sphere_contacts, b.sphere_contacts);
      EXPECT_EQ(a.wall_contacts, b.wall_contacts);
      ASSERT_EQ(a.wall_force.size(), 2u);
      for (int w = 0; w < 2; ++w)
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(a.wall_force[w](c), b.wall_force[w](c), 1e-12 * (1.0 + b.wall_force[w].norm()));
      wall_contacts_seen += a.wall_contacts;
    }
  }
  const SystemState got = parallel.snapshot();
  const SystemState want = serial.snapshot();
  ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(want)));
  expect_same_state(got, want);
  EXPECT_GT(wall_contacts_seen, 10);
  EXPECT_FALSE(got.wall_history.empty());
  // The fifth layer sits on x = 10, a sub-domain boundary when x is split in an even number of
  // slabs. On 3 ranks (slabs at 6.67 and 13.3, between layers) no body need cross; there the
  // test is the walled chain whose end ranks have one neighbour and whose middle rank has two,
  // which once deadlocked (the ranks chose the vote's path each by its own neighbours).
  if (ranks() > 1 && parallel.decomposition().grid()[0] % 2 == 0) {
    EXPECT_GT(sum_over_ranks(parallel.counters().migrated), 0);
  }
}

// Homogeneous shear by a Lees-Edwards box (the bench's sheared scenes): the +y image moves in x,
// bodies crossing y jump in velocity; x is not split, y and z are.
TEST(Distributed, LeesEdwardsShearMatchesSerial) {
  // A drift in y and z on top, so that bodies cross the sheared y boundary and the rank boundaries.
  SystemState start = anchor_state("bodies_s3.dense.txt", "superball_s3", Vec3(0.0, 10.0, 3.0), Vec3(0.0, 0.7, 0.7));
  const double rate = 2.0;  // shear rate: the y faces slide past each other at 32 a / tau
  const double y_mid = start.box.lo.y() + 0.5 * start.box.length.y();
  for (std::size_t b = 0; b < start.bodies.size(); ++b) start.bodies.velocity[b].x() += rate * (start.bodies.position[b].y() - y_mid);
  start.box.tilt_xy_rate = rate * start.box.length.y();
  const SimulationSettings settings = frictional();
  Simulation serial(start, settings);
  DistributedSimulation parallel(start, settings);
  EXPECT_EQ(parallel.decomposition().grid()[0], 1);
  serial.run(150);
  parallel.run(150);
  const SystemState got = parallel.snapshot();
  ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(serial.snapshot())));
  expect_same_state(got, serial.snapshot());
  int crossed_y = 0;
  for (const Eigen::Vector3i& n : got.bodies.image) crossed_y += n.y() != 0;
  EXPECT_GT(crossed_y, 5);
}

// A gas of 300 spheres sheared by a Lees-Edwards box at a strain rate of 0.5, their velocities
// the affine profile plus a small random part: the rebuild vote is the serial list's test (the
// two largest moves over all ranks, less the shear's affine ones), so that the affine flow does
// not rebuild the lists by itself. The run is the serial one bit for bit; it rebuilds as often
// as the serial list on one rank, and at most a few times more on more ranks (a rank's bound
// beside another rank's large measured move may rebuild early). Counted as moves, the affine
// flow (the y faces sliding at 8 a / tau, 8e-3 a step against a skin of 0.1) would rebuild
// about every 12 steps.
TEST(Distributed, AShearedGasRebuildsAsRarelyAsTheSerialList) {
  SystemState start;
  start.shapes = {make_sphere_shape("sphere", 0.5)};
  start.box.length = Vec3::Constant(16.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::normal_distribution<double> random_velocity(0.0, 0.1);
  const double rate = 0.5, spacing = 16.0 / 7.0, y_mid = 8.0;
  for (int b = 0; b < 300; ++b) {
    const Vec3 site(b % 7 + 0.5, b / 7 % 7 + 1.0, b / 49 + 0.5);  // (a layer across y's boundary)
    Vec3 x = site * spacing + Vec3(jitter(rng), jitter(rng), jitter(rng));
    x.y() = std::fmod(x.y(), 16.0);
    const Vec3 v = Vec3(random_velocity(rng), random_velocity(rng), random_velocity(rng)) +
                   Vec3(rate * (x.y() - y_mid), 0.0, 0.0);
    start.bodies.add(b + 1, 0, x, Quat::Identity(), v, Vec3::Zero());
  }
  start.box.tilt_xy_rate = rate * start.box.length.y();
  SimulationSettings settings = frictional(1e-3);
  settings.skin = 0.1;
  Simulation serial(start, settings);
  DistributedSimulation parallel(start, settings);
  const int steps = 400;
  serial.run(steps);
  parallel.run(steps);
  const SystemState got = parallel.snapshot();
  ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(serial.snapshot())));
  expect_same_state(got, serial.snapshot());
  const std::int64_t serial_builds = serial.list_builds(), parallel_builds = parallel.list_builds();
  EXPECT_LT(serial_builds, steps / 40) << "the affine flow rebuilds the serial list";
  if (ranks() == 1) {
    EXPECT_EQ(parallel_builds, serial_builds);
  } else {
    EXPECT_LE(parallel_builds, serial_builds + 2);
  }
  int crossed_y = 0;
  for (const Eigen::Vector3i& n : got.bodies.image) crossed_y += n.y() != 0;
  EXPECT_GT(crossed_y, 0);
  if (rank() == 0)
    std::printf("%d ranks: %lld builds, serial %lld, in %d steps; %d bodies crossed y\n", ranks(),
                static_cast<long long>(parallel_builds), static_cast<long long>(serial_builds), steps, crossed_y);
}

// The constructor refuses a decomposition that breaks the ghost width invariant, on every rank,
// before any work; and a checkpoint-like state (forces current, springs given) continues as the
// serial engine does from the same state.
TEST(Distributed, RestartsFromASnapshotLikeSerial) {
  const SystemState start = anchor_state("bodies_s3.dense.txt", "superball_s3", Vec3(3.0, -2.0, 1.0));
  const SimulationSettings settings = frictional();
  Simulation serial(start, settings);
  serial.run(120);
  const SystemState checkpoint = serial.snapshot();
  Simulation serial_resumed(checkpoint, settings);
  DistributedSimulation parallel(checkpoint, settings);
  serial_resumed.run(80);
  parallel.run(80);
  serial.run(80);
  const SystemState got = parallel.snapshot();
  ASSERT_TRUE(all_ranks(state_hash(got) == state_hash(serial_resumed.snapshot())));
  expect_same_state(got, serial.snapshot());  // a restart continues the uninterrupted run
}

TEST(Distributed, RefusesSubDomainsNarrowerThanTheGhostWidth) {
  // A 9-wide periodic box of s = 3 clumps: the ghost width is ~2.4, so 4 sub-domains along x
  // (2.25 wide) break the invariant; 2 (4.5 wide) do not. Every rank throws, before any work.
  SystemState s;
  s.shapes = {scenes::anchor_clump("superball_s3")};
  s.box.length = Vec3::Constant(9.0);
  for (int k = 0; k < 8; ++k) s.bodies.add(k, 0, Vec3(1.2 + 2.5 * (k % 2), 1.2 + 2.5 * (k / 2 % 2), 1.2 + 2.5 * (k / 4)),
                                           Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  std::string message;
  try {
    DistributedSimulation sim(s, frictional(), MPI_COMM_WORLD, {ranks(), 1, 1});
  } catch (const Error& e) {
    message = e.what();
  }
  if (ranks() >= 4) {
    EXPECT_NE(message.find("narrower than the ghost width"), std::string::npos) << message;
  } else {
    EXPECT_EQ(message, "");
  }
}
