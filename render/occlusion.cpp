#include "occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace superdem::render {
namespace {

struct Candidate {
  Vec3 world;
  double test_radius;      ///< bounds everything drawn for it
  double occluder_radius;  ///< a ball this large around the centre is solid (0: not an occluder)
};

bool outside_clip(const Vec3& c, double r, const ClipBox& clip) {
  return ((c.array() + r) < clip.lo.array()).any() || ((c.array() - r) > clip.hi.array()).any();
}
bool inside_clip(const Vec3& c, double r, const ClipBox& clip) {
  return ((c.array() - r) >= clip.lo.array()).all() && ((c.array() + r) <= clip.hi.array()).all();
}

/// A coarse depth buffer: per tile of kTile x kTile pixels, the largest distance (along the view
/// axis) at which the tile is certainly covered already.
class TileDepth {
 public:
  static constexpr int kTile = 8;
  TileDepth(int width, int height)
      : nx_((width + kTile - 1) / kTile),
        ny_((height + kTile - 1) / kTile),
        depth_(static_cast<std::size_t>(nx_) * ny_, std::numeric_limits<double>::infinity()) {}

  /// True if some tile overlapping the pixel box [x0, x1] x [y0, y1] is not covered in front of
  /// `nearest`. With `exact` = (cx, cy, radius in pixels, pixels per a) of an orthographic
  /// sphere, only tiles the sphere's disc touches count, each with the sphere's nearest depth
  /// over that tile.
  bool may_show(double x0, double y0, double x1, double y1, double nearest,
                const Eigen::Vector4d* exact = nullptr) const {
    const int tx0 = std::max(0, static_cast<int>(std::floor(x0 / kTile)));
    const int ty0 = std::max(0, static_cast<int>(std::floor(y0 / kTile)));
    const int tx1 = std::min(nx_ - 1, static_cast<int>(std::floor(x1 / kTile)));
    const int ty1 = std::min(ny_ - 1, static_cast<int>(std::floor(y1 / kTile)));
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx) {
        double front = nearest;
        if (exact) {
          const auto& e = *exact;
          const double dx = std::max({tx * kTile - e[0], e[0] - (tx + 1) * kTile, 0.0});
          const double dy = std::max({ty * kTile - e[1], e[1] - (ty + 1) * kTile, 0.0});
          const double l2 = dx * dx + dy * dy;  // nearest point of the tile to the centre
          if (l2 >= e[2] * e[2]) continue;
          front = nearest + (e[2] - std::sqrt(e[2] * e[2] - l2)) / e[3];
        }
        // (the small allowance keeps surfaces that touch in depth from being culled by rounding)
        if (depth_[static_cast<std::size_t>(ty) * nx_ + tx] >= front - 1e-9 * (1 + std::abs(front)))
          return true;
      }
    return false;
  }

  /// Marks the tiles lying wholly inside the disc (cx, cy, radius) as covered at `distance`, or,
  /// with `per_pixel` > 0 (orthographic: pixels per a), at the sphere's front depth at the tile
  /// corner farthest from the centre, the farthest front depth over the tile.
  void cover_disc(double cx, double cy, double radius, double distance, double per_pixel = 0) {
    const int ty0 = std::max(0, static_cast<int>(std::floor((cy - radius) / kTile)));
    const int ty1 = std::min(ny_ - 1, static_cast<int>(std::floor((cy + radius) / kTile)));
    for (int ty = ty0; ty <= ty1; ++ty) {
      const double y0 = ty * kTile, y1 = y0 + kTile;
      const double dy = std::max(std::abs(y0 - cy), std::abs(y1 - cy));
      if (dy >= radius) continue;
      const double half = std::sqrt(radius * radius - dy * dy);
      const int tx0 = std::max(0, static_cast<int>(std::ceil((cx - half) / kTile)));
      const int tx1 = std::min(nx_ - 1, static_cast<int>(std::floor((cx + half) / kTile)) - 1);
      for (int tx = tx0; tx <= tx1; ++tx) {
        double depth = distance;
        if (per_pixel > 0) {
          const double dx = std::max(std::abs(tx * kTile - cx), std::abs((tx + 1) * kTile - cx));
          depth -= std::sqrt(std::max(0.0, radius * radius - dx * dx - dy * dy)) / per_pixel;
        }
        double& d = depth_[static_cast<std::size_t>(ty) * nx_ + tx];
        d = std::min(d, depth);
      }
    }
  }

 private:
  int nx_, ny_;
  std::vector<double> depth_;
};

