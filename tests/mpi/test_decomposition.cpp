// The decomposition's geometry, by hand (no communication).
#include <gtest/gtest.h>

#include "io/error.hpp"
#include "parallel/decomposition.hpp"

using namespace superdem;

namespace {

Box flow_cell() {
  Box b;
  b.length = Vec3(90.0, 70.0, 10.0);
  b.periodic = {false, true, true};
  return b;
}

std::vector<Wall> x_walls() {
  return {Wall{Vec3::UnitX(), Vec3::Zero(), Vec3::Zero()}, Wall{-Vec3::UnitX(), Vec3(90.0, 0, 0), Vec3::Zero()}};
}

}  // namespace

TEST(Decomposition, GhostWidthIsSkinPlusTwoBoundingRadii) {
  EXPECT_DOUBLE_EQ(ghost_width(0.02, 1.5), 3.02);
}

TEST(Decomposition, FlowCellIsSplitInXAndYOnly) {
  const double w = ghost_width(0.02, 1.45);
  for (int ranks : {2, 4, 16, 64, 256}) {
    const std::array<int, 3> g = choose_grid(flow_cell(), x_walls(), ranks, w);
    EXPECT_EQ(g[0] * g[1] * g[2], ranks);
    EXPECT_EQ(g[2], 1) << ranks << " ranks: z (10 a) is too thin to split usefully";
    EXPECT_GE(90.0 / g[0], w);
    EXPECT_GE(70.0 / g[1], w);
  }
  const std::array<int, 3> g16 = choose_grid(flow_cell(), x_walls(), 16, w);
  EXPECT_EQ(g16, (std::array<int, 3>{4, 4, 1}));
  // Without walls the x axis is open: it is not split.
  Box open = flow_cell();
  const std::array<int, 3> g = choose_grid(open, {}, 4, w);
  EXPECT_EQ(g[0], 1);
  // 1024 ranks cannot fit sub-domains of 3 a in 90 x 70 (30 x 23 = 690 at most).
  EXPECT_THROW(choose_grid(flow_cell(), x_walls(), 1024, w), Error);
}

TEST(Decomposition, TiltedBoxIsNotSplitInX) {
  Box b;
  b.length = Vec3::Constant(20.0);
  b.tilt_xy_rate = 0.1;
  const std::array<int, 3> g = choose_grid(b, {}, 4, 2.5);
  EXPECT_EQ(g[0], 1);
  EXPECT_THROW(check_decomposition({2, 2, 1}, b, {}, 2.5), Error);
}

TEST(Decomposition, OwnersDistancesAndNeighbours) {
  Box b;
  b.length = Vec3(12.0, 12.0, 8.0);
  const Decomposition d({2, 2, 1}, 0);  // rank 0: x in [0, 6), y in [0, 6)
  EXPECT_EQ(d.owner_of(b, Vec3(1, 1, 1)), 0);
  EXPECT_EQ(d.owner_of(b, Vec3(7, 1, 1)), 1);
  EXPECT_EQ(d.owner_of(b, Vec3(1, 7, 1)), 2);
  EXPECT_EQ(d.owner_of(b, Vec3(11.9, 11.9, 1)), 3);
  // Across the periodic x boundary: x = 11.5 is 0.5 from rank 0's sub-domain.
  EXPECT_DOUBLE_EQ(d.distance_to(b, 0, Vec3(11.5, 3, 1)), 0.5);
  // A corner: (0.3, 0.4) outside along both axes.
  EXPECT_DOUBLE_EQ(d.distance_to(b, 3, Vec3(5.7, 5.6, 2)), 0.5);
  EXPECT_EQ(d.neighbours(b), (std::vector<int>{1, 2, 3}));
  // Bounded x: the end sub-domains reach past the box face.
  Box walls = b;
  walls.periodic = {false, true, true};
  EXPECT_EQ(d.owner_of(walls, Vec3(-0.5, 1, 1)), 0);
  EXPECT_EQ(d.owner_of(walls, Vec3(12.5, 1, 1)), 1);
  EXPECT_DOUBLE_EQ(d.distance_to(walls, 0, Vec3(11.5, 3, 1)), 5.5);
  EXPECT_DOUBLE_EQ(d.distance_to(walls, 1, Vec3(13.0, 3, 1)), 0.0);
  const Decomposition d4({4, 1, 1}, 0);
  EXPECT_EQ(d4.neighbours(walls), (std::vector<int>{1}));  // no wrap across the walls
  EXPECT_EQ(d4.neighbours(b), (std::vector<int>{1, 3}));
}

TEST(Decomposition, GhostVolumeFractionOfSlabs) {
  // Two periodic slabs of 8 with 2 a of ghosts on each face: (8 + 4) / 8 - 1.
  EXPECT_DOUBLE_EQ(ghost_volume_fraction({2, 1, 1}, Vec3(16, 16, 16), {true, true, true}, 2.0), 0.5);
  // Between walls, two slabs have one inner face each: (8 + 2) / 8 - 1.
  EXPECT_DOUBLE_EQ(ghost_volume_fraction({2, 1, 1}, Vec3(16, 16, 16), {false, true, true}, 2.0), 0.25);
}
