#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <string_view>

#include "io/error.hpp"
#include "scene.hpp"

namespace superdem::render {
namespace {

/// Splits a data line on blanks and parses every field as a finite double; the whole field must
/// be a number (from_chars, not stod, so that `1.5x` is refused rather than read as 1.5).
std::vector<double> parse_numbers(const std::string& line, const std::string& where) {
  std::vector<double> values;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i == line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    const char* first = line.data() + i;
    const char* last = line.data() + j;
    if (*first == '+') ++first;  // from_chars refuses a leading '+', text files may have one
    double v = 0;
    const auto [end, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || end != last || !std::isfinite(v))
      throw Error(where, "`" + line.substr(i, j - i) + "` is not a finite number");
    values.push_back(v);
    i = j;
  }
  return values;
}

bool is_blank_or_comment(const std::string& line, bool& comment) {
  const auto first = line.find_first_not_of(" \t\r");
  comment = first != std::string::npos && line[first] == '#';
  return first == std::string::npos || comment;
}

std::ifstream open_input(const std::string& file, const char* what) {
  std::ifstream in(file);
  if (!in) throw Error(file, std::string("cannot open the ") + what);
  return in;
}

std::string at_line(const std::string& file, int line) {
  return file + ":" + std::to_string(line);
}

bool is_integer(double v) {
  return v == std::floor(v) && std::abs(v) < 9.0e15;
}

}  // namespace

ShapeGeometry read_clump_file(const std::string& file) {
  std::ifstream in = open_input(file, "clump file");
  ShapeGeometry shape;
  shape.source = file;
  // `s = 6` and `a = 1` as words of a header line, not the tails of `n_spheres = 229`.
  static const std::regex s_key(R"((^|[\s#,;(])s\s*=\s*([0-9.eE+-]+))");
  static const std::regex a_key(R"((^|[\s#,;(])a\s*=\s*([0-9.eE+-]+))");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    bool comment = false;
    if (is_blank_or_comment(line, comment)) {
      std::smatch m;
      if (comment && shape.spheres.empty()) {
        if (std::regex_search(line, m, s_key)) shape.superball_s = std::stod(m[2]);
        if (std::regex_search(line, m, a_key)) shape.half_width = std::stod(m[2]);
      }
      continue;
    }
    const std::string where = at_line(file, number);
    const std::vector<double> v = parse_numbers(line, where);
    if (v.size() != 4)
      throw Error(where, "expected 4 columns `x y z r`, got " + std::to_string(v.size()));
    if (!(v[3] > 0)) throw Error(where, "the sphere radius must be positive");
    shape.spheres.push_back({Vec3(v[0], v[1], v[2]), v[3]});
  }
  if (in.bad()) throw Error(file, "read error");
  if (shape.spheres.empty()) throw Error(file, "no spheres in the clump file");
  if (shape.superball_s && !(*shape.superball_s >= 2.0))
    throw Error(file, "the header's superball exponent s must be >= 2");
  if (!(shape.half_width > 0)) throw Error(file, "the header's half-width a must be positive");
  return shape;
}

Packing read_body_states_file(const std::string& file, const ShapeGeometry& shape) {
  std::ifstream in = open_input(file, "body states file");
  Packing packing;
  packing.shapes.push_back(shape);
  static const std::regex box_key(R"(box\s+xlo\s+xhi\s+ylo\s+yhi\s+zlo\s+zhi\s*=)");
  std::map<std::int64_t, int> line_of_id;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = at_line(file, number);
    bool comment = false;
    if (is_blank_or_comment(line, comment)) {
      std::smatch m;
      if (comment && std::regex_search(line, m, box_key)) {
        const std::vector<double> b = parse_numbers(m.suffix().str(), where);
        if (b.size() != 6)
          throw Error(where, "the box line needs 6 numbers xlo xhi ylo yhi zlo zhi");
        const Vec3 lo(b[0], b[2], b[4]);
        const Vec3 length(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
        if (!(length.minCoeff() > 0)) throw Error(where, "the box has a non-positive edge");
        packing.box_lo = lo;
        packing.box_length = length;
      }
      continue;
    }
    const std::vector<double> v = parse_numbers(line, where);
    if (v.size() != 14 && v.size() != 8)
      throw Error(where,
                  "expected 14 columns `id x y z qw qx qy qz vx vy vz wx wy wz` (or the "
                  "first 8), got " +
                      std::to_string(v.size()));
    if (!is_integer(v[0])) throw Error(where, "the body id must be an integer");
    BodyPose body;
    body.id = static_cast<std::int64_t>(v[0]);
    body.position = Vec3(v[1], v[2], v[3]);
    body.orientation = Quat(v[4], v[5], v[6], v[7]);
    const double norm = body.orientation.norm();
    if (std::abs(norm - 1.0) > 1e-6)
      throw Error(where,
                  "the quaternion is not of unit length (|q| = " + std::to_string(norm) + ")");
    body.orientation.normalize();
    if (const auto [it, fresh] = line_of_id.emplace(body.id, number); !fresh)
      throw Error(where, "body id " + std::to_string(body.id) + " repeats line " +
                             std::to_string(it->second));
    packing.bodies.push_back(body);
  }
  if (in.bad()) throw Error(file, "read error");
  if (packing.bodies.empty()) throw Error(file, "no bodies in the body states file");
  return packing;
}

namespace {

/// Reads `id value` lines and hands each to `apply` with the body it names.
template <class Apply>
void read_per_body(const std::string& file, const char* what, Packing& packing, Apply apply) {
  std::ifstream in = open_input(file, what);
  std::map<std::int64_t, BodyPose*> by_id;
  for (BodyPose& b : packing.bodies) by_id[b.id] = &b;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    bool comment = false;
    if (is_blank_or_comment(line, comment)) continue;
    const std::string where = at_line(file, number);
    const std::vector<double> v = parse_numbers(line, where);
    if (v.size() != 2)
      throw Error(where, "expected 2 columns `id value`, got " + std::to_string(v.size()));
    if (!is_integer(v[0])) throw Error(where, "the body id must be an integer");
    const auto it = by_id.find(static_cast<std::int64_t>(v[0]));
    if (it == by_id.end())
      throw Error(where, "no body with id " + std::to_string(std::int64_t(v[0])));
    apply(*it->second, v[1], where);
  }
  if (in.bad()) throw Error(file, "read error");
}

}  // namespace

void read_body_scalars(const std::string& file, Packing& packing, const std::string& name) {
  read_per_body(file, "body scalar file", packing,
                [](BodyPose& b, double v, const std::string&) { b.scalar = v; });
  packing.scalar_name = name;
}

void read_body_species(const std::string& file, Packing& packing) {
  read_per_body(file, "body species file", packing,
                [](BodyPose& b, double v, const std::string& where) {
                  if (!is_integer(v) || v < 0 || v > 1e6)
                    throw Error(where, "the species must be an integer >= 0");
                  b.species = static_cast<int>(v);
                });
}

}  // namespace superdem::render
