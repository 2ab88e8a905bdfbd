// The per-body loops of a step against their definitions: the kick (v += h F / m per shape,
// however many shapes), the wrap into the box (positions inside, images counted, the unwrapped
// position and the Lees-Edwards velocity kept), and the rebuild test of centred spheres (a
// rebuild exactly when the two largest displacements together pass the skin, and the bound
// between its measurements deciding as the measurements would).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <random>
#include <set>

#include "boundary/periodic.hpp"
#include "dynamics/force_pass.hpp"
#include "dynamics/integrator.hpp"
#include "dynamics/simulation.hpp"
#include "geometry/shape.hpp"
#include "neighbor/contact_list.hpp"
#include "neighbor/sphere_frames.hpp"

using namespace superdem;

namespace {

/// n bodies on `shapes` spheres of radius 0.5 to 1, at random in a periodic cube.
SystemState random_spheres(int n, int shapes, double length, unsigned seed) {
  SystemState s;
  for (int k = 0; k < shapes; ++k) s.shapes.push_back(make_sphere_shape("r" + std::to_string(k), 0.5 + 0.5 * k / shapes));
  s.box.length = Vec3::Constant(length);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, length);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < n; ++k)
    s.bodies.add(k + 1, k % shapes, Vec3(u(rng), u(rng), u(rng)), Quat::Identity(), Vec3(g(rng), g(rng), g(rng)),
                 Vec3(g(rng), g(rng), g(rng)));
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    s.bodies.force[b] = Vec3(g(rng), g(rng), g(rng));
    s.bodies.torque[b] = Vec3(g(rng), g(rng), g(rng));
  }
  return s;
}

/// How many bodies are away from their first image along y (have crossed y, net).
int crossings(const Bodies& bodies) {
  int n = 0;
  for (const Eigen::Vector3i& image : bodies.image) n += image.y() != 0;
  return n;
}

Vec3 unwrapped(const Box& box, const Bodies& bodies, std::size_t b) {
  const Eigen::Vector3i& n = bodies.image[b];
  return bodies.position[b] + Vec3(n.x() * box.length.x() + n.y() * box.tilt_xy, n.y() * box.length.y(),
                                   n.z() * box.length.z());
}

/// A vector's three doubles as bits (so that -0 and +0 differ).
std::array<std::uint64_t, 3> bits(const Vec3& v) {
  std::array<std::uint64_t, 3> b;
  std::memcpy(b.data(), v.data(), sizeof b);
  return b;
}

/// The sphere frames of s, laid out and updated.
SphereFrames frames_of(const SystemState& s) {
  SphereFrames frames;
  frames.layout(s);
  frames.update(s);
  return frames;
}

}  // namespace

TEST(PerBodyLoops, TheKickIsHForceOverMassForEveryShape) {
  // 20 shapes: more than the kick's table on the stack holds.
  for (int shapes : {1, 3, 20}) {
    SystemState s = random_spheres(200, shapes, 10.0, 3);
    const Bodies before = s.bodies;
    const double h = 0.37e-4;
    kick(s.bodies, s.shapes, h);
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      const double m = s.shapes[s.bodies.shape[b]].mass();
      const Vec3 dv = s.bodies.velocity[b] - before.velocity[b];
      EXPECT_NEAR((dv - h / m * before.force[b]).norm(), 0.0, 1e-15) << shapes << " shapes, body " << b;
      EXPECT_EQ(s.bodies.angular_momentum[b], before.angular_momentum[b] + h * before.torque[b]);
    }
  }
}

