#pragma once
/// The GPU pipeline (OSMesa, off-screen): a deferred G-buffer pass (ray-cast sphere impostors
/// with exact per-pixel depth, and opaque meshes), screen-space ambient occlusion, Blinn-Phong
/// shading with a key and a fill light, depth-edge outlines, translucent meshes blended on top,
/// and a box-filter downsample of the k x k supersampled image. Guarantees: the output depends
/// only on the draw list, the camera and the settings (fixed draw order, no time, no randomness:
/// llvmpipe rasterises deterministically), and GPU memory is a fixed number of full-size
/// buffers (about 20 bytes per supersampled pixel) plus the draw list.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "camera.hpp"
#include "colour.hpp"
#include "draw_list.hpp"

namespace superdem::render {

struct Lighting {
  Vec3 key_direction{-0.45, 0.55, 0.70};  ///< towards the key light, camera frame (x right, y up)
  Vec3 fill_direction{0.6, -0.15, 0.55};  ///< towards the fill light, camera frame
  double key = 0.80;                      ///< diffuse intensity of the key light
  double fill = 0.25;                     ///< diffuse intensity of the fill light
  double ambient = 0.30;                  ///< hemispheric ambient, scaled by ambient occlusion
  double specular = 0.30;                 ///< Blinn-Phong specular of the key light
  double shininess = 48.0;
};

struct AmbientOcclusion {
  bool enabled = true;
  double radius = 0.6;    ///< sampling radius, in a
  double strength = 1.0;  ///< 0: none, 1: full
};

struct RenderSettings {
  int width = 1024, height = 1024;  ///< of the output image, in pixels
  int supersample = 2;              ///< render at k x the size, box-filter down
  Rgb background{1, 1, 1};
  Lighting lighting;
  AmbientOcclusion ao;
  double outline = 0.35;        ///< darkening of depth edges (silhouettes), 0 to turn off
  double outline_depth = 0.25;  ///< depth gap (in a) across one output pixel that is an edge
  int surface_grid = 8;         ///< grid lines per cube patch on translucent surfaces, 0 for none
  bool occlusion_culling = true;
  bool profile = false;  ///< wait for the GPU after each pass and time it (slower overall)
};

/// An 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::uint8_t* pixel(int x, int y) {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
  }
};

struct RenderStats {
  std::size_t spheres_given = 0, spheres_drawn = 0;
  std::size_t mesh_instances_given = 0, mesh_instances_drawn = 0;
  double cull_seconds = 0, gpu_seconds = 0;
  std::vector<std::pair<std::string, double>> pass_seconds;  ///< with RenderSettings::profile
};

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image render(const DrawList& scene, const Camera& camera, const RenderSettings& settings,
               RenderStats* stats = nullptr);
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace superdem::render
