#include "parallel/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "io/error.hpp"

namespace superdem {

Decomposition::Decomposition(std::array<int, 3> grid, int rank) : grid_(grid), rank_(rank) {
  coords_ = coords_of(rank);
}

std::array<int, 3> Decomposition::coords_of(int rank) const {
  return {rank % grid_[0], (rank / grid_[0]) % grid_[1], rank / (grid_[0] * grid_[1])};
}

int Decomposition::rank_of(const std::array<int, 3>& c) const { return (c[2] * grid_[1] + c[1]) * grid_[0] + c[0]; }

int Decomposition::owner_of(const Box& box, const Vec3& x) const {
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    const double f = (x(a) - box.lo(a)) / box.length(a);
    // Clamped: rounding at the top face, and bodies past a wall's face along a bounded axis.
    c[a] = grid_[a] == 1 ? 0 : std::clamp(static_cast<int>(std::floor(f * grid_[a])), 0, grid_[a] - 1);
  }
  return rank_of(c);
}

double Decomposition::distance_to(const Box& box, int r, const Vec3& x) const {
  const std::array<int, 3> c = coords_of(r);
  double sum = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (grid_[a] == 1) continue;
    const double width = box.length(a) / grid_[a];
    const double inf = std::numeric_limits<double>::infinity();
    double lo = box.lo(a) + c[a] * width, hi = lo + width;
    if (!box.periodic[a]) {
      if (c[a] == 0) lo = -inf;
      if (c[a] == grid_[a] - 1) hi = inf;
    }
    auto gap = [&](double y) { return y < lo ? lo - y : (y > hi ? y - hi : 0.0); };
    double d = gap(x(a));
    if (box.periodic[a]) d = std::min({d, gap(x(a) - box.length(a)), gap(x(a) + box.length(a))});
    sum += d * d;
  }
  return std::sqrt(sum);
}

std::vector<int> Decomposition::neighbours(const Box& box) const {
  std::vector<int> out;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const std::array<int, 3> d = {dx, dy, dz};
        std::array<int, 3> c;
        bool outside = false;
        for (int a = 0; a < 3; ++a) {
          c[a] = coords_[a] + (grid_[a] == 1 ? 0 : d[a]);
          if (c[a] < 0 || c[a] >= grid_[a]) {
            if (!box.periodic[a]) outside = true;
            c[a] = (c[a] + grid_[a]) % grid_[a];
          }
        }
        if (outside) continue;
        const int r = rank_of(c);
        if (r != rank_) out.push_back(r);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::array<bool, 3> splittable_axes(const Box& box, const std::vector<Wall>& walls) {
  std::array<bool, 3> ok = box.periodic;
  for (const Wall& w : walls)
    for (int a = 0; a < 3; ++a)
      if (std::abs(w.normal(a)) > 0.5) ok[a] = true;  // a wall normal to this axis bounds it
  if (box.tilt_xy != 0.0 || box.tilt_xy_rate != 0.0) ok[0] = false;  // see the header
  return ok;
}

double ghost_volume_fraction(const std::array<int, 3>& grid, const Vec3& length, const std::array<bool, 3>& periodic,
                             double width) {
  double own = 1.0, grown = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double l = length(a) / grid[a];
    own *= l;
    // Periodic axes: ghost slabs on both faces (at most the rest of the box); the end domains
    // of a bounded axis have one face, hence (p - 1) / p of two slabs on average.
    if (grid[a] == 1)
      grown *= l;
    else if (periodic[a])
      grown *= std::min(l + 2.0 * width, length(a));
    else
      grown *= l + 2.0 * width * (grid[a] - 1) / grid[a];
  }
  return grown / own - 1.0;
}

void check_decomposition(const std::array<int, 3>& grid, const Box& box, const std::vector<Wall>& walls,
                         double width) {
  const std::array<bool, 3> ok = splittable_axes(box, walls);
  for (int a = 0; a < 3; ++a) {
    if (grid[a] < 1) throw Error("--ranks", fmt::format("the rank grid needs at least one rank along {}", "xyz"[a]));
    if (grid[a] == 1) continue;
    if (!ok[a])
      throw Error("--ranks", fmt::format("axis {} cannot be split among ranks (it is open, or x in a tilted box)",
                                         "xyz"[a]));
    const double sub = box.length(a) / grid[a];
    if (sub < width)
      throw Error("--ranks",
                  fmt::format("sub-domains {} wide along {} ({} ranks over {}) are narrower than the ghost width {} "
                              "(skin + twice the largest bounding radius): use fewer ranks",
                              sub, "xyz"[a], grid[a], box.length(a), width));
  }
}

std::array<int, 3> choose_grid(const Box& box, const std::vector<Wall>& walls, int ranks, double width) {
  if (ranks < 1) throw Error("--ranks", "the number of ranks must be at least 1");
  const std::array<bool, 3> ok = splittable_axes(box, walls);
  std::array<int, 3> best = {0, 0, 0};
  double best_cost = std::numeric_limits<double>::infinity();
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px) continue;
    for (int py = 1; py <= ranks / px; ++py) {
      if ((ranks / px) % py) continue;
      const std::array<int, 3> g = {px, py, ranks / (px * py)};
      bool feasible = true;
      for (int a = 0; a < 3; ++a)
        if (g[a] > 1 && (!ok[a] || box.length(a) / g[a] < width)) feasible = false;
      if (!feasible) continue;
      // Least ghost volume per rank: least duplicated work and communication.
      const double cost = ghost_volume_fraction(g, box.length, box.periodic, width);
      if (cost < best_cost - 1e-12) {
        best_cost = cost;
        best = g;
      }
    }
  }
  if (best[0] == 0)
    throw Error("--ranks", fmt::format("{} ranks cannot split a box of {} x {} x {} into sub-domains at least the "
                                       "ghost width {} wide along periodic or wall-bounded axes",
                                       ranks, box.length.x(), box.length.y(), box.length.z(), width));
  return best;
}

}  // namespace superdem