TEST(PerBodyLoops, WrappingKeepsTheUnwrappedPositionAndTheImageVelocity) {
  SystemState s = random_spheres(300, 1, 10.0, 5);
  s.box.lo = Vec3(-2.0, 1.0, 0.5);
  s.box.tilt_xy = 2.3;
  s.box.tilt_xy_rate = 0.7;
  std::mt19937_64 rng(9);
  std::uniform_int_distribution<int> lattice(-3, 3);
  std::vector<Vec3> start, velocity;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    Vec3& x = s.bodies.position[b];
    x += s.box.lo;
    if (b % 3 == 0) {  // a third of the bodies inside; the others up to three boxes away
      start.push_back(x);
      velocity.push_back(s.bodies.velocity[b]);
      continue;
    }
    const int nx = lattice(rng), ny = lattice(rng), nz = lattice(rng);
    x += Vec3(nx * 10.0 + ny * 2.3, ny * 10.0, nz * 10.0);
    start.push_back(x);
    velocity.push_back(s.bodies.velocity[b]);
  }
  wrap_into_box(s.box, s.bodies);
  int moved = 0;
  for (std::size_t b = 0; b < s.bodies.size(); ++b) {
    const Vec3& x = s.bodies.position[b];
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(x(a), s.box.lo(a)) << "body " << b;
      EXPECT_LT(x(a), s.box.lo(a) + s.box.length(a)) << "body " << b;
    }
    EXPECT_NEAR((unwrapped(s.box, s.bodies, b) - start[b]).norm(), 0.0, 1e-12) << "body " << b;
    // Each +y image moves at tilt_xy_rate in x: the velocity drops by it per image counted.
    const Vec3 expected = velocity[b] - Vec3(s.bodies.image[b].y() * s.box.tilt_xy_rate, 0.0, 0.0);
    EXPECT_NEAR((s.bodies.velocity[b] - expected).norm(), 0.0, 1e-14) << "body " << b;
    moved += s.bodies.image[b] != Eigen::Vector3i::Zero();
  }
  EXPECT_GT(moved, 150);
  // A body exactly on the upper face belongs to the next image; on the lower one it stays.
  SystemState edge = random_spheres(2, 1, 10.0, 7);
  edge.box.lo = Vec3::Zero();
  edge.bodies.position[0] = Vec3(10.0, 5.0, 5.0);
  edge.bodies.position[1] = Vec3(0.0, 5.0, 0.0);
  wrap_into_box(edge.box, edge.bodies);
  EXPECT_EQ(edge.bodies.position[0], Vec3(0.0, 5.0, 5.0));
  EXPECT_EQ(edge.bodies.image[0], Eigen::Vector3i(1, 0, 0));
  EXPECT_EQ(edge.bodies.position[1], Vec3(0.0, 5.0, 0.0));
  EXPECT_EQ(edge.bodies.image[1], Eigen::Vector3i::Zero());
}

TEST(PerBodyLoops, CentredSpheresAskForARebuildWhenTheTwoLargestMovesPassTheSkin) {
  const double skin = 0.1;
  for (bool across : {false, true}) {
    for (int movers : {1, 2}) {
      SystemState s = random_spheres(100, 2, 12.0, 11);
      SphereFrames frames = frames_of(s);
      ContactList list(skin);
      // Bodies 7 (and 8) move along a diagonal, across the periodic boundary in the second
      // round (the list must count the unwrapped move, not the wrapped jump of a box length).
      const Vec3 direction = Vec3(1.0, -2.0, 2.0) / 3.0;
      if (across) s.bodies.position[7] = Vec3(11.99, 0.01, 11.99), s.bodies.position[8] = Vec3(0.01, 11.99, 0.01);
      const Bodies start = s.bodies;
      list.build(s, frames, -1);
      ASSERT_FALSE(list.needs_rebuild(s));
      // One body alone may move the whole skin; two together half of it each.
      const double limit = skin / movers;
      for (double move : {0.999 * limit, 1.001 * limit}) {
        s.bodies = start;
        s.bodies.position[7] += move * direction;
        if (movers == 2) s.bodies.position[8] -= move * direction;
        wrap_into_box(s.box, s.bodies);
        if (across) {
          EXPECT_NE(s.bodies.image[7], Eigen::Vector3i::Zero());
        }
        EXPECT_EQ(list.needs_rebuild(s), move > limit)
            << movers << " moving " << move << (across ? " across" : "");
      }
    }
  }
}

TEST(PerBodyLoops, OneIsotropicShapesAngularVelocitiesAreLOverI) {
  for (int shapes : {1, 2}) {
    SystemState s = random_spheres(100, shapes, 10.0, 11);
    SphereFrames frames;
    frames.layout(s);
    frames.update_listed(s, 0, s.bodies.size(), {});
    for (std::size_t b = 0; b < s.bodies.size(); ++b)
      EXPECT_EQ(frames.angular_velocity[b], s.bodies.angular_momentum[b] / s.shapes[s.bodies.shape[b]].inertia().x())
          << shapes << " shapes, body " << b;
  }
}

