// The GPU pipeline against analytic expectations: silhouette area, where Blinn-Phong puts the
// highlight, depth order, occlusion culling that changes nothing, deterministic bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "camera.hpp"
#include "png_io.hpp"
#include "renderer.hpp"

namespace superdem::render {
namespace {

/// One shared context: creating OSMesa contexts is cheap, but there is no need to.
Renderer& renderer() {
  static Renderer r;
  return r;
}

/// Looking down -z from +z at the origin, `height` a across the image.
Camera top_camera(double height) {
  Camera c;
  c.projection = Projection::orthographic;
  c.eye = Vec3(0, 0, 10);
  c.target = Vec3::Zero();
  c.up = Vec3(0, 1, 0);
  c.ortho_height = height;
  c.near_distance = 1;
  c.far_distance = 20;
  return c;
}

SphereInstance sphere(Vec3 c, double r, std::array<std::uint8_t, 4> colour) {
  return {{float(c.x()), float(c.y()), float(c.z())}, float(r), colour, 0};
}

/// Plain settings: no ambient occlusion, no outlines, white background.
RenderSettings plain(int size, int supersample) {
  RenderSettings s;
  s.width = s.height = size;
  s.supersample = supersample;
  s.ao.enabled = false;
  s.outline = 0;
  return s;
}

bool is_background(const std::uint8_t* p) {
  return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

TEST(RenderImage, SphereSilhouetteAreaIsPiRSquared) {
  // r = 1 a on a 4 a wide, 300 px image: 75 px radius.
  DrawList scene;
  scene.spheres.push_back(sphere(Vec3::Zero(), 1.0, {200, 60, 40, 255}));
  const double radius_px = 300 / 4.0;
  const double expected = std::numbers::pi * radius_px * radius_px;
  {
    const Image image = renderer().render(scene, top_camera(4.0), plain(300, 1));
    long covered = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) covered += !is_background(image.pixel(x, y));
    EXPECT_NEAR(covered / expected, 1.0, 0.01) << covered << " pixels, expected " << expected;
  }
  {
    // Supersampled: a black sphere on white, coverage from the linear-light grey level.
    scene.spheres[0].colour = {0, 0, 0, 255};
    RenderSettings s = plain(300, 4);
    s.lighting.specular = 0;
    const Image image = renderer().render(scene, top_camera(4.0), s);
    double covered = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        covered += 1.0 - std::pow(image.pixel(x, y)[0] / 255.0, 2.2);
    EXPECT_NEAR(covered / expected, 1.0, 0.005) << covered << " pixels, expected " << expected;
  }
}

TEST(RenderImage, HighlightSitsWhereTheNormalIsTheHalfVector) {
  // A black sphere shows only the specular term, whose maximum is where n = h = (l + v)/|l + v|;
  // orthographic, so v = +z everywhere, and the image point is centre + r (h.x, -h.y) (y down).
  DrawList scene;
  scene.spheres.push_back(sphere(Vec3::Zero(), 1.0, {0, 0, 0, 255}));
  for (const Vec3& light : {Vec3(-0.45, 0.55, 0.70), Vec3(0.8, 0.1, 0.6), Vec3(0.0, -0.5, 1.0)}) {
    RenderSettings s = plain(256, 2);
    s.lighting.key_direction = light;
    s.lighting.fill = 0;
    s.lighting.ambient = 0;
    s.lighting.specular = 1;
    s.lighting.shininess = 400;
    s.background = {0, 0, 0};
    const Image image = renderer().render(scene, top_camera(3.0), s);
    int best = -1;
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const int v = image.pixel(x, y)[0];
        if (v > best) best = v, sx = sy = n = 0;
        if (v == best) sx += x + 0.5, sy += y + 0.5, n += 1;
      }
    const Vec3 h = (light.normalized() + Vec3(0, 0, 1)).normalized();
    const double px_per_a = 256 / 3.0;
    const double ex = 128 + px_per_a * h.x(), ey = 128 - px_per_a * h.y();
    EXPECT_GT(best, 100);
    EXPECT_NEAR(sx / n, ex, 2.0) << "light " << light.transpose();
    EXPECT_NEAR(sy / n, ey, 2.0) << "light " << light.transpose();
  }
}

TEST(RenderImage, NearerSphereWinsWhereTheyOverlapWhateverTheDrawOrder) {
  // Red at z = 0, blue at z = 1 (nearer to the camera at +z); they overlap around x = 0.
  const SphereInstance red = sphere(Vec3(-0.5, 0, 0), 1.0, {230, 20, 20, 255});
  const SphereInstance blue = sphere(Vec3(0.5, 0, 1), 1.0, {20, 20, 230, 255});
  for (const bool cull : {true, false})
    for (const bool red_first : {true, false}) {
      DrawList scene;
      scene.spheres = red_first ? std::vector{red, blue} : std::vector{blue, red};
      RenderSettings s = plain(200, 2);
      s.occlusion_culling = cull;
      const Image image = renderer().render(scene, top_camera(4.0), s);
      const std::uint8_t* centre = image.pixel(100, 100);
      EXPECT_GT(centre[2], 2 * centre[0]) << "cull " << cull << " red first " << red_first;
      // And each colour where only that sphere is.
      const std::uint8_t* left = image.pixel(100 - 60, 100);
      EXPECT_GT(left[0], 2 * left[2]);
    }
}

/// A little packing: a 5 x 5 x 5 block of overlapping spheres of several colours.
DrawList block_scene() {
  DrawList scene;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const std::uint8_t c = static_cast<std::uint8_t>(40 + 40 * ((i + 2 * j + 3 * k) % 5));
        scene.spheres.push_back(sphere(Vec3(i, j, k) * 0.9 + Vec3(0.05 * (j % 2), 0, 0),
                                       0.5 + 0.05 * ((i + j) % 3),
                                       {c, static_cast<std::uint8_t>(255 - c), 128, 255}));
      }
  return scene;
}

