#pragma once
/// Legends and labels drawn into the final image (after downsampling, so they are crisp at any
/// supersampling). Guarantees: sizes scale with the image height; drawing is clipped to the
/// image; the text font is a built-in 5x7 pixel font of digits, `.`, `-`, `+`, `e`, `s`, `=`,
/// `[`, `]`, `*` and space (other characters are drawn as blanks), scaled by whole pixels.
#include <string>
#include <vector>

#include "colour.hpp"
#include "renderer.hpp"

namespace superdem::render {

/// Text with its top-left corner at (x, y), each font pixel `scale` x `scale` image pixels.
void draw_text(Image& image, int x, int y, const std::string& text, int scale, const Rgb& colour);
int text_width(const std::string& text, int scale);
/// The font scale used for legends and labels on an image this large.
int label_scale(const Image& image);

/// A vertical viridis bar at the right edge with the values at its ends and middle.
void draw_colour_bar(Image& image, double lo, double hi, const Rgb& text);

/// Swatches with their species numbers, top to bottom at the right edge.
void draw_species_legend(Image& image, const std::vector<int>& species, const Rgb& text);

/// Swatches of the integers lo..hi in their count_colour steps (as ColourBy::contacts colours them),
/// the highest on top, at the bottom right edge.
void draw_count_legend(Image& image, int lo, int hi, const Rgb& text);

/// The inverse-pole-figure triangle [001]-[101]-[111] in its colours, bottom right.
void draw_orientation_legend(Image& image, const Rgb& text);

/// Formats a value with few digits for a legend (`0.25`, `12`, `1.5e-05`).
std::string legend_number(double value);

}  // namespace superdem::render