TEST(PerBodyLoops, TheCentredForcePassIsTheGeneralOneBitForBit) {
  // Overlapping spheres of one or two sizes in a sheared periodic box, in a periodic box at
  // rest and in a box bounded in x, five evaluations with springs carried (sticking and
  // sliding, both lever arms): the force pass with the offsets as literal zeros
  // (SphereFrames::all_centred) against the same pass reading them. One shape takes the
  // uniform pass (one radius, one m_eff; with AVX-512, the row scan of find_touching), two
  // the centred one. The centred pass runs twice, observing (the totals' scalar scatter) and
  // not (a step's: with AVX-512, the row scatter); all three must agree in every bit, the sign
  // of a zero included. In the smaller box more pairs touch than there are bodies, so the step's
  // pass sums in rows of four (compute_forces' RowSums, with AVX-512).
  for (const double length : {10.0, 7.0}) {
    for (const int box_kind : {0, 1, 2}) {
      for (const int shapes : {1, 2}) {
        for (const LeverArm arm : {LeverArm::contact_point, LeverArm::sphere_radius}) {
          SystemState s = random_spheres(300, shapes, length, 5);
          if (box_kind == 0) s.box.tilt_xy_rate = 0.3;
          if (box_kind == 2) s.box.periodic[0] = false;
          ContactParameters p;
          p.mu = 0.3;
          p.lever_arm = arm;
          SphereFrames frames = frames_of(s);
          ASSERT_TRUE(frames.all_centred);
          ContactList list(0.1);
          list.build(s, frames, -1);
          SphereFrames general = frames;
          general.all_centred = false;
          SystemState s_general = s, s_step = s;
          ContactList list_general = list, list_step = list;
          WallContacts walls, walls_general, walls_step;
          ForceScratch scratch, scratch_general, scratch_step;
          std::int64_t touching = 0;
          for (std::int64_t evaluation = 0; evaluation < 5; ++evaluation) {
            const ContactTotals t =
                compute_forces(s, frames, list, walls, p, 1e-3, evaluation, {.observe = true}, scratch);
            compute_forces(s_general, general, list_general, walls_general, p, 1e-3, evaluation, {}, scratch_general);
            compute_forces(s_step, frames, list_step, walls_step, p, 1e-3, evaluation, {}, scratch_step);
            touching += t.sphere_contacts;
            for (std::size_t b = 0; b < s.bodies.size(); ++b) {
              for (const SystemState* other : {&s, &s_step}) {
                ASSERT_EQ(bits(other->bodies.force[b]), bits(s_general.bodies.force[b]))
                    << "length " << length << ", box " << box_kind << ", evaluation " << evaluation << ", body " << b;
                ASSERT_EQ(bits(other->bodies.torque[b]), bits(s_general.bodies.torque[b]))
                    << "length " << length << ", box " << box_kind << ", evaluation " << evaluation << ", body " << b;
              }
            }
            for (std::size_t c = 0; c < list.spring.size(); ++c) {
              ASSERT_EQ(bits(list.spring[c]), bits(list_general.spring[c]));
              ASSERT_EQ(bits(list_step.spring[c]), bits(list_general.spring[c]));
            }
          }
          EXPECT_GT(touching, 500);
          if (length < 10.0) {
            EXPECT_GT(touching, 5 * 300);  // (every evaluation's touching pairs outnumber the bodies)
          }
        }
      }
    }
  }
  // A sphere off its body's centre is not centred, even a rounding off (which leaves it free
  // to turn: Shape::orientation_free).
  for (const double x : {0.1, 1e-17}) {
    SystemState off = random_spheres(10, 1, 10.0, 7);
    off.shapes[0] = make_shape("off", {{Vec3(x, 0.0, 0.0), 0.5}}, 1.0, Vec3::Zero(), Mat3::Identity(), "");
    EXPECT_EQ(off.shapes[0].orientation_free, x < 1e-15);
    SphereFrames frames;
    frames.layout(off);
    EXPECT_FALSE(frames.all_centred) << x;
  }
}

