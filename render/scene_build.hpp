#pragma once
/// From what was read (clumps, packings) to what is drawn (a DrawList): placement, periodic
/// images, clipping, colouring, and the choice of spheres or ideal superball meshes.
/// Guarantees: bodies keep the input order (periodic images follow their body, shifts in a
/// fixed order); with wrapping every body's centre lies in [lo, lo + L) of the box; with a clip
/// box every periodic image that reaches into the box is placed and the renderer cuts it at the
/// box; buried clump spheres (visibility.hpp) are never drawn.
#include <optional>
#include <string>
#include <vector>

#include "camera.hpp"
#include "colour.hpp"
#include "draw_list.hpp"
#include "scene.hpp"

namespace superdem::render {

/// `contacts` colours an integer per body (the contact count, in BodyPose::scalar) with one
/// count_colour step per integer of the range and a legend of swatches.
enum class ColourBy { body, orientation, species, scalar, contacts, uniform };
enum class DrawAs { spheres, superballs };

/// One body as it will appear: its shape, pose and colour.
struct PlacedBody {
  int shape = 0;
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Rgb colour;
  /// Drawn only as its ideal superball, translucent (context around a local structure).
  bool faded = false;
};

struct PlacedScene {
  std::vector<PlacedBody> bodies;
  std::optional<ClipBox> clip;
  std::optional<std::pair<double, double>> scalar_range;  ///< when colouring by a scalar
  std::vector<int> species;                               ///< present, ascending
};

struct PackingStyle {
  ColourBy colour_by = ColourBy::orientation;
  Vec3 orientation_axis{0, 0, 1};  ///< world axis whose body-frame direction is coloured
  Rgb uniform_colour{0.55f, 0.70f, 0.85f};
  bool clip_to_box = false;  ///< cut at the box, periodic images filling it
  /// Keep only lo <= x[axis] <= hi (absolute coordinates, in a); implies clipping.
  std::optional<std::tuple<int, double, double>> slab;
  std::optional<std::pair<double, double>> scalar_range;  ///< default: the data's range
};

/// Throws superdem::Error when the style needs what the packing lacks (a box to clip or wrap,
/// scalars to colour by).
PlacedScene place_packing(const Packing& packing, const PackingStyle& style);

/// Bounding spheres of what is drawn, for framing: the clip box if there is one, else each
/// body's bounding sphere.
std::vector<BoundingSphere> scene_bounds(const PlacedScene& scene,
                                         const std::vector<ShapeGeometry>& shapes);

/// Radius of the sphere around the body origin that holds every clump sphere.
double clump_bounding_radius(const ShapeGeometry& shape);

struct DrawOptions {
  DrawAs draw_as = DrawAs::spheres;
  double pixels_per_a = 100;   ///< output pixels per a, for the mesh resolution
  bool ideal_surface = false;  ///< also draw each body's ideal superball, translucent
  Rgb surface_colour{0.87f, 0.91f, 0.95f};
  double surface_alpha = 0.22;
  double faded_alpha = 0.18;  ///< opacity of faded bodies facing the camera
};

/// Throws superdem::Error naming the shape's file if a superball is asked for a shape whose
/// exponent s is unknown.
DrawList make_draw_list(const PlacedScene& scene, const std::vector<ShapeGeometry>& shapes,
                        const DrawOptions& options);

}  // namespace superdem::render
