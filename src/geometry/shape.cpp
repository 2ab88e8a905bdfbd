#include "geometry/shape.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "io/error.hpp"

namespace superdem {

namespace {

/// Points of a Fibonacci lattice on the unit sphere: near-uniform, deterministic.
std::vector<Vec3> fibonacci_directions(int count) {
  std::vector<Vec3> directions;
  directions.reserve(count);
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / count;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * k;
    directions.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return directions;
}

}  // namespace

std::vector<int> exposed_spheres(const SphereList& spheres, double margin, int samples) {
  const std::vector<Vec3> directions = fibonacci_directions(samples);
  std::vector<int> exposed;
  for (int i = 0; i < static_cast<int>(spheres.size()); ++i) {
    const Sphere& si = spheres[i];
    // Only spheres that overlap si can cover part of its surface.
    std::vector<int> neighbours;
    for (int j = 0; j < static_cast<int>(spheres.size()); ++j) {
      if (j == i) continue;
      const double reach = spheres[j].radius + si.radius;
      if ((spheres[j].centre - si.centre).squaredNorm() < reach * reach) neighbours.push_back(j);
    }
    bool is_exposed = false;
    for (const Vec3& n : directions) {
      const Vec3 p = si.centre + si.radius * n;
      bool covered = false;
      for (int j : neighbours) {
        const double depth = spheres[j].radius - (p - spheres[j].centre).norm();
        if (depth > margin * si.radius) {
          covered = true;
          break;
        }
      }
      if (!covered) {
        is_exposed = true;
        break;
      }
    }
    if (is_exposed) exposed.push_back(i);
  }
  return exposed;
}

Shape make_shape(std::string name, const SphereList& spheres, double mass,
                 const Vec3& centre_of_mass, const Mat3& inertia_tensor, const std::string& where) {
  if (spheres.empty()) throw Error(where, "a shape needs at least one sphere");
  for (size_t k = 0; k < spheres.size(); ++k) {
    if (!(spheres[k].radius > 0.0) || !spheres[k].centre.allFinite())
      throw Error(where, "sphere " + std::to_string(k) + " has a non-positive radius or a non-finite centre");
  }
  if (!(mass > 0.0)) throw Error(where, "the body mass must be positive");
  const Mat3 symmetric = 0.5 * (inertia_tensor + inertia_tensor.transpose());
  Eigen::SelfAdjointEigenSolver<Mat3> solver(symmetric);
  Vec3 moments = solver.eigenvalues();
  if (!(moments.minCoeff() > 0.0)) throw Error(where, "the inertia tensor is not positive definite");
  // Principal moments satisfying the triangle inequality is what a real mass distribution gives.
  if (moments(0) + moments(1) < moments(2) * (1.0 - 1e-9))
    throw Error(where, "the principal moments violate I1 + I2 >= I3: not a physical body");

  Shape shape;
  shape.name = std::move(name);
  shape.file_centre_of_mass = centre_of_mass;
  const double scale = moments.maxCoeff();
  const bool isotropic = (moments.maxCoeff() - moments.minCoeff()) <= 1e-12 * scale;
  const bool diagonal =
      (symmetric - Mat3(symmetric.diagonal().asDiagonal())).cwiseAbs().maxCoeff() <= 1e-12 * scale;
  Mat3 axes = Mat3::Identity();  // columns: principal axes in the file frame
  if (isotropic) {
    moments.setConstant(symmetric.trace() / 3.0);
  } else if (diagonal) {
    moments = symmetric.diagonal();  // keep the file's axes when they are principal already
  } else {
    axes = solver.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  }
  shape.isotropic = isotropic;
  shape.mass_properties = {mass, moments};
  shape.body_from_file = Quat(Mat3(axes.transpose()));
  for (const Sphere& s : spheres) {
    shape.spheres.push_back({axes.transpose() * (s.centre - centre_of_mass), s.radius});
  }
  shape.contact_spheres = exposed_spheres(shape.spheres, burial_margin);
  shape.max_radius = 0.0;
  shape.min_radius = spheres.front().radius;
  for (const Sphere& s : shape.spheres) {
    shape.max_radius = std::max(shape.max_radius, s.radius);
    shape.min_radius = std::min(shape.min_radius, s.radius);
  }
  shape.orientation_free =
      isotropic && shape.spheres.size() == 1 && shape.spheres[0].centre.norm() <= 1e-15 * shape.max_radius;
  for (int k : shape.contact_spheres) {
    const Sphere& s = shape.spheres[k];
    shape.bounding_radius = std::max(shape.bounding_radius, s.centre.norm() + s.radius);
    shape.half_extent = shape.half_extent.cwiseMax(s.centre.cwiseAbs() + Vec3::Constant(s.radius));
  }
  shape.groups = make_sphere_groups(shape.spheres, shape.contact_spheres);
  return shape;
}

Shape make_sphere_shape(std::string name, double radius) {
  const double mass = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const Mat3 inertia = (0.4 * mass * radius * radius) * Mat3::Identity();
  const std::string where = name;
  return make_shape(std::move(name), {{Vec3::Zero(), radius}}, mass, Vec3::Zero(), inertia, where);
}

}  // namespace superdem