TEST(PerBodyLoops, TheLawLeavesTheCoulombCapOutOfBlocksThatDoNotSlideBitForBit) {
  // The force pass evaluates the law without the cap's square root and division in a block
  // where no lane slides, when few blocks slid in its last try (ForceScratch::sliding_blocks).
  // Five evaluations with springs carried, some blocks sliding and some not, in a sheared box
  // and one at rest, both lever arms, uniform, centred and general spheres, observing or not:
  // forces, torques and springs against the pass made to keep the cap in every block, bit for
  // bit (the sign of a zero included). In the smaller box more pairs touch than there are
  // bodies, so a step's pass sums in rows (RowSums, with AVX-512), each lane into its rows where
  // the cap is kept in every block and i's sums held in registers where it is left out.
  for (const double length : {10.0, 7.0}) {
    for (const bool sheared : {false, true}) {
      for (const int shapes : {1, 2}) {
        for (const bool centred : {true, false}) {
          for (const LeverArm arm : {LeverArm::contact_point, LeverArm::sphere_radius}) {
            SystemState s = random_spheres(300, shapes, length, 11);
            for (std::size_t b = 0; b < s.bodies.size(); ++b) {  // (most pairs stick, a few slide)
              s.bodies.velocity[b] *= b % 7 == 0 ? 1.0 : 1e-3;
              s.bodies.angular_momentum[b] *= b % 7 == 0 ? 1.0 : 1e-3;
            }
            if (sheared) s.box.tilt_xy_rate = 0.3;
            ContactParameters p;
            p.mu = 0.5;
            p.lever_arm = arm;
            SphereFrames frames = frames_of(s);
            frames.all_centred = centred;
            ContactList list(0.1);
            list.build(s, frames, -1);
            SystemState s_capped = s;
            ContactList list_capped = list;
            WallContacts walls, walls_capped;
            ForceScratch scratch, scratch_capped;
            std::size_t blocks = 0, sliding = 0;
            for (std::int64_t evaluation = 0; evaluation < 5; ++evaluation) {
              const ForcePassOptions options{.observe = evaluation % 2 == 1};
              scratch.blocks = scratch.sliding_blocks = 0;  // (leave the cap out where it can)
              compute_forces(s, frames, list, walls, p, 1e-3, evaluation, options, scratch);
              blocks += scratch.blocks, sliding += scratch.sliding_blocks;
              scratch_capped.blocks = scratch_capped.sliding_blocks = 1;  // (keep it in every block)
              compute_forces(s_capped, frames, list_capped, walls_capped, p, 1e-3, evaluation, options, scratch_capped);
              for (std::size_t b = 0; b < s.bodies.size(); ++b) {
                ASSERT_EQ(bits(s.bodies.force[b]), bits(s_capped.bodies.force[b])) << "evaluation " << evaluation;
                ASSERT_EQ(bits(s.bodies.torque[b]), bits(s_capped.bodies.torque[b])) << "evaluation " << evaluation;
              }
              for (std::size_t c = 0; c < list.spring.size(); ++c) {
                ASSERT_EQ(bits(list.spring[c]), bits(list_capped.spring[c])) << "evaluation " << evaluation;
              }
            }
            // Both kinds of block were evaluated.
            EXPECT_GT(sliding, 0u) << length << sheared << shapes << centred;
            EXPECT_LT(2 * sliding, blocks) << length << sheared << shapes << centred;
            if (length < 10.0) {
              EXPECT_GT(blocks * lanes, 5u * 300u) << "the touching pairs outnumber the bodies";
            }
          }
        }
      }
    }
  }
}

TEST(PerBodyLoops, TheMoveBoundSkipsOnlyAfterANotedDriftAndBelowItsLimitsMargin) {
  MoveBound bound(2.0);
  EXPECT_FALSE(bound.skip(1.0));  // nothing measured yet
  bound.measured(0.3);
  EXPECT_FALSE(bound.skip(1.0));  // no drift noted since the measurement
  bound.add_drift(0.1, 0.0);      // 0.3 + 2 sqrt(3) 0.1 = 0.6464
  EXPECT_DOUBLE_EQ(bound.value(), 0.3 + 2.0 * std::sqrt(3.0) * 0.1);
  EXPECT_FALSE(bound.skip(bound.value()));  // the margin: strictly below by 1e-6 of the limit
  EXPECT_TRUE(bound.skip(0.65));
  EXPECT_FALSE(bound.skip(0.65));  // each skip needs a new drift
  bound.add_drift(0.0, 0.0);
  bound.forget();
  EXPECT_FALSE(bound.skip(0.65));
  bound.measured(0.0);
  for (int k = 0; k < 999; ++k) bound.add_drift(0.0, 0.0);
  EXPECT_TRUE(bound.skip(1.0));
  bound.add_drift(0.0, 0.0);  // the 1000th drift since the measurement: measure again
  EXPECT_FALSE(bound.skip(1.0));
}

