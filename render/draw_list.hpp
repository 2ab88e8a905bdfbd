#pragma once
/// What the GPU draws, in world coordinates (lengths in a), already coloured: the interface
/// between building a scene (scene_build) and rendering it (renderer). Plain data; the order of
/// every vector is part of the output (the renderer keeps it, so the image is deterministic).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "math/vec.hpp"
#include "superball_mesh.hpp"

namespace superdem::render {

/// One sphere, packed for a GL vertex buffer (32 bytes).
struct SphereInstance {
  std::array<float, 3> centre;         ///< world, in a
  float radius;                        ///< in a
  std::array<std::uint8_t, 4> colour;  ///< sRGB, alpha unused
  std::uint32_t body;                  ///< index of the placed body it belongs to
  std::array<float, 2> pad{};          ///< keeps 16-byte alignment of the next instance
};

/// One placed copy of a mesh: position, uniform scale, rotation (body -> space).
struct MeshInstance {
  std::array<float, 4> position_scale;  ///< x y z in a, then the scale
  std::array<float, 4> rotation;        ///< quaternion w x y z
  std::array<std::uint8_t, 4> colour;   ///< sRGB and, for translucent batches, alpha
};

struct MeshBatch {
  std::shared_ptr<const Mesh> mesh;
  std::vector<MeshInstance> instances;
  bool translucent = false;    ///< drawn after the opaque scene, front faces only, blended
  float bounding_radius = 1;   ///< of the mesh around its origin, for culling and framing
  float inscribed_radius = 0;  ///< a ball this large around the origin is inside the mesh
};

/// An axis-aligned region of space outside which nothing is drawn; cut spheres get flat caps.
struct ClipBox {
  Vec3 lo, hi;
};

struct DrawList {
  std::vector<SphereInstance> spheres;
  std::vector<MeshBatch> meshes;
  std::optional<ClipBox> clip;
};

}  // namespace superdem::render
