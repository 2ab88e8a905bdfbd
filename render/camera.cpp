#include "camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace superdem::render {
namespace {

double radians(double deg) {
  return deg * std::numbers::pi / 180.0;
}

}  // namespace

ViewAxes view_axes(const Vec3& to_eye, const Vec3& up_hint) {
  ViewAxes b;
  b.back = to_eye.normalized();
  Vec3 up = up_hint - up_hint.dot(b.back) * b.back;
  if (up.norm() < 1e-9) {  // up parallel to the view: any perpendicular will do
    up = std::abs(b.back.z()) < 0.9 ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
    up -= up.dot(b.back) * b.back;
  }
  b.up = up.normalized();
  b.right = b.up.cross(b.back);
  return b;
}

Eigen::Vector2d project_to_pixel(const Camera& camera, int width, int height, const Vec3& point) {
  const Eigen::Vector4d clip = projection_matrix(camera, double(width) / height) *
                               (view_matrix(camera) * point.homogeneous());
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {0.5 * (x + 1) * width, 0.5 * (1 - y) * height};
}

std::optional<CameraPreset> camera_preset(const std::string& name) {
  const Vec3 z(0, 0, 1);
  if (name == "iso") return CameraPreset{Vec3(1, 1, 1), z};
  if (name == "oblique") return CameraPreset{Vec3(1.0, 0.55, 0.62), z};
  if (name == "x") return CameraPreset{Vec3(1, 0, 0), z};
  if (name == "-x") return CameraPreset{Vec3(-1, 0, 0), z};
  if (name == "y") return CameraPreset{Vec3(0, 1, 0), z};
  if (name == "-y") return CameraPreset{Vec3(0, -1, 0), z};
  if (name == "z") return CameraPreset{Vec3(0, 0, 1), Vec3(0, 1, 0)};
  if (name == "-z") return CameraPreset{Vec3(0, 0, -1), Vec3(0, 1, 0)};
  return std::nullopt;
}

std::vector<std::string> camera_preset_names() {
  return {"iso", "oblique", "x", "-x", "y", "-y", "z", "-z"};
}

Camera fit_camera(const std::vector<BoundingSphere>& bounds, const CameraPreset& preset,
                  Projection projection, double aspect, double margin, double fov_y_deg) {
  const ViewAxes b = view_axes(preset.to_eye, preset.up);
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo(inf, inf, inf), hi(-inf, -inf, -inf);  // in (right, up, back) coordinates
  for (const BoundingSphere& s : bounds) {
    const Vec3 c(s.centre.dot(b.right), s.centre.dot(b.up), s.centre.dot(b.back));
    lo = lo.cwiseMin(c - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(c + Vec3::Constant(s.radius));
  }
  if (bounds.empty()) lo = hi = Vec3::Zero();
  const Vec3 mid = 0.5 * (lo + hi);
  Camera cam;
  cam.projection = projection;
  cam.fov_y_deg = fov_y_deg;
  cam.up = b.up;
  cam.target = mid.x() * b.right + mid.y() * b.up + mid.z() * b.back;
  const double fill = std::max(1e-3, 1.0 - 2.0 * margin);  // fraction of the image the bounds use
  if (projection == Projection::orthographic) {
    const double width = hi.x() - lo.x(), height = hi.y() - lo.y();
    cam.ortho_height = std::max({height, width / aspect, 1e-6}) / fill;
    cam.eye = cam.target + b.back * (0.5 * (hi.z() - lo.z()) + 1.0);
  } else {
    // Each sphere must lie inside the four side planes of the frustum; the plane through the
    // eye at half-angle h is tangent to a sphere at lateral offset u and depth w (towards the
    // eye) when the distance is d = w + (|u| + r / cos h) / tan h.
    const double ty = std::tan(0.5 * radians(fov_y_deg)) * fill;
    const double tx = ty * aspect;
    double distance = 0;
    for (const BoundingSphere& s : bounds) {
      const Vec3 rel = s.centre - cam.target;
      const double u = std::abs(rel.dot(b.right)), v = std::abs(rel.dot(b.up)), w = rel.dot(b.back);
      distance = std::max(distance, w + (u + s.radius * std::sqrt(1 + tx * tx)) / tx);
      distance = std::max(distance, w + (v + s.radius * std::sqrt(1 + ty * ty)) / ty);
    }
    cam.eye = cam.target + b.back * std::max(distance, 1e-3);
  }
  fit_depth_range(cam, bounds);
  return cam;
}

double bounds_aspect(const std::vector<BoundingSphere>& bounds, const CameraPreset& preset) {
  const ViewAxes b = view_axes(preset.to_eye, preset.up);
  double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
  for (const BoundingSphere& s : bounds) {
    const double u = s.centre.dot(b.right), v = s.centre.dot(b.up);
    u0 = std::min(u0, u - s.radius), u1 = std::max(u1, u + s.radius);
    v0 = std::min(v0, v - s.radius), v1 = std::max(v1, v + s.radius);
  }
  return bounds.empty() || !(v1 > v0) ? 1.0 : (u1 - u0) / (v1 - v0);
}

double pixels_per_unit(const Camera& camera, int height) {
  if (camera.projection == Projection::orthographic) return height / camera.ortho_height;
  const double distance = (camera.eye - camera.target).norm();
  return height / (2.0 * std::tan(0.5 * radians(camera.fov_y_deg)) * distance);
}

void fit_depth_range(Camera& camera, const std::vector<BoundingSphere>& bounds) {
  const Vec3 forward = (camera.target - camera.eye).normalized();
  double nearest = std::numeric_limits<double>::infinity(), farthest = 0;
  for (const BoundingSphere& s : bounds) {
    const double d = (s.centre - camera.eye).dot(forward);
    nearest = std::min(nearest, d - s.radius);
    farthest = std::max(farthest, d + s.radius);
  }
  if (bounds.empty() || farthest <= 0) {
    nearest = 0.1;
    farthest = 100;
  }
  const double pad = 0.01 * (farthest - std::min(nearest, farthest)) + 1e-3;
  farthest += pad;
  if (camera.projection == Projection::orthographic)
    nearest -= pad;  // an orthographic near plane may sit behind the eye
  else
    nearest = std::max(nearest - pad, 1e-4 * farthest);
  camera.near_distance = nearest;
  camera.far_distance = farthest;
}

Eigen::Matrix4d view_matrix(const Camera& camera) {
  const ViewAxes b = view_axes(camera.eye - camera.target, camera.up);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = b.right.transpose();
  m.block<1, 3>(1, 0) = b.up.transpose();
  m.block<1, 3>(2, 0) = b.back.transpose();
  m(0, 3) = -b.right.dot(camera.eye);
  m(1, 3) = -b.up.dot(camera.eye);
  m(2, 3) = -b.back.dot(camera.eye);
  return m;
}

Eigen::Matrix4d projection_matrix(const Camera& camera, double aspect) {
  const double n = camera.near_distance, f = camera.far_distance;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (camera.projection == Projection::orthographic) {
    const double top = 0.5 * camera.ortho_height, right = top * aspect;
    p(0, 0) = 1.0 / right;
    p(1, 1) = 1.0 / top;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = std::tan(0.5 * radians(camera.fov_y_deg));
    p(0, 0) = 1.0 / (t * aspect);
    p(1, 1) = 1.0 / t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

}  // namespace superdem::render