TEST(PerBodyLoops, TheListMeasuresMovesAfterItForgetsThem) {
  // After a noted drift the list trusts the bound; a body moved by hand past the skin is seen
  // only once the moves are forgotten (what every engine accessor that can move bodies does).
  const double skin = 0.1;
  SystemState s = random_spheres(100, 1, 12.0, 5);
  SphereFrames frames = frames_of(s);
  ContactList list(skin);
  list.build(s, frames, -1);
  ASSERT_FALSE(list.needs_rebuild(s));  // measured: nothing moved
  list.note_drift(1e-4, s.box);
  s.bodies.position[3].x() += 2.0 * skin;
  EXPECT_FALSE(list.needs_rebuild(s));  // the bound said no move could reach the skin
  list.forget_moves();
  EXPECT_TRUE(list.needs_rebuild(s));
}

TEST(PerBodyLoops, ATiltsChangeIsBoundedAcrossACrossingOfY) {
  // In a sheared box the rebuild test takes the moves less the shear's affine ones, unwrapped at
  // the current tilt, where a body's crossing of y moves nothing; the tilt's change itself moves
  // a pair across y by up to itself (MoveBound::note_wrap, 1.5 per body). Resting bodies, body 0
  // just below the top of the box, drifting across it after the tilt has changed by 0.6 skin:
  // no pair can have closed by more than 0.6 skin, and the list holds, the crossing noted or
  // not. After another 0.6 skin of tilt (1.2 skin), pairs across y may have closed by more than
  // the skin: it rebuilds, whether the change was noted (the bound grows by it) or not (the test
  // then measures).
  const double skin = 0.1;
  for (const bool noted : {true, false}) {
    SystemState s = random_spheres(100, 1, 12.0, 5);
    for (Vec3& v : s.bodies.velocity) v.setZero();
    s.box.tilt_xy_rate = 1.0;
    s.bodies.position[0].y() = s.box.lo.y() + s.box.length.y() - 1e-9;
    SphereFrames frames = frames_of(s);
    ContactList list(skin);
    list.build(s, frames, -1);
    ASSERT_FALSE(list.needs_rebuild(s));
    s.box.tilt_xy += 0.6 * skin;
    s.bodies.position[0].y() += 2e-9;
    list.note_drift(2e-9, s.box);
    const bool crossed = wrap_into_box(s.box, s.bodies);
    ASSERT_TRUE(crossed);
    ASSERT_EQ(s.bodies.image[0].y(), 1);
    if (noted) list.note_wrap(crossed, s.box);
    EXPECT_FALSE(list.needs_rebuild(s)) << (noted ? "noted" : "not noted");
    s.box.tilt_xy += 0.6 * skin;
    list.note_drift(0.0, s.box);
    if (noted) list.note_wrap(false, s.box);
    EXPECT_TRUE(list.needs_rebuild(s)) << (noted ? "noted" : "not noted");
  }
}