std::vector<std::uint32_t> cull(const std::vector<Candidate>& candidates, const CullView& v,
                                const std::optional<ClipBox>& clip, bool occlusion) {
  const std::size_t n = candidates.size();
  std::vector<Vec3> centre(n);  // view space
  std::vector<double> nearest(n);
  for (std::size_t i = 0; i < n; ++i) {
    centre[i] = (v.view * candidates[i].world.homogeneous()).head<3>();
    nearest[i] = -centre[i].z() - candidates[i].test_radius;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return nearest[a] != nearest[b] ? nearest[a] < nearest[b] : a < b;
  });
  const double w = v.width, h = v.height;
  const double fx = 0.5 * w * v.projection(0, 0), fy = 0.5 * h * v.projection(1, 1);
  const double ox = 0.5 * w * (1 + v.projection(0, 3)), oy = 0.5 * h * (1 + v.projection(1, 3));
  TileDepth tiles(v.width, v.height);
  std::vector<std::uint32_t> kept;
  kept.reserve(n);
  for (const std::uint32_t i : order) {
    const Candidate& c = candidates[i];
    if (clip && outside_clip(c.world, c.test_radius, *clip)) continue;
    const Vec3& p = centre[i];
    const double r = c.test_radius, distance = -p.z();
    double x0, x1, y0, y1, px, py, scale;
    if (!v.perspective) {
      px = ox + fx * p.x(), py = oy + fy * p.y(), scale = std::min(fx, fy);
      x0 = px - fx * r, x1 = px + fx * r, y0 = py - fy * r, y1 = py + fy * r;
    } else {
      if (distance - r <= v.near_distance) {  // crosses the near plane: keep, never occlude
        kept.push_back(i);
        continue;
      }
      // The projected box of the sphere's bounding cube bounds its projection.
      x0 = y0 = std::numeric_limits<double>::infinity(), x1 = y1 = -x0;
      for (int k = 0; k < 8; ++k) {
        const Vec3 q = p + r * Vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
        const double qx = 0.5 * w + fx * q.x() / -q.z(), qy = 0.5 * h + fy * q.y() / -q.z();
        x0 = std::min(x0, qx), x1 = std::max(x1, qx), y0 = std::min(y0, qy), y1 = std::max(y1, qy);
      }
      px = 0.5 * w + fx * p.x() / distance, py = 0.5 * h + fy * p.y() / distance;
      scale = std::min(fx, fy) / distance;
    }
    if (x1 < 0 || y1 < 0 || x0 > w || y0 > h) continue;  // off screen
    // Orthographic: per tile, the sphere's own nearest depth there (r - sqrt(r^2 - l^2) behind
    // its nearest point, l the tile's distance from the centre).
    const Eigen::Vector4d exact(px, py, r * scale, scale);
    if (occlusion && !tiles.may_show(x0, y0, x1, y1, nearest[i], v.perspective ? nullptr : &exact))
      continue;
    kept.push_back(i);
    const double solid = c.occluder_radius;
    if (occlusion && solid > 0 && (!clip || inside_clip(c.world, c.test_radius, *clip)))
      // The ray through any point of the projected equatorial disc enters the ball before it
      // reaches the disc, so there the surface is nearer than the centre's distance.
      // Orthographic rays are parallel, so there the front depth over a tile is exact.
      tiles.cover_disc(px, py, solid * scale, distance, v.perspective ? 0.0 : scale);
  }
  return kept;
}

Vec3 to_vec(const std::array<float, 3>& a) {
  return Vec3(a[0], a[1], a[2]);
}

}  // namespace

std::vector<std::uint32_t> cull_spheres(const std::vector<SphereInstance>& spheres,
                                        const CullView& view, const std::optional<ClipBox>& clip,
                                        bool occlusion) {
  std::vector<Candidate> c;
  c.reserve(spheres.size());
  for (const SphereInstance& s : spheres) c.push_back({to_vec(s.centre), s.radius, s.radius});
  return cull(c, view, clip, occlusion);
}

std::vector<std::uint32_t> cull_mesh_instances(const MeshBatch& batch, const CullView& view,
                                               const std::optional<ClipBox>& clip, bool occlusion) {
  std::vector<Candidate> c;
  c.reserve(batch.instances.size());
  for (const MeshInstance& m : batch.instances) {
    const double scale = m.position_scale[3];
    const Vec3 centre(m.position_scale[0], m.position_scale[1], m.position_scale[2]);
    c.push_back({centre, batch.bounding_radius * scale,
                 batch.translucent ? 0.0 : batch.inscribed_radius * scale});
  }
  return cull(c, view, clip, occlusion);
}

}  // namespace superdem::render
