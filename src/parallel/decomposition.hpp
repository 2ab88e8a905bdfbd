#pragma once
/// Cartesian domain decomposition of the box by body centre (DESIGN.md, parallel/).
///
/// Sub-domain k of an axis split in p spans [lo + k L/p, lo + (k+1) L/p): the same fractions of
/// the box whatever its size, so a box that is scaled (scale_box) keeps its decomposition. Along
/// an axis that is not periodic (walls, or open) the first and last sub-domains reach to -inf
/// and +inf: a body that strays past a wall's nominal box face still has an owner.
///
/// The ghost width invariant, enforced by check_decomposition() at start-up and after every
/// change of the box:
///
///     ghost_width = contact_cutoff + skin + 2 * largest bounding radius      (contact_cutoff = 0:
///     the contact law acts only while spheres overlap)
///
/// is the largest centre distance of a body pair in the Verlet list (r_i + r_j + skin), so a
/// rank that holds every body whose centre lies within ghost_width of its sub-domain holds every
/// partner of its owned bodies until the next rebuild. Every split axis must be at least
/// ghost_width wide per sub-domain: then ghosts and migrating bodies (which move less than
/// skin / 2 between rebuilds) come only from the adjacent sub-domains, so a rank talks to at
/// most 26 neighbours whatever the rank count.
///
/// An axis is split only if it is periodic or bounded by walls (an open axis has no fixed
/// extent to divide); x is not split in a box with an xy tilt (Lees-Edwards), because the +y
/// image of a body is shifted in x by the tilt, which would make every x sub-domain a neighbour.
#include <array>
#include <vector>

#include "state/system_state.hpp"

namespace superdem {

/// The ghost width invariant, written once (see the header comment).
inline double ghost_width(double skin, double largest_bounding_radius) {
  constexpr double contact_cutoff = 0.0;  // spheres interact only while they overlap
  return contact_cutoff + skin + 2.0 * largest_bounding_radius;
}

class Decomposition {
 public:
  Decomposition() = default;
  Decomposition(std::array<int, 3> grid, int rank);

  const std::array<int, 3>& grid() const { return grid_; }
  int rank() const { return rank_; }
  int ranks() const { return grid_[0] * grid_[1] * grid_[2]; }
  const std::array<int, 3>& coords() const { return coords_; }

  std::array<int, 3> coords_of(int rank) const;
  int rank_of(const std::array<int, 3>& coords) const;  ///< x fastest

  /// The rank whose sub-domain holds x (x wrapped into the box along periodic axes).
  int owner_of(const Box& box, const Vec3& x) const;
  /// Euclidean distance from x to rank r's sub-domain, over the periodic images of x (0 inside).
  double distance_to(const Box& box, int r, const Vec3& x) const;
  /// The ranks of the adjacent sub-domains (diagonals included, periodic wrap), sorted, without
  /// this rank itself and without repeats.
  std::vector<int> neighbours(const Box& box) const;

 private:
  std::array<int, 3> grid_ = {1, 1, 1};
  int rank_ = 0;
  std::array<int, 3> coords_ = {0, 0, 0};
};

/// Which axes may be split (see the header comment).
std::array<bool, 3> splittable_axes(const Box& box, const std::vector<Wall>& walls);

/// The grid of `ranks` that minimises the ghost volume per rank, among the factorisations whose
/// split axes are splittable and at least `width` wide per sub-domain. Throws superdem::Error
/// when there is none (too many ranks for the box).
std::array<int, 3> choose_grid(const Box& box, const std::vector<Wall>& walls, int ranks, double width);

/// Throws superdem::Error unless every split axis is splittable and its sub-domains are at
/// least `width` wide (the ghost width invariant).
void check_decomposition(const std::array<int, 3>& grid, const Box& box, const std::vector<Wall>& walls,
                         double width);

/// The ghost volume of a sub-domain (its volume grown by `width` on its inner faces, less its
/// own), over its own volume, averaged over the ranks: the ghost fraction of a uniform packing.
double ghost_volume_fraction(const std::array<int, 3>& grid, const Vec3& length, const std::array<bool, 3>& periodic,
                             double width);

}  // namespace superdem
