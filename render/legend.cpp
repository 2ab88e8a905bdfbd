#include "legend.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace superdem::render {
namespace {

struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;  ///< 5 bits per row, the high bit on the left
};

// A hand-made 5x7 font: enough for numbers, IPF directions and `s = 2.5` labels.
constexpr std::array<Glyph, 20> font = {{
    {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}},
    {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}},
    {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}},
    {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}},
    {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}},
    {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
    {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}},
    {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}},
    {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}},
    {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}},
    {'e', {0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e}},
    {'s', {0x00, 0x00, 0x0f, 0x10, 0x0e, 0x01, 0x1e}},
    {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}},
    {'[', {0x0e, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0e}},
    {']', {0x0e, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0e}},
    {'*', {0x00, 0x04, 0x15, 0x0e, 0x15, 0x04, 0x00}},
    {' ', {0, 0, 0, 0, 0, 0, 0}},
}};

const Glyph* find_glyph(char c) {
  for (const Glyph& g : font)
    if (g.c == c) return &g;
  return nullptr;
}

std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255));
}

void put(Image& image, int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
  std::uint8_t* p = image.pixel(x, y);
  p[0] = to_byte(c.r), p[1] = to_byte(c.g), p[2] = to_byte(c.b);
}

void fill_rect(Image& image, int x0, int y0, int x1, int y1, const Rgb& c) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) put(image, x, y, c);
}

void frame_rect(Image& image, int x0, int y0, int x1, int y1, int t, const Rgb& c) {
  fill_rect(image, x0 - t, y0 - t, x1 + t, y0, c);
  fill_rect(image, x0 - t, y1, x1 + t, y1 + t, c);
  fill_rect(image, x0 - t, y0, x0, y1, c);
  fill_rect(image, x1, y0, x1 + t, y1, c);
}

}  // namespace

int label_scale(const Image& image) {
  // By the image's area, so a wide, low figure row still gets readable labels.
  return std::max(
      1, static_cast<int>(std::lround(std::sqrt(double(image.width) * image.height) / 380)));
}

int text_width(const std::string& text, int scale) {
  return text.empty() ? 0 : static_cast<int>(text.size()) * 6 * scale - scale;
}

void draw_text(Image& image, int x, int y, const std::string& text, int scale, const Rgb& colour) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = find_glyph(text[i]);
    if (!g) continue;
    const int gx = x + static_cast<int>(i) * 6 * scale;
    for (int row = 0; row < 7; ++row)
      for (int col = 0; col < 5; ++col)
        if (g->rows[row] & (0x10 >> col))
          fill_rect(image, gx + col * scale, y + row * scale, gx + (col + 1) * scale,
                    y + (row + 1) * scale, colour);
  }
}

std::string legend_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  std::string s = buffer;
  // %g writes `1e-05`; keep it, but drop a `+` exponent sign (`1e+06` -> `1e06`) for width.
  if (const auto p = s.find("e+"); p != std::string::npos) s.erase(p + 1, 1);
  return s;
}

void draw_colour_bar(Image& image, double lo, double hi, const Rgb& text) {
  const int scale = label_scale(image);
  const int bar_h = image.height * 3 / 10, bar_w = std::max(4, image.height / 40);
  const std::string labels[3] = {legend_number(hi), legend_number(0.5 * (lo + hi)),
                                 legend_number(lo)};
  int label_w = 0;
  for (const std::string& l : labels) label_w = std::max(label_w, text_width(l, scale));
  const int margin = image.height / 30;
  const int x0 = image.width - margin - label_w - 3 * scale - bar_w;
  const int y0 = image.height - margin - bar_h;
  for (int y = 0; y < bar_h; ++y) {
    const Rgb c = sequential_colour(1.0 - (y + 0.5) / bar_h);
    fill_rect(image, x0, y0 + y, x0 + bar_w, y0 + y + 1, c);
  }
  frame_rect(image, x0, y0, x0 + bar_w, y0 + bar_h, std::max(1, scale / 2), text);
  for (int i = 0; i < 3; ++i) {
    const int y = y0 + i * bar_h / 2 - 7 * scale / 2;
    draw_text(image, x0 + bar_w + 3 * scale, y, labels[i], scale, text);
  }
}

void draw_species_legend(Image& image, const std::vector<int>& species, const Rgb& text) {
  const int scale = label_scale(image);
  const int box = 9 * scale, margin = image.height / 30;
  int label_w = 0;
  for (const int s : species) label_w = std::max(label_w, text_width(std::to_string(s), scale));
  const int x0 = image.width - margin - label_w - 3 * scale - box;
  int y = image.height - margin - static_cast<int>(species.size()) * (box + 3 * scale);
  for (const int s : species) {
    fill_rect(image, x0, y, x0 + box, y + box, species_colour(s));
    frame_rect(image, x0, y, x0 + box, y + box, std::max(1, scale / 2), text);
    draw_text(image, x0 + box + 3 * scale, y + scale, std::to_string(s), scale, text);
    y += box + 3 * scale;
  }
}

void draw_count_legend(Image& image, int lo, int hi, const Rgb& text) {
  const int scale = label_scale(image);
  const int count = hi - lo + 1;
  // Swatches shrink to fit a long range into 60% of the height.
  const int box = std::max(3 * scale, std::min(9 * scale, image.height * 6 / 10 / count - 2 * scale));
  const int step = box + 2 * scale, margin = image.height / 30;
  const int label_w = text_width(std::to_string(std::max(std::abs(lo), std::abs(hi))) + (lo < 0 ? "-" : ""), scale);
  const int x0 = image.width - margin - label_w - 3 * scale - box;
  int y = image.height - margin - count * step;
  for (int k = hi; k >= lo; --k) {
    fill_rect(image, x0, y, x0 + box, y + box, count_colour(double(k - lo) / std::max(1, hi - lo)));
    frame_rect(image, x0, y, x0 + box, y + box, std::max(1, scale / 2), text);
    draw_text(image, x0 + box + 3 * scale, y + (box - 7 * scale) / 2, std::to_string(k), scale, text);
    y += step;
  }
}

void draw_orientation_legend(Image& image, const Rgb& text) {
  // The standard triangle in a gnomonic projection from the z axis: [001] at the origin, [101]
  // on the x axis at 1, [111] at (1, 1); each point is coloured by ipf_colour of its direction.
  const int scale = label_scale(image);
  const int size = image.height / 7, margin = image.height / 30;
  const int x0 = image.width - margin - size - text_width("[111]", scale) / 2;
  const int y0 = image.height - margin - 9 * scale;  // the triangle's bottom edge
  for (int py = 0; py <= size; ++py)
    for (int px = 0; px <= size; ++px) {
      const double u = double(px) / size, v = double(py) / size;  // gnomonic x/z, y/z
      if (v > u) continue;
      put(image, x0 + px, y0 - py, ipf_colour(Vec3(v, u, 1.0)));
    }
  auto label = [&](const std::string& s, int cx, int top) {
    draw_text(image, cx - text_width(s, scale) / 2, top, s, scale, text);
  };
  label("[001]", x0, y0 + 2 * scale);
  label("[101]", x0 + size, y0 + 2 * scale);
  label("[111]", x0 + size, y0 - size - 9 * scale);
}

}  // namespace superdem::render
