#pragma once
/// Triangle meshes of the ideal superball |x|^s + |y|^s + |z|^s = a^s. Guarantees: every vertex
/// lies on the surface (to rounding), its normal is the normalised gradient of the implicit
/// function there (not a facet average), the mesh is closed and its triangles wind
/// counter-clockwise seen from outside. Vertices on the seams between the six cube patches are
/// duplicated with identical positions and normals, so seams do not show.
#include <cstdint>
#include <vector>

namespace superdem::render {

struct Mesh {
  std::vector<float> positions;  ///< x y z per vertex, body frame, in a
  std::vector<float> normals;    ///< unit outward normal per vertex
  std::vector<float> patch_uv;   ///< u v per vertex: grid coordinates on its cube patch, in [0, 1]
  std::vector<std::uint32_t> triangles;  ///< three vertex indices per triangle
};

/// Six patches of `cells` x `cells` quads each: a cube grid pushed radially onto the surface.
/// The grid is warped (equi-angular for the sphere, uniform for a cube) so that triangles are
/// about equally large on the surface for every s.
Mesh superball_mesh(double s, double a, int cells);

/// Cells per patch for a superball of half-width a drawn `pixels_per_a` pixels per a: triangle
/// edges of about 3 pixels, at least 8 and at most 160 cells.
int superball_mesh_cells(double pixels_per_a);

}  // namespace superdem::render
