#pragma once
/// The camera: where it is, what it sees, and how that becomes GL matrices. Guarantees: the view
/// matrix is right-handed (camera looks down its -z, `up` is made orthogonal to the view
/// direction); `fit_camera` frames every given bounding sphere entirely inside the image with the
/// requested margin, for both projections; near and far planes always enclose the bounds.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "math/vec.hpp"

namespace superdem::render {

enum class Projection { orthographic, perspective };

struct Camera {
  Projection projection = Projection::orthographic;
  Vec3 eye{0, 0, 10};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  double ortho_height = 10.0;  ///< orthographic: the world height the image spans, in a
  double fov_y_deg = 30.0;     ///< perspective: the vertical field of view
  double near_distance = 0.1;  ///< along the view direction, in a
  double far_distance = 100.0;
};

/// A direction from the target to the eye, with the up vector that goes with it.
struct CameraPreset {
  Vec3 to_eye;
  Vec3 up;
};

/// `iso` (along the cube diagonal), `oblique` (a three-quarter view that shows three faces
/// unequally), `x`, `y`, `z`, `-x`, `-y`, `-z` (eye on that axis). Empty for an unknown name.
std::optional<CameraPreset> camera_preset(const std::string& name);
std::vector<std::string> camera_preset_names();

/// The camera frame for a view direction: right, up, and back (from the target to the eye).
struct ViewAxes {
  Vec3 right, up, back;
};
ViewAxes view_axes(const Vec3& to_eye, const Vec3& up_hint);

/// Pixel coordinates (x right, y down, origin at the top-left corner) of a world point.
Eigen::Vector2d project_to_pixel(const Camera& camera, int width, int height, const Vec3& point);

struct BoundingSphere {
  Vec3 centre;
  double radius;
};

/// Orientation from `preset`, target and zoom (orthographic height or perspective distance)
/// chosen so that all `bounds` fit with `margin` (a fraction of the image) on each side.
Camera fit_camera(const std::vector<BoundingSphere>& bounds, const CameraPreset& preset,
                  Projection projection, double aspect, double margin, double fov_y_deg);

/// Width over height of the bounds seen from `preset` (for choosing an image height).
double bounds_aspect(const std::vector<BoundingSphere>& bounds, const CameraPreset& preset);

/// Output pixels per a at the target's distance (for choosing mesh resolutions).
double pixels_per_unit(const Camera& camera, int height);

/// Sets near and far so the bounds lie between them (keeps eye, target, up).
void fit_depth_range(Camera& camera, const std::vector<BoundingSphere>& bounds);

Eigen::Matrix4d view_matrix(const Camera& camera);
Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect);

}  // namespace superdem::render
