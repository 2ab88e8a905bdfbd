#include "scene_build.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "io/error.hpp"
#include "superball_mesh.hpp"
#include "visibility.hpp"

namespace superdem::render {
namespace {

std::array<std::uint8_t, 4> bytes(const Rgb& c, double alpha = 1.0) {
  auto b = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
  };
  return {b(c.r), b(c.g), b(c.b), b(alpha)};
}

/// Wraps x into [lo, lo + length), robust to x exactly at the upper face.
double wrap(double x, double lo, double length) {
  double u = std::fmod(x - lo, length);
  if (u < 0) u += length;
  if (u >= length) u -= length;
  return lo + u;
}

bool reaches_into(const Vec3& c, double r, const ClipBox& box) {
  return ((c.array() + r) >= box.lo.array()).all() && ((c.array() - r) <= box.hi.array()).all();
}

}  // namespace

double clump_bounding_radius(const ShapeGeometry& shape) {
  double r = 0;
  for (const Sphere& s : shape.spheres) r = std::max(r, s.centre.norm() + s.radius);
  return r;
}

PlacedScene place_packing(const Packing& packing, const PackingStyle& style) {
  PlacedScene scene;
  const bool has_box = packing.box_lo && packing.box_length;
  const bool clip = style.clip_to_box || style.slab;
  if (clip && !has_box) throw Error("", "clipping to the box needs a box in the packing's header");
  if (has_box && clip) {
    ClipBox box{*packing.box_lo, *packing.box_lo + *packing.box_length};
    if (style.slab) {
      const auto [axis, lo, hi] = *style.slab;
      if (!(hi > lo)) throw Error("--slab", "the slab's upper bound must exceed its lower bound");
      box.lo[axis] = std::max(box.lo[axis], lo);
      box.hi[axis] = std::min(box.hi[axis], hi);
      if (!(box.hi[axis] > box.lo[axis])) throw Error("--slab", "the slab does not meet the box");
    }
    scene.clip = box;
  }
  if (style.colour_by == ColourBy::scalar || style.colour_by == ColourBy::contacts) {
    double lo = INFINITY, hi = -INFINITY;
    for (const BodyPose& b : packing.bodies)
      if (b.scalar) lo = std::min(lo, *b.scalar), hi = std::max(hi, *b.scalar);
    if (!(hi >= lo))
      throw Error("", "colouring by a scalar, but no body has one (give --scalar FILE)");
    if (style.scalar_range) std::tie(lo, hi) = *style.scalar_range;
    if (style.colour_by == ColourBy::contacts) lo = std::floor(lo), hi = std::ceil(hi);
    if (hi <= lo) hi = lo + 1;  // a constant field: every body takes the bottom colour
    scene.scalar_range = {lo, hi};
  }
  std::set<int> species;
  std::vector<double> radius(packing.shapes.size());
  for (std::size_t i = 0; i < packing.shapes.size(); ++i)
    radius[i] = clump_bounding_radius(packing.shapes[i]);
  for (const BodyPose& b : packing.bodies) {
    if (b.shape < 0 || b.shape >= static_cast<int>(packing.shapes.size()))
      throw Error("", "body " + std::to_string(b.id) + " names shape " + std::to_string(b.shape) +
                          ", which does not exist");
    PlacedBody placed;
    placed.shape = b.shape;
    placed.orientation = b.orientation;
    placed.position = b.position;
    if (has_box)
      for (int k = 0; k < 3; ++k)
        placed.position[k] = wrap(b.position[k], (*packing.box_lo)[k], (*packing.box_length)[k]);
    switch (style.colour_by) {
      case ColourBy::body:
        placed.colour = body_colour(b.id);
        break;
      case ColourBy::orientation:
        placed.colour = orientation_colour(b.orientation, style.orientation_axis);
        break;
      case ColourBy::species:
        placed.colour = species_colour(b.species);
        break;
      case ColourBy::uniform:
        placed.colour = style.uniform_colour;
        break;
      case ColourBy::contacts: {
        // Integers outside the range take its end colours.
        const auto [lo, hi] = *scene.scalar_range;
        placed.colour = b.scalar ? count_colour((std::round(*b.scalar) - lo) / (hi - lo))
                                 : Rgb{0.6f, 0.6f, 0.6f};
        break;
      }
      case ColourBy::scalar: {
        const auto [lo, hi] = *scene.scalar_range;
        placed.colour =
            b.scalar ? sequential_colour((*b.scalar - lo) / (hi - lo)) : Rgb{0.6f, 0.6f, 0.6f};
        break;
      }
    }
    species.insert(b.species);
    if (!scene.clip) {
      scene.bodies.push_back(placed);
      continue;
    }
    // Every periodic image that reaches into the clip box, in a fixed order of shifts.
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          PlacedBody image = placed;
          image.position += packing.box_length->cwiseProduct(Vec3(i, j, k));
          if (reaches_into(image.position, radius[b.shape], *scene.clip))
            scene.bodies.push_back(image);
        }
  }
  scene.species.assign(species.begin(), species.end());
  return scene;
}

