#pragma once
/// PNG output through libpng. Guarantees: the encoding is a pure function of the pixels (no
/// time, text or gamma chunks; fixed compression settings), and `write_png` never leaves a
/// partial file at `path`: it writes a temporary file beside it and renames it into place.
#include <cstdint>
#include <string>
#include <vector>

#include "renderer.hpp"

namespace superdem::render {

std::vector<std::uint8_t> encode_png(const Image& image);

/// Throws superdem::Error(path, ...) if the file cannot be written.
void write_png(const Image& image, const std::string& path);

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped); for tests and tools. Throws Error(path).
Image read_png(const std::string& path);

}  // namespace superdem::render
