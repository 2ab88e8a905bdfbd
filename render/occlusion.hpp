#pragma once
/// Occlusion culling of spheres on the CPU, before anything reaches the GPU. Guarantees: a
/// sphere left out is hidden at every pixel it could cover by spheres that are kept (so the image
/// is the same as drawing all of them): occluders are only the parts of spheres whose depth is
/// known to be in front (the projected equatorial disc, at the centre's depth), occludees are
/// tested with their nearest depth over their whole screen bounding box. With a clip box only
/// spheres wholly inside it occlude. The result is in front-to-back order, ties by index.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "draw_list.hpp"

namespace superdem::render {

struct CullView {
  Eigen::Matrix4d view;
  Eigen::Matrix4d projection;
  bool perspective = false;
  int width = 0, height = 0;  ///< of the render target, in pixels
  double near_distance = 0;   ///< spheres crossing the near plane are always kept
};

/// Indices into `spheres` of those that may be visible, nearest first.
std::vector<std::uint32_t> cull_spheres(const std::vector<SphereInstance>& spheres,
                                        const CullView& view, const std::optional<ClipBox>& clip,
                                        bool occlusion);

/// For mesh instances: indices of those that may be visible (tested with their bounding sphere,
/// occluding with their inscribed sphere), nearest first.
std::vector<std::uint32_t> cull_mesh_instances(const MeshBatch& batch, const CullView& view,
                                               const std::optional<ClipBox>& clip, bool occlusion);

}  // namespace superdem::render
