#include "geometry/union_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace superdem {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

/// A 3-D half-space normal·X >= offset with a non-vertical normal (it clips every cross-section).
struct HalfSpace {
  Vec3 normal;  ///< unit
  double offset;
};

/// Region of integration: the half-spaces and the z-range.
struct Domain {
  std::vector<HalfSpace> planes;
  double z_min = -1e300;
};

/// Integrands per unit height: A, Mx, My, zA, Mxx, Myy, z²A, Mxy, zMx, zMy (∫∫ over the section).
using Integrand = std::array<double, 10>;
constexpr std::size_t n_moments = 6;  ///< section moments 1, x, y, x², y², xy
using SectionMoments = std::array<double, n_moments>;

/// Green's-theorem densities for the section moments at a boundary point (x, y) moving with
/// velocity (dx, dy): ∫∫f dA = ∮ of these.
void add_green(SectionMoments& m, double x, double y, double dx, double dy, double weight) {
  m[0] += weight * 0.5 * (x * dy - y * dx);
  m[1] += weight * 0.5 * x * x * dy;
  m[2] -= weight * 0.5 * y * y * dx;
  m[3] += weight * x * x * x / 3.0 * dy;
  m[4] -= weight * y * y * y / 3.0 * dx;
  m[5] += weight * 0.5 * x * x * y * dy;
}

// 10-point Gauss–Legendre on [-1, 1] (positive half), for the arc moments: a degree-4
// trigonometric polynomial on sub-arcs of at most π/4 is then integrated to ~1e-15.
constexpr std::array<double, 5> gl10_x{0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                       0.8650633666889845, 0.9739065285171717};
constexpr std::array<double, 5> gl10_w{0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                       0.1494513491505806, 0.0666713443086881};

struct Circle {
  double x, y, r;
};

struct Line {
  double mx, my, gamma;  ///< region mx·x + my·y >= gamma, (mx, my) unit
};

struct Interval {
  double lo, hi;
};

/// Evaluates the section integrals at one height. Holds scratch buffers so that an optimiser's
/// thousands of calls do not allocate.
class SectionIntegrator {
 public:
  SectionIntegrator(const SphereList& spheres, const Domain& domain, bool moments)
      : spheres_(spheres), domain_(domain), moments_(moments) {}

  Integrand operator()(double z) {
    circles_.clear();
    for (const Sphere& s : spheres_) {
      const double dz = z - s.centre.z();
      const double r2 = s.radius * s.radius - dz * dz;
      if (r2 > 0.0) circles_.push_back({s.centre.x(), s.centre.y(), std::sqrt(r2)});
    }
    lines_.clear();
    for (const HalfSpace& h : domain_.planes) {
      const double norm_xy = std::hypot(h.normal.x(), h.normal.y());
      lines_.push_back({h.normal.x() / norm_xy, h.normal.y() / norm_xy,
                        (h.offset - h.normal.z() * z) / norm_xy});
    }
    SectionMoments m{};
    for (std::size_t k = 0; k < circles_.size(); ++k) add_circle_arcs(k, m);
    for (std::size_t i = 0; i < lines_.size(); ++i) add_line_segments(i, m);
    return {m[0], m[1], m[2], z * m[0], m[3], m[4], z * z * m[0], m[5], z * m[1], z * m[2]};
  }

 private:
  void exclude(double start, double length) {
    start = std::fmod(start, two_pi);
    if (start < 0.0) start += two_pi;
    if (start + length > two_pi) {
      excluded_.push_back({start, two_pi});
      excluded_.push_back({0.0, start + length - two_pi});
    } else {
      excluded_.push_back({start, start + length});
    }
  }

