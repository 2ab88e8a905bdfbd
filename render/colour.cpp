#include "colour.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace superdem::render {
namespace {

constexpr Rgb hex(std::uint32_t v) {
  return {((v >> 16) & 0xff) / 255.0f, ((v >> 8) & 0xff) / 255.0f, (v & 0xff) / 255.0f};
}

/// splitmix64: a well-mixed, portable hash (std::hash is implementation-defined).
std::uint64_t mix_bits(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

float clamp01(double v) {
  return static_cast<float>(std::clamp(v, 0.0, 1.0));
}

}  // namespace

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  return {clamp01(a.r + (b.r - a.r) * t), clamp01(a.g + (b.g - a.g) * t),
          clamp01(a.b + (b.b - a.b) * t)};
}

bool parse_colour(const std::string& text, Rgb& colour) {
  if (text == "white") return colour = hex(0xffffff), true;
  if (text == "black") return colour = hex(0x000000), true;
  if (text == "grey" || text == "gray") return colour = hex(0x808080), true;
  if (text == "lightgrey" || text == "lightgray") return colour = hex(0xd8d8d8), true;
  std::string digits = text.starts_with('#') ? text.substr(1) : text;
  if (digits.size() != 6 || digits.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    return false;
  colour = hex(static_cast<std::uint32_t>(std::stoul(digits, nullptr, 16)));
  return true;
}

Rgb body_colour(std::int64_t id) {
  // Mid-light colours from Paul Tol's "muted" and "light" schemes: saturated enough to tell
  // apart, light enough that shading and ambient occlusion still read on them.
  static constexpr std::array<Rgb, 12> palette = {
      hex(0xcc6677), hex(0x77aadd), hex(0xddcc77), hex(0x44aa99), hex(0xee8866), hex(0x9988cc),
      hex(0x99ddff), hex(0xbbcc33), hex(0xaa4499), hex(0x88ccee), hex(0xeedd88), hex(0x66aa55)};
  const std::uint64_t h = mix_bits(static_cast<std::uint64_t>(id));
  const Rgb base = palette[h % palette.size()];
  const double jitter = ((h >> 32) % 1000) / 1000.0 - 0.5;  // +-0.5
  return jitter > 0 ? mix(base, hex(0xffffff), 0.25 * jitter)
                    : mix(base, hex(0x000000), -0.2 * jitter);
}

Rgb species_colour(int species) {
  static constexpr std::array<Rgb, 7> bright = {hex(0x4477aa), hex(0xee6677), hex(0x228833),
                                                hex(0xccbb44), hex(0x66ccee), hex(0xaa3377),
                                                hex(0xbbbbbb)};
  return bright[static_cast<std::size_t>(std::max(species, 0)) % bright.size()];
}

Rgb sequential_colour(double t) {
  static constexpr std::array<Rgb, 9> viridis = {hex(0x440154), hex(0x472c7a), hex(0x3b518b),
                                                 hex(0x2c718e), hex(0x21908d), hex(0x27ad81),
                                                 hex(0x5cc863), hex(0xaadc32), hex(0xfde725)};
  if (!std::isfinite(t)) t = 0;
  const double x = std::clamp(t, 0.0, 1.0) * (viridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), viridis.size() - 2);
  return mix(viridis[i], viridis[i + 1], x - i);
}

Rgb count_colour(double t) {
  if (!std::isfinite(t)) t = 0;
  return sequential_colour(0.2 + 0.8 * std::clamp(t, 0.0, 1.0));
}

Rgb ipf_colour(const Vec3& body_direction) {
  // Reduce by the cube group: sign flips and permutations take any direction to the standard
  // triangle 0 <= x <= y <= z.
  std::array<double, 3> d = {std::abs(body_direction.x()), std::abs(body_direction.y()),
                             std::abs(body_direction.z())};
  std::sort(d.begin(), d.end());
  const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (!(norm > 0)) return hex(0x808080);
  const double x = d[0] / norm, y = d[1] / norm, z = d[2] / norm;
  // The usual IPF key: red, green and blue weights that are 1 at their own corner and 0 on the
  // opposite side, scaled so the largest is 1 (so the sides run through yellow, cyan and
  // magenta and the middle is white), then lifted and softened towards a printable pastel.
  double w_face = z - y, w_edge = std::sqrt(2.0) * (y - x), w_corner = std::sqrt(3.0) * x;
  const double top = std::max({w_face, w_edge, w_corner});
  w_face /= top, w_edge /= top, w_corner /= top;
  auto soft = [](double w) { return static_cast<float>(0.16 + 0.74 * std::sqrt(w)); };
  return {soft(w_face), soft(w_edge), soft(w_corner)};
}

Rgb orientation_colour(const Quat& body_to_space, const Vec3& world_axis) {
  return ipf_colour(body_to_space.conjugate() * world_axis);
}

}  // namespace superdem::render
