#pragma once
/// Colours for bodies and legends, as sRGB triples in [0, 1]. Guarantees: every function is a
/// pure function of its arguments (no global state), so the same packing gets the same colours;
/// `orientation_colour` is invariant under the 48 symmetries of the cube acting on the body
/// frame, and continuous in the orientation.
#include <cstdint>
#include <string>

#include "math/vec.hpp"

namespace superdem::render {

struct Rgb {
  float r = 0, g = 0, b = 0;
};

/// `#rrggbb`, `rrggbb` or a few names (white, black, grey, ...); empty optional-like failure is
/// reported by returning false.
bool parse_colour(const std::string& text, Rgb& colour);

/// A varied, muted palette indexed by a hash of the body id, with a small lightness jitter, so
/// that neighbours rarely share a colour and the look does not depend on the input order.
Rgb body_colour(std::int64_t id);

/// Distinct colours for a few species (Paul Tol's "bright" scheme), cycling after 7.
Rgb species_colour(int species);

/// Viridis, t in [0, 1] (clamped).
Rgb sequential_colour(double t);

/// Viridis without its darkest fifth (t = 0 is viridis at 0.2): for integer counts drawn on
/// bodies, whose shading must stay readable at the bottom of the range.
Rgb count_colour(double t);

/// Inverse pole figure colouring (as in EBSD maps of cubic crystals): the body-frame direction
/// of `world_axis`, reduced by the cube symmetry to the standard triangle [001]-[101]-[111],
/// coloured red at [001] (a face towards the axis), green at [101] (an edge), blue at [111]
/// (a corner), white in the middle of the triangle.
Rgb orientation_colour(const Quat& body_to_space, const Vec3& world_axis);

/// The IPF colour of a body-frame direction (used for the legend triangle).
Rgb ipf_colour(const Vec3& body_direction);

Rgb mix(const Rgb& a, const Rgb& b, double t);

}  // namespace superdem::render