  /// The parts of circle k on the boundary of the clipped union: outside every other disc and
  /// inside every half-plane; traversed counter-clockwise.
  void add_circle_arcs(std::size_t k, SectionMoments& m) {
    const Circle& c = circles_[k];
    excluded_.clear();
    for (std::size_t j = 0; j < circles_.size(); ++j) {
      if (j == k) continue;
      const Circle& o = circles_[j];
      const double dx = o.x - c.x, dy = o.y - c.y;
      const double d = std::hypot(dx, dy);
      if (d <= o.r - c.r) {
        // c inside o; identical circles keep the lower index only.
        if (d <= c.r - o.r && k < j) continue;
        return;
      }
      if (d <= c.r - o.r || d >= c.r + o.r) continue;
      const double cos_half = (c.r * c.r + d * d - o.r * o.r) / (2.0 * c.r * d);
      const double half = std::acos(std::clamp(cos_half, -1.0, 1.0));
      exclude(std::atan2(dy, dx) - half, 2.0 * half);
    }
    for (const Line& l : lines_) {
      const double delta = (l.gamma - (l.mx * c.x + l.my * c.y)) / c.r;
      if (delta >= 1.0) return;
      if (delta <= -1.0) continue;
      const double half = std::acos(delta);
      exclude(std::atan2(l.my, l.mx) + half, two_pi - 2.0 * half);
    }
    std::sort(excluded_.begin(), excluded_.end(),
              [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
    double covered_to = 0.0;
    for (const Interval& e : excluded_) {
      if (e.lo > covered_to) add_arc(c, covered_to, e.lo, m);
      covered_to = std::max(covered_to, e.hi);
    }
    if (covered_to < two_pi) add_arc(c, covered_to, two_pi, m);
  }

  void add_arc(const Circle& c, double t1, double t2, SectionMoments& m) const {
    if (!moments_) {
      m[0] += 0.5 * (c.r * c.r * (t2 - t1) + c.r * c.x * (std::sin(t2) - std::sin(t1)) -
                     c.r * c.y * (std::cos(t2) - std::cos(t1)));
      return;
    }
    const int pieces = int(std::ceil((t2 - t1) / (0.25 * std::numbers::pi)));
    const double h = (t2 - t1) / pieces;
    for (int p = 0; p < pieces; ++p) {
      const double mid = t1 + (p + 0.5) * h;
      for (std::size_t g = 0; g < gl10_x.size(); ++g) {
        for (const double sign : {-1.0, 1.0}) {
          const double t = mid + sign * 0.5 * h * gl10_x[g];
          const double ct = std::cos(t), st = std::sin(t);
          add_green(m, c.x + c.r * ct, c.y + c.r * st, -c.r * st, c.r * ct, 0.5 * h * gl10_w[g]);
        }
      }
    }
  }

  /// The parts of edge line i inside the union and inside the other half-planes, traversed with
  /// the region on the left.
  void add_line_segments(std::size_t i, SectionMoments& m) {
    const Line& l = lines_[i];
    const double px = l.gamma * l.mx, py = l.gamma * l.my;  // foot of the line
    const double tx = l.my, ty = -l.mx;                     // direction, region on the left
    double lo = -1e300, hi = 1e300;
    for (std::size_t j = 0; j < lines_.size(); ++j) {
      if (j == i) continue;
      const Line& o = lines_[j];
      const double slope = o.mx * tx + o.my * ty;
      const double need = o.gamma - (o.mx * px + o.my * py);
      if (std::abs(slope) < 1e-300) {
        if (need > 0.0) return;
      } else if (slope > 0.0) {
        lo = std::max(lo, need / slope);
      } else {
        hi = std::min(hi, need / slope);
      }
    }
    if (lo >= hi) return;
    chords_.clear();
    for (const Circle& c : circles_) {
      const double e = l.mx * c.x + l.my * c.y - l.gamma;
      if (std::abs(e) >= c.r) continue;
      const double t_mid = tx * (c.x - px) + ty * (c.y - py);
      const double half = std::sqrt(c.r * c.r - e * e);
      chords_.push_back({t_mid - half, t_mid + half});
    }
    std::sort(chords_.begin(), chords_.end(),
              [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
    std::size_t j = 0;
    while (j < chords_.size()) {
      double a = chords_[j].lo, b = chords_[j].hi;
      for (++j; j < chords_.size() && chords_[j].lo <= b; ++j) b = std::max(b, chords_[j].hi);
      a = std::max(a, lo);
      b = std::min(b, hi);
      if (b > a) add_segment(px + a * tx, py + a * ty, px + b * tx, py + b * ty, m);
    }
  }

  void add_segment(double x1, double y1, double x2, double y2, SectionMoments& m) const {
    if (!moments_) {
      m[0] += 0.5 * (x1 * y2 - x2 * y1);
      return;
    }
    // 3-point Gauss–Legendre: exact for the cubic densities.
    static constexpr std::array<double, 3> x{-0.7745966692414834, 0.0, 0.7745966692414834};
    static constexpr std::array<double, 3> w{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    const double dx = x2 - x1, dy = y2 - y1;
    for (std::size_t g = 0; g < 3; ++g) {
      const double u = 0.5 * (1.0 + x[g]);
      add_green(m, x1 + u * dx, y1 + u * dy, dx, dy, 0.5 * w[g]);
    }
  }

  const SphereList& spheres_;
  const Domain& domain_;
  bool moments_;
  std::vector<Circle> circles_;
  std::vector<Line> lines_;
  std::vector<Interval> excluded_;
  std::vector<Interval> chords_;
};

struct Plane {
  Vec3 normal;  ///< unit
  double offset;
};

/// The plane through the intersection circle of two cutting spheres, if they cut.
bool radical_plane(const Sphere& a, const Sphere& b, Plane& plane) {
  const Vec3 d = b.centre - a.centre;
  const double dist = d.norm();
  if (dist >= a.radius + b.radius || dist <= std::abs(a.radius - b.radius)) return false;
  const double t = (dist * dist + a.radius * a.radius - b.radius * b.radius) / (2.0 * dist);
  plane.normal = d / dist;
  plane.offset = plane.normal.dot(a.centre) + t;
  return true;
}

/// An event of the section topology: a point where surfaces meet, made by `first` (and `second`,
/// `third` when they are spheres; -1 otherwise).
struct Event {
  Vec3 point;
  int first, second, third;
};

/// The points where the line common to planes p and q crosses the sphere.
void add_line_crossings(const Plane& p, const Plane& q, const Sphere& sphere, int i, int j, int k,
                        std::vector<Event>& events) {
  const Vec3 dir = p.normal.cross(q.normal);
  const double c = p.normal.dot(q.normal), det = 1.0 - c * c;
  if (det < 1e-20) return;
  const Vec3 x0 =
      (p.offset - c * q.offset) / det * p.normal + (q.offset - c * p.offset) / det * q.normal;
  const Vec3 u = dir.normalized(), w = x0 - sphere.centre;
  const double b = u.dot(w), disc = b * b - (w.squaredNorm() - sphere.radius * sphere.radius);
  if (disc <= 0.0) return;
  events.push_back({x0 + (-b - std::sqrt(disc)) * u, i, j, k});
  events.push_back({x0 + (-b + std::sqrt(disc)) * u, i, j, k});
}

/// The highest and lowest points of a circle (centre, radius, plane normal `axis`).
void add_circle_extremes(const Vec3& centre, double radius, const Vec3& axis, int i, int j,
                         std::vector<Event>& events) {
  Vec3 up = Vec3::UnitZ() - axis.z() * axis;
  const double norm = up.norm();
  up = norm > 1e-14 ? Vec3(up / norm) : Vec3::Zero();
  events.push_back({centre + radius * up, i, j, -1});
  events.push_back({centre - radius * up, i, j, -1});
}

/// Heights where the section's topology can change, so that the integrand is smooth between
/// them: sphere poles; extreme points of sphere–sphere and sphere–plane circles (two section
/// curves becoming tangent); and the points common to three surfaces (three spheres, two
/// spheres and a plane, a sphere and two planes), where a boundary vertex crosses a curve.
/// An event strictly inside a further sphere is hidden in the union's interior and dropped:
/// the union boundary, hence the section integrals, are smooth there.
std::vector<double> breakpoints(const SphereList& spheres, const Domain& domain, double z_min,
                                double z_max) {
  std::vector<Event> events;
  std::vector<Plane> walls;
  for (const HalfSpace& h : domain.planes) walls.push_back({h.normal, h.offset});
  const int n = int(spheres.size());
  std::vector<Plane> radical(std::size_t(n) * n);
  std::vector<char> cuts(std::size_t(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j)
      cuts[i * n + j] = radical_plane(spheres[i], spheres[j], radical[i * n + j]);
  }
  for (int i = 0; i < n; ++i) {
    const Sphere& a = spheres[i];
    events.push_back({a.centre + a.radius * Vec3::UnitZ(), i, -1, -1});
    events.push_back({a.centre - a.radius * Vec3::UnitZ(), i, -1, -1});
    for (int j = i + 1; j < n; ++j) {
      if (!cuts[i * n + j]) continue;
      const Plane& pij = radical[i * n + j];
      const double t = pij.offset - pij.normal.dot(a.centre);
      add_circle_extremes(a.centre + t * pij.normal, std::sqrt(a.radius * a.radius - t * t),
                          pij.normal, i, j, events);
      for (const Plane& w : walls) add_line_crossings(pij, w, a, i, j, -1, events);
      for (int k = j + 1; k < n; ++k) {
        if (cuts[i * n + k] && cuts[j * n + k])
          add_line_crossings(pij, radical[i * n + k], a, i, j, k, events);
      }
    }
    for (std::size_t p = 0; p < walls.size(); ++p) {
      const double e = walls[p].normal.dot(a.centre) - walls[p].offset;
      if (std::abs(e) < a.radius) {
        add_circle_extremes(a.centre - e * walls[p].normal, std::sqrt(a.radius * a.radius - e * e),
                            walls[p].normal, i, -1, events);
      }
      for (std::size_t q = p + 1; q < walls.size(); ++q)
        add_line_crossings(walls[p], walls[q], a, i, -1, -1, events);
    }
  }
  std::vector<double> z{z_min, z_max};
  for (const Event& e : events) {
    if (e.point.z() < z_min || e.point.z() > z_max) continue;
    bool hidden = false;
    for (int k = 0; k < n && !hidden; ++k) {
      if (k == e.first || k == e.second || k == e.third) continue;
      const double depth = spheres[k].radius - (e.point - spheres[k].centre).norm();
      hidden = depth > 1e-12 * spheres[k].radius;
    }
    if (!hidden) z.push_back(e.point.z());
  }
  std::vector<double> kept;
  std::sort(z.begin(), z.end());
  const double merge = 1e-13 * std::max(1.0, z_max - z_min);
  for (const double value : z) {
    if (kept.empty() || value - kept.back() > merge) kept.push_back(value);
  }
  return kept;
}

// Gauss–Kronrod 7/15 on [-1, 1]: Kronrod nodes (positive half, descending) and weights; the
// Gauss weights belong to the odd-indexed nodes and the centre.
constexpr std::array<double, 8> gk_x{
    0.991455371120812639, 0.949107912342758525, 0.864864423359769073, 0.741531185599394440,
    0.586087235467691130, 0.405845151377397167, 0.207784955007898468, 0.0};
constexpr std::array<double, 8> gk_w{
    0.022935322010529225, 0.063092092629978553, 0.104790010322250184, 0.140653259715525919,
    0.169004726639267903, 0.190350578064785410, 0.204432940075298892, 0.209482141084727828};
constexpr std::array<double, 4> g7_w{0.129484966168869693, 0.279705391489276668,
                                     0.381830050505118945, 0.417959183673469388};

struct Panel {
  Integrand kronrod{};
  double error = 0.0;
};

/// One panel, through the substitution z = z0 + (z1 − z0)(3u² − 2u³): its Jacobian vanishes at
/// both ends, which turns the square-root behaviour at a breakpoint (a cross-section circle
/// appearing, two circles starting to cut) into an analytic one.
Panel integrate_panel(SectionIntegrator& section, double z0, double z1, bool gauss_only) {
  const double length = z1 - z0;
  Panel p;
  double gauss = 0.0;
  for (std::size_t k = gauss_only ? 1 : 0; k < gk_x.size(); k += gauss_only ? 2 : 1) {
    const int copies = k + 1 == gk_x.size() ? 1 : 2;
    for (int c = 0; c < copies; ++c) {
      const double u = 0.5 * (1.0 + (c == 0 ? 1.0 : -1.0) * gk_x[k]);
      const double jacobian = 0.5 * length * 6.0 * u * (1.0 - u);
      const Integrand f = section(z0 + length * u * u * (3.0 - 2.0 * u));
      if (gauss_only) {
        for (std::size_t i = 0; i < f.size(); ++i) p.kronrod[i] += jacobian * g7_w[k / 2] * f[i];
        continue;
      }
      for (std::size_t i = 0; i < f.size(); ++i) p.kronrod[i] += jacobian * gk_w[k] * f[i];
      if (k % 2 == 1) gauss += jacobian * g7_w[k / 2] * f[0];
    }
  }
  p.error = gauss_only ? 0.0 : std::abs(p.kronrod[0] - gauss);
  return p;
}

void refine(SectionIntegrator& section, double z0, double z1, const Panel& panel,
            double tolerance_per_length, int depth, Integrand& total, double& error) {
  if (panel.error <= tolerance_per_length * (z1 - z0) || depth >= 40 || z1 - z0 < 1e-13) {
    for (std::size_t i = 0; i < total.size(); ++i) total[i] += panel.kronrod[i];
    error += panel.error;
    return;
  }
  const double mid = 0.5 * (z0 + z1);
  refine(section, z0, mid, integrate_panel(section, z0, mid, false), tolerance_per_length,
         depth + 1, total, error);
  refine(section, mid, z1, integrate_panel(section, mid, z1, false), tolerance_per_length,
         depth + 1, total, error);
}

/// ∫ over z of the section integrands, and the error estimate of the volume.
Integrand integrate(const SphereList& spheres, const Domain& domain, const UnionOptions& options,
                    double& error) {
  error = 0.0;
  Integrand total{};
  if (spheres.empty()) return total;
  double z_min = 1e300, z_max = -1e300;
  for (const Sphere& s : spheres) {
    z_min = std::min(z_min, s.centre.z() - s.radius);
    z_max = std::max(z_max, s.centre.z() + s.radius);
  }
  z_min = std::max(z_min, domain.z_min);
  if (z_max <= z_min) return total;
  SectionIntegrator section(spheres, domain, options.moments);
  const std::vector<double> z = breakpoints(spheres, domain, z_min, z_max);
  std::vector<Panel> panels;
  double first_pass = 0.0;
  for (std::size_t i = 0; i + 1 < z.size(); ++i) {
    panels.push_back(
        integrate_panel(section, z[i], z[i + 1], options.gauss_only && !options.adaptive));
    first_pass += panels.back().kronrod[0];
  }
  const double tolerance_per_length =
      options.adaptive ? options.relative_tolerance * std::abs(first_pass) / (z_max - z_min)
                       : 1e300;
  for (std::size_t i = 0; i + 1 < z.size(); ++i) {
    refine(section, z[i], z[i + 1], panels[i], tolerance_per_length, 0, total, error);
  }
  return total;
}

/// Mass properties about the origin → about the centroid.
UnionMoments assemble(const Integrand& t, double error) {
  UnionMoments u;
  u.volume = t[0];
  u.volume_error = error;
  if (t[0] <= 0.0) return u;
  u.centroid = Vec3(t[1], t[2], t[3]) / t[0];
  Mat3 second;  // ∫ r rᵀ dV
  second << t[4], t[7], t[8], t[7], t[5], t[9], t[8], t[9], t[6];
  const Mat3 about_origin = second.trace() * Mat3::Identity() - second;
  const Vec3& c = u.centroid;
  u.inertia = about_origin - t[0] * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  return u;
}

}  // namespace

UnionMoments union_moments(const SphereList& spheres, const UnionOptions& options) {
  if (spheres.size() == 1) {
    // One sphere: analytic, so that s = 2's single-sphere clump has fill exactly 1.
    const Sphere& s = spheres.front();
    UnionMoments u;
    u.volume = 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    u.centroid = s.centre;
    u.inertia = 0.4 * u.volume * s.radius * s.radius * Mat3::Identity();
    return u;
  }
  double error = 0.0;
  const Integrand t = integrate(spheres, Domain{}, options, error);
  return assemble(t, error);
}

UnionMoments symmetric_union_moments(const SphereList& generators, const UnionOptions& options) {
  const bool only_origin = generators.size() == 1 && generators.front().centre.isZero();
  if (only_origin) return union_moments(generators, options);
  Domain chamber;
  chamber.planes.push_back({Vec3(0.0, 1.0, -1.0).normalized(), 0.0});  // y >= z
  chamber.planes.push_back({Vec3(1.0, -1.0, 0.0).normalized(), 0.0});  // x >= y
  chamber.z_min = 0.0;                                                 // z >= 0
  double error = 0.0;
  const Integrand t = integrate(generators, chamber, options, error);
  UnionMoments u;
  u.volume = 48.0 * t[0];
  u.volume_error = 48.0 * error;
  // Averaging ∫ r rᵀ over the cube group leaves (1/3)∫|r|² times the identity.
  const double r2 = 48.0 * (t[4] + t[5] + t[6]);
  u.inertia = (2.0 / 3.0) * r2 * Mat3::Identity();
  return u;
}

double union_volume(const SphereList& spheres) {
  UnionOptions options;
  options.moments = false;
  return union_moments(spheres, options).volume;
}

double lens_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  if (d <= std::abs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double gap = r1 + r2 - d;
  return std::numbers::pi * gap * gap *
         (d * d + 2.0 * d * (r1 + r2) - 3.0 * (r1 - r2) * (r1 - r2)) / (12.0 * d);
}

}  // namespace superdem