Camera block_camera(Projection projection) {
  std::vector<BoundingSphere> bounds;
  for (const SphereInstance& s : block_scene().spheres)
    bounds.push_back({Vec3(s.centre[0], s.centre[1], s.centre[2]), s.radius});
  return fit_camera(bounds, *camera_preset("iso"), projection, 1.0, 0.05, 30);
}

TEST(RenderImage, OcclusionCullingLeavesTheImageUnchanged) {
  for (const Projection p : {Projection::orthographic, Projection::perspective}) {
    RenderSettings s = plain(256, 2);
    s.ao.enabled = true;
    s.outline = 0.4;
    RenderStats culled_stats;
    const Image culled = renderer().render(block_scene(), block_camera(p), s, &culled_stats);
    s.occlusion_culling = false;
    const Image all = renderer().render(block_scene(), block_camera(p), s);
    EXPECT_LT(culled_stats.spheres_drawn, culled_stats.spheres_given);
    EXPECT_EQ(culled.rgb, all.rgb);
  }
}

TEST(RenderImage, SameSceneGivesTheSamePngBytes) {
  RenderSettings s = plain(192, 2);
  s.ao.enabled = true;
  const std::vector<std::uint8_t> a =
      encode_png(renderer().render(block_scene(), block_camera(Projection::orthographic), s));
  Renderer fresh;  // a second context, too
  const std::vector<std::uint8_t> b =
      encode_png(fresh.render(block_scene(), block_camera(Projection::orthographic), s));
  EXPECT_EQ(a, b);
  EXPECT_GT(a.size(), 1000u);
}

TEST(RenderImage, FittedCameraKeepsEverySphereInside) {
  for (const Projection p : {Projection::orthographic, Projection::perspective}) {
    RenderSettings s = plain(200, 1);
    const Image image = renderer().render(block_scene(), block_camera(p), s);
    // The 5% margin must stay background on every side.
    for (int i = 0; i < 200; ++i)
      for (const auto& [x, y] :
           {std::pair{i, 2}, std::pair{i, 197}, std::pair{2, i}, std::pair{197, i}})
        ASSERT_TRUE(is_background(image.pixel(x, y)))
            << "projection " << int(p) << " at " << x << "," << y;
  }
}

TEST(RenderImage, ClipBoxCapsCutSpheresFlat) {
  // A sphere cut by the plane z = 0, seen from +z: the cap is a flat disc of radius r, lit
  // uniformly (one normal), so every covered pixel has the same colour.
  DrawList scene;
  scene.spheres.push_back(sphere(Vec3::Zero(), 1.0, {180, 180, 180, 255}));
  scene.clip = ClipBox{Vec3(-5, -5, -5), Vec3(5, 5, 0)};
  RenderSettings s = plain(100, 1);
  const Image image = renderer().render(scene, top_camera(3.0), s);
  const std::uint8_t* centre = image.pixel(50, 50);
  const std::uint8_t* off = image.pixel(50 + 25, 50 - 10);
  EXPECT_FALSE(is_background(centre));
  EXPECT_EQ(centre[0], off[0]);
}

}  // namespace
}  // namespace superdem::render