TEST(PerBodyLoops, APairClosedByTheShearAloneIsRebuiltForInTime) {
  // Two spheres of radius 0.5 that move with the shear's affine flow exactly (their moves less
  // the affine ones are zero), one 0.9 above the other and just beyond the list's reach
  // (1 + skin 0.1) behind it along x, so that the flow closes them at 0.9 of the strain: the
  // test's strain term 2 |e| R must ask for a rebuild before they touch (at a strain of 0.11;
  // it asks at 0.1).
  SystemState s = random_spheres(2, 1, 12.0, 7);
  const double rate = 1.0, dt = 1e-3, centre_y = 6.0, gap_x = std::sqrt(1.1 * 1.1 - 0.9 * 0.9) + 1e-3;
  s.box.tilt_xy_rate = rate * s.box.length.y();
  s.bodies.position[0] = Vec3(6.0, 6.0, 6.0);
  s.bodies.position[1] = Vec3(6.0 - gap_x, 6.9, 6.0);
  for (std::size_t b = 0; b < 2; ++b) s.bodies.velocity[b] = Vec3(rate * (s.bodies.position[b].y() - centre_y), 0.0, 0.0);
  SphereFrames frames = frames_of(s);
  ContactList list(0.1);
  list.build(s, frames, -1);
  ASSERT_TRUE(list.sphere_a.empty());
  int rebuilt_at = -1;
  for (int k = 1; k <= 200 && rebuilt_at < 0; ++k) {
    s.box.tilt_xy += s.box.tilt_xy_rate * dt;
    for (std::size_t b = 0; b < 2; ++b) s.bodies.position[b] += dt * s.bodies.velocity[b];
    list.note_drift(dt * rate * 0.9, s.box);
    list.note_wrap(wrap_into_box(s.box, s.bodies), s.box);
    if (list.needs_rebuild(s)) {
      rebuilt_at = k;
      break;
    }
    ASSERT_GE(minimum_image(s.box, s.bodies.position[0] - s.bodies.position[1]).norm(), 1.0)
        << "touching at step " << k << " with the list kept";
  }
  EXPECT_GT(rebuilt_at, 80);   // (the strain term reaches the skin at step 100, less its 1 + |e|)
  EXPECT_LT(rebuilt_at, 110);  // (they touch at step 111)
}

TEST(PerBodyLoops, AShearedGasKeepsEveryTouchingPairListedAndRebuildsLessForItsAffineFlow) {
  // 300 spheres in a box sheared at a strain rate of 0.5 (the tilt rate Ly / 2), their
  // velocities the affine profile plus a random part: after every step of the run, every pair
  // that touches (by brute force over the minimum images) is a candidate of the list, bodies
  // crossing y at changing tilts included. And the affine part of the flow does not rebuild the
  // list by itself: with the random part ten times smaller, it rebuilds less than a quarter as
  // often as the two fastest affine moves per step would have it (the strain's own term,
  // 2 |e| R, reaches the skin of 0.1 after 200 steps).
  for (const double random_part : {1.0, 0.1}) {
    // (On a jittered lattice of spacing 16 / 7, as the gas run below: no sphere overlaps at the start.)
    SystemState start = random_spheres(300, 1, 16.0, 11);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    for (std::size_t b = 0; b < start.bodies.size(); ++b) {
      const Vec3 site(static_cast<double>(b % 7), static_cast<double>(b / 7 % 7), static_cast<double>(b / 49));
      start.bodies.position[b] = (site + Vec3::Constant(0.5)) * (16.0 / 7.0) + Vec3(jitter(rng), jitter(rng), jitter(rng));
      start.bodies.position[b].y() += 0.5 * 16.0 / 7.0;  // (a layer across y's boundary; wrapped in)
    }
    start.box.tilt_xy_rate = 0.5 * start.box.length.y();
    const double centre_y = start.box.lo.y() + 0.5 * start.box.length.y();
    for (std::size_t b = 0; b < start.bodies.size(); ++b) {
      Vec3& v = start.bodies.velocity[b];
      v *= random_part;
      v.x() += 0.5 * (start.bodies.position[b].y() - centre_y);
    }
    SimulationSettings settings;
    settings.dt = 1e-3;
    settings.skin = 0.1;
    Simulation sim(start, settings);
    int crossed = 0, missing = 0;
    const int steps = 400;
    for (int k = 0; k < steps; ++k) {
      const int before = crossings(sim.state().bodies);
      sim.step();
      crossed += crossings(sim.state().bodies) != before;
      std::set<std::pair<int, int>> candidates;
      const ContactList& list = sim.contact_list();
      for (const BodyPair& p : list.body_pairs) candidates.insert({std::min(p.i, p.j), std::max(p.i, p.j)});
      const SystemState& s = sim.state();
      for (std::size_t i = 0; i < s.bodies.size(); ++i)
        for (std::size_t j = i + 1; j < s.bodies.size(); ++j)
          if (minimum_image(s.box, s.bodies.position[i] - s.bodies.position[j]).norm() < 1.0 &&
              !candidates.count({static_cast<int>(i), static_cast<int>(j)}))
            ++missing;
    }
    EXPECT_EQ(missing, 0) << "random part " << random_part;
    EXPECT_GT(crossed, random_part > 0.5 ? 5 : 0) << "random part " << random_part;
    const double affine_move = 0.25 * start.box.length.y() * settings.dt;  // the fastest body's, per step
    const double naive = steps * 2.0 * affine_move / settings.skin;
    const double builds = static_cast<double>(sim.list_builds() - 1);
    if (random_part < 0.5) {
      EXPECT_LT(builds, 0.25 * naive) << builds << " builds";
    }
    std::printf("random part %.1f: %.0f builds in %d steps (%.0f for the affine moves as moves), %d steps crossing y\n",
                random_part, builds, steps, naive, crossed);
  }
}