std::vector<BoundingSphere> scene_bounds(const PlacedScene& scene,
                                         const std::vector<ShapeGeometry>& shapes) {
  std::vector<BoundingSphere> bounds;
  if (scene.clip) {
    for (int c = 0; c < 8; ++c)
      bounds.push_back({Vec3(c & 1 ? scene.clip->hi.x() : scene.clip->lo.x(),
                             c & 2 ? scene.clip->hi.y() : scene.clip->lo.y(),
                             c & 4 ? scene.clip->hi.z() : scene.clip->lo.z()),
                        0.0});
    return bounds;
  }
  std::vector<double> radius;
  for (const ShapeGeometry& s : shapes) radius.push_back(clump_bounding_radius(s));
  for (const PlacedBody& b : scene.bodies) bounds.push_back({b.position, radius[b.shape]});
  return bounds;
}

DrawList make_draw_list(const PlacedScene& scene, const std::vector<ShapeGeometry>& shapes,
                        const DrawOptions& options) {
  DrawList list;
  list.clip = scene.clip;
  const int cells = superball_mesh_cells(options.pixels_per_a);
  std::map<int, std::size_t> opaque_batch, surface_batch;  // shape -> index into list.meshes
  auto batch_for = [&](int shape, bool translucent) -> MeshBatch& {
    auto& index = translucent ? surface_batch : opaque_batch;
    if (const auto it = index.find(shape); it != index.end()) return list.meshes[it->second];
    const ShapeGeometry& g = shapes[shape];
    if (!g.superball_s)
      throw Error(g.source,
                  "the superball exponent s of this clump is unknown (no `# s = ...` "
                  "header line); give it with --s");
    MeshBatch batch;
    batch.mesh = std::make_shared<Mesh>(superball_mesh(*g.superball_s, g.half_width, cells));
    batch.translucent = translucent;
    float r = 0;
    for (std::size_t v = 0; v < batch.mesh->positions.size(); v += 3)
      r = std::max(r, std::hypot(batch.mesh->positions[v], batch.mesh->positions[v + 1],
                                 batch.mesh->positions[v + 2]));
    batch.bounding_radius = r;
    // The superball holds the ball of radius a; flat triangles dip inside it by their sagitta,
    // well under 3% of a at 8 or more cells.
    batch.inscribed_radius = static_cast<float>(0.97 * g.half_width);
    index[shape] = list.meshes.size();
    list.meshes.push_back(std::move(batch));
    return list.meshes.back();
  };
  std::map<int, std::vector<int>> exposed;  // once per shape
  for (std::size_t n = 0; n < scene.bodies.size(); ++n) {
    const PlacedBody& b = scene.bodies[n];
    const Vec3 p = b.position;
    const Quat& q = b.orientation;
    if (b.faded) {
      batch_for(b.shape, true)
          .instances.push_back({{float(p.x()), float(p.y()), float(p.z()), 1.0f},
                                {float(q.w()), float(q.x()), float(q.y()), float(q.z())},
                                bytes(b.colour, options.faded_alpha)});
      continue;
    }
    if (options.draw_as == DrawAs::superballs) {
      batch_for(b.shape, false)
          .instances.push_back({{float(p.x()), float(p.y()), float(p.z()), 1.0f},
                                {float(q.w()), float(q.x()), float(q.y()), float(q.z())},
                                bytes(b.colour)});
    } else {
      auto it = exposed.find(b.shape);
      if (it == exposed.end())
        it = exposed.emplace(b.shape, exposed_spheres(shapes[b.shape].spheres)).first;
      const Eigen::Matrix3d r = q.toRotationMatrix();
      for (const int i : it->second) {
        const Sphere& s = shapes[b.shape].spheres[i];
        const Vec3 c = p + r * s.centre;
        list.spheres.push_back({{float(c.x()), float(c.y()), float(c.z())},
                                float(s.radius),
                                bytes(b.colour),
                                static_cast<std::uint32_t>(n)});
      }
    }
    if (options.ideal_surface)
      batch_for(b.shape, true)
          .instances.push_back({{float(p.x()), float(p.y()), float(p.z()), 1.0f},
                                {float(q.w()), float(q.x()), float(q.y()), float(q.z())},
                                bytes(options.surface_colour, options.surface_alpha)});
  }
  return list;
}

}  // namespace superdem::render
