#include "superball_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "math/vec.hpp"

namespace superdem::render {
namespace {

/// The surface point in direction c, and its gradient normal. Coordinates are scaled by the
/// largest component first so that |x|^s cannot underflow for large s.
void radial_point(const Vec3& c, double s, double a, Vec3& point, Vec3& normal) {
  const Vec3 u = c / c.cwiseAbs().maxCoeff();
  const double f =
      std::pow(std::abs(u.x()), s) + std::pow(std::abs(u.y()), s) + std::pow(std::abs(u.z()), s);
  point = a * u / std::pow(f, 1.0 / s);
  const Vec3 q = point / a;
  auto g = [s](double x) { return std::copysign(std::pow(std::abs(x), s - 1.0), x); };
  normal = Vec3(g(q.x()), g(q.y()), g(q.z())).normalized();
}

}  // namespace

Mesh superball_mesh(double s, double a, int cells) {
  cells = std::max(cells, 1);
  // Warp of the grid coordinate: tan(θu)/tan(θ) is the equi-angular cube map for θ = π/4 (even
  // spacing on the sphere) and tends to the identity as θ -> 0 (even spacing on the cube).
  const double theta = 0.25 * std::numbers::pi * std::clamp(2.0 / s, 0.0, 1.0);
  auto warp = [theta](double u) {
    return theta < 1e-6 ? u : std::tan(theta * u) / std::tan(theta);
  };
  // Each patch: the face normal and two in-face axes, with axis_u x axis_v = normal so the
  // (i, j) grid winds counter-clockwise seen from outside.
  struct Patch {
    Vec3 normal, axis_u, axis_v;
  };
  const std::array<Patch, 6> patches = {Patch{Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)},
                                        Patch{Vec3(-1, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0)},
                                        Patch{Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 0, 0)},
                                        Patch{Vec3(0, -1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)},
                                        Patch{Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                                        Patch{Vec3(0, 0, -1), Vec3(0, 1, 0), Vec3(1, 0, 0)}};
  Mesh mesh;
  const int side = cells + 1;
  mesh.positions.reserve(6 * side * side * 3);
  mesh.normals.reserve(6 * side * side * 3);
  mesh.triangles.reserve(6 * cells * cells * 6);
  for (const Patch& patch : patches) {
    const auto base = static_cast<std::uint32_t>(mesh.positions.size() / 3);
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double u = warp(-1.0 + 2.0 * i / cells), v = warp(-1.0 + 2.0 * j / cells);
        Vec3 p, n;
        radial_point(patch.normal + u * patch.axis_u + v * patch.axis_v, s, a, p, n);
        for (int k = 0; k < 3; ++k) {
          mesh.positions.push_back(static_cast<float>(p[k]));
          mesh.normals.push_back(static_cast<float>(n[k]));
        }
        mesh.patch_uv.push_back(static_cast<float>(i) / cells);
        mesh.patch_uv.push_back(static_cast<float>(j) / cells);
      }
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i) {
        const std::uint32_t v00 = base + j * side + i, v10 = v00 + 1, v01 = v00 + side,
                            v11 = v01 + 1;
        // Split each quad along the diagonal through the patch centre's side, so the four
        // quadrants are mirror images and the mesh keeps the cube symmetry.
        const bool flip = (2 * i + 1 < cells) != (2 * j + 1 < cells);
        if (flip) {
          mesh.triangles.insert(mesh.triangles.end(), {v00, v10, v01, v10, v11, v01});
        } else {
          mesh.triangles.insert(mesh.triangles.end(), {v00, v10, v11, v00, v11, v01});
        }
      }
  }
  return mesh;
}

int superball_mesh_cells(double pixels_per_a) {
  // A patch spans 2a, about 2 * pixels_per_a pixels.
  return std::clamp(static_cast<int>(std::ceil(2.0 * pixels_per_a / 3.0)), 8, 160);
}

}  // namespace superdem::render