TEST(PerBodyLoops, AGasRunWithTheMoveBoundAndSparseKicksIsTheMeasuredDenseRunBitForBit) {
  // A gas of spheres of one and of two sizes: once stepped as it comes (the move bound skips
  // rebuild tests, the kicks and zeroing visit only the bodies in contact), once with every
  // step measured and dense (mutable_state() forgets the bound and the forced bodies). The
  // same rebuilds on the same steps and the same end state, bit for bit.
  // Also one size in a sheared (Lees-Edwards) box, its tilt changing every step, with bodies
  // crossing y (where the bound must be forgotten: note_wrap).
  for (const auto& [shapes, tilt_rate] : {std::pair{1, 0.0}, std::pair{2, 0.0}, std::pair{1, 2.0}}) {
    // On a cubic lattice of spacing 16 / 7 (no sphere is wider than 1.5), jittered by 0.3.
    SystemState start = random_spheres(300, shapes, 16.0, 9);
    start.box.tilt_xy_rate = tilt_rate;
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    for (std::size_t b = 0; b < start.bodies.size(); ++b) {
      const double spacing = 16.0 / 7.0;
      const Vec3 site(static_cast<double>(b % 7), static_cast<double>(b / 7 % 7), static_cast<double>(b / 49));
      start.bodies.position[b] = (site + Vec3::Constant(0.5)) * spacing + Vec3(jitter(rng), jitter(rng), jitter(rng));
      // (Sheared: the lattice half a spacing up, so that a layer sits across y's boundary; the
      // simulation wraps it in.)
      if (tilt_rate != 0.0) start.bodies.position[b].y() += 0.5 * spacing;
      start.bodies.force[b].setZero();
    }
    SimulationSettings settings;
    settings.dt = 2e-4;
    Simulation bounded(start, settings), measured(start, settings);
    std::vector<std::int64_t> builds_bounded, builds_measured;
    int sparse_steps = 0;
    std::size_t pushed = 0;
    for (int step = 0; step < 2000; ++step) {
      bounded.step();
      if (!bounded.forced_bodies().all) ++sparse_steps, pushed += bounded.forced_bodies().slots.size();
      (void)measured.mutable_state();
      measured.step();
      if (bounded.list_builds() != static_cast<std::int64_t>(builds_bounded.size()) + 1)
        builds_bounded.push_back(step);
      if (measured.list_builds() != static_cast<std::int64_t>(builds_measured.size()) + 1)
        builds_measured.push_back(step);
    }
    ASSERT_GT(builds_measured.size(), 5u) << "the gas must rebuild for the test to mean anything";
    EXPECT_GT(sparse_steps, 1000) << "the kicks must have been sparse on most steps";
    EXPECT_GT(pushed, 0u) << "and some bodies in contact";
    EXPECT_EQ(builds_bounded, builds_measured) << shapes << " shapes, tilt rate " << tilt_rate;
    if (tilt_rate != 0.0) {
      EXPECT_GT(crossings(bounded.state().bodies), 5) << "bodies must cross y for the sheared case to mean anything";
    }
    const Bodies& a = bounded.state().bodies;
    const Bodies& b = measured.state().bodies;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a.position[k], b.position[k]) << "body " << k;
      ASSERT_EQ(a.velocity[k], b.velocity[k]) << "body " << k;
      ASSERT_EQ(a.angular_momentum[k], b.angular_momentum[k]) << "body " << k;
    }
  }
}
