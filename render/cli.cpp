#include "cli.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <filesystem>
#include <memory>
#include <numbers>
#include <set>
#include <nlohmann/json.hpp>

#include "gl_context.hpp"
#include "io/error.hpp"
#include "legend.hpp"
#include "png_io.hpp"
#include "renderer.hpp"
#include "scene.hpp"
#include "scene_build.hpp"
#include "state_input.hpp"
#include "structure.hpp"
#include "dynamics/simulation.hpp"
#include "measure/body_contacts.hpp"
#include "measure/contact_topology.hpp"

namespace superdem::render {
namespace {

/// Options shared by both subcommands.
struct CommonOptions {
  std::string output;
  std::vector<int> size;  ///< width [height]; a missing or zero height follows the scene
  int supersample = 3;
  std::string camera;
  std::string projection = "orthographic";
  double fov = 30;
  std::vector<double> eye, target, up;
  double margin = 0.03;
  double zoom = 1;
  std::string background = "white";
  std::string surface_colour = "#e8eef5";
  double surface_alpha = 0.15;
  int surface_grid = 6;
  double ao_radius = 0;  ///< 0: chosen by the subcommand
  double ao_strength = 1;
  bool no_ao = false;
  double outline = 0.35;
  bool no_cull = false;
  bool quiet = false;
  bool profile = false;
  std::string scene;
};

struct ClumpOptions {
  std::vector<std::string> files;
  bool surface = false;
  std::vector<double> s;
  std::string colour = "#6a9bd1";
  double gap = 0.5;
  bool labels = false;
};

struct PackingOptions {
  std::string states, clump;
  std::vector<double> s;
  std::string colour_by = "orientation";
  std::string axis = "z";
  std::string scalar, scalar_name = "scalar", species;
  std::string draw = "spheres";
  bool clip = false;
  std::vector<std::string> slab;
  std::vector<double> range;
  bool no_legend = false;
  bool surface = false;
  std::string colour = "#8fb3d9";
};

struct StructureOptions {
  std::string input, clump, kind, report;
  std::vector<double> s;
  std::string neighbours = "none";
  std::string draw = "spheres";
  bool surface = false;
  double face_angle = 20.0;
  double faded_alpha = 0.18;
};

struct Options {
  CommonOptions common;
  ClumpOptions clump;
  PackingOptions packing;
  StructureOptions structure;
};

void add_common(CLI::App& app, CommonOptions& o, const char* default_camera) {
  o.camera = default_camera;
  // Not ->required(): the value may come from the scene file, checked after it is read.
  app.add_option("-o,--output", o.output, "PNG file to write (required)");
  app.add_option("--size", o.size,
                 "image width and height in pixels (height 0 or left out: fit the scene)")
      ->expected(1, 2);
  app.add_option("--supersample", o.supersample, "render at k x k the size and box-filter down")
      ->check(CLI::Range(1, 8));
  app.add_option("--camera", o.camera, "preset view direction")
      ->check(CLI::IsMember(camera_preset_names()));
  app.add_option("--projection", o.projection)
      ->check(CLI::IsMember({"orthographic", "perspective"}));
  app.add_option("--fov", o.fov, "vertical field of view of the perspective camera, degrees")
      ->check(CLI::Range(1.0, 150.0));
  app.add_option("--eye", o.eye, "camera position (overrides the preset direction)")->expected(3);
  app.add_option("--target", o.target, "point looked at (default: the scene's centre)")
      ->expected(3);
  app.add_option("--up", o.up, "up direction")->expected(3);
  app.add_option("--margin", o.margin, "free border, as a fraction of the image")
      ->check(CLI::Range(0.0, 0.45));
  app.add_option("--zoom", o.zoom, "magnification over the auto-fit")->check(CLI::PositiveNumber);
  app.add_option("--background", o.background, "#rrggbb or white, black, grey, lightgrey");
  app.add_option("--surface-colour", o.surface_colour, "colour of the translucent ideal surface");
  app.add_option("--surface-alpha", o.surface_alpha,
                 "its opacity facing the camera (more at the rim)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--surface-grid", o.surface_grid,
                 "grid lines per cube face on that surface, 0 for none")
      ->check(CLI::Range(0, 64));
  app.add_option("--ao-radius", o.ao_radius, "ambient occlusion sampling radius, in a")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ao-strength", o.ao_strength, "0 (none) to 1 (full)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--no-ao", o.no_ao, "turn ambient occlusion off");
  app.add_option("--outline", o.outline, "darkening of silhouettes, 0 to 1")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--no-cull", o.no_cull,
               "draw every sphere (no occlusion culling; same image, slower)");
  app.add_flag("-q,--quiet", o.quiet, "no summary line on stderr");
  app.add_flag("--profile", o.profile, "time each GPU pass (waits for each; slower)");
  app.add_option("--scene", o.scene, "JSON file of option values (keys: long option names)");
}

CLI::App* add_clump_command(CLI::App& app, ClumpOptions& o, CommonOptions& common) {
  CLI::App* sub =
      app.add_subcommand("clump", "clumps side by side, optionally under their ideal surface");
  sub->add_option("files,--files", o.files, "clump files (x y z r per line)");
  sub->add_flag("--surface", o.surface, "draw the ideal superball translucent over the spheres");
  sub->add_option("--s", o.s,
                  "superball exponent(s), one for all files or one per file (default: header)");
  sub->add_option("--colour", o.colour, "sphere colour");
  sub->add_option("--gap", o.gap, "space between clumps, in a")->check(CLI::NonNegativeNumber);
  sub->add_flag("--labels", o.labels, "write `s = ...` under each clump");
  add_common(*sub, common, "oblique");
  return sub;
}

CLI::App* add_packing_command(CLI::App& app, PackingOptions& o, CommonOptions& common) {
  CLI::App* sub = app.add_subcommand("packing", "every body of a packing");
  sub->add_option("states,--states", o.states,
                  "snapshot or checkpoint (.h5), or body states text file (id x y z qw qx qy qz ...)");
  sub->add_option("--clump", o.clump,
                  "clump file of every body's shape (text states; snapshots without shapes)");
  sub->add_option("--s", o.s, "superball exponent(s): one for all shapes or one per shape");
  sub->add_option("--colour-by", o.colour_by)
      ->check(CLI::IsMember({"body", "orientation", "species", "scalar", "contacts", "uniform"}));
  sub->add_option("--axis", o.axis, "world axis of the orientation colouring")
      ->check(CLI::IsMember({"x", "y", "z"}));
  sub->add_option("--scalar", o.scalar, "file of `id value` lines, for --colour-by scalar");
  sub->add_option("--scalar-name", o.scalar_name, "what the scalar is");
  sub->add_option("--species", o.species, "file of `id species` lines");
  sub->add_option("--range", o.range, "colour range of the scalar or contact count, lo hi")
      ->expected(2);
  sub->add_option("--draw", o.draw, "clump spheres or ideal superball meshes")
      ->check(CLI::IsMember({"spheres", "superballs"}));
  sub->add_flag("--clip", o.clip, "cut at the periodic box, periodic images filling it");
  sub->add_option("--slab", o.slab, "keep lo <= x[axis] <= hi only (and clip): AXIS LO HI")
      ->expected(3);
  sub->add_flag("--no-legend", o.no_legend, "no colour legend");
  sub->add_flag("--surface", o.surface, "draw each ideal superball translucent over its spheres");
  sub->add_option("--colour", o.colour, "body colour for --colour-by uniform");
  add_common(*sub, common, "iso");
  return sub;
}

CLI::App* add_structure_command(CLI::App& app, StructureOptions& o, CommonOptions& common) {
  CLI::App* sub = app.add_subcommand(
      "structure", "the most typical face-face, edge-face pair or face-face-face chain of a packing");
  sub->add_option("input,--input", o.input, "snapshot or checkpoint (.h5), or body states file");
  sub->add_option("--kind", o.kind, "face-face, edge-face or face-face-face")
      ->check(CLI::IsMember({"face-face", "edge-face", "face-face-face"}));
  sub->add_option("--clump", o.clump, "clump file of every body's shape (text states)");
  sub->add_option("--s", o.s, "superball exponent(s): one for all shapes or one per shape");
  sub->add_option("--neighbours", o.neighbours,
                  "the structure's other contacting bodies: none, or faded (translucent)")
      ->check(CLI::IsMember({"none", "faded"}));
  sub->add_option("--faded-alpha", o.faded_alpha, "opacity of faded neighbours")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--draw", o.draw, "clump spheres or ideal superball meshes")
      ->check(CLI::IsMember({"spheres", "superballs"}));
  sub->add_flag("--surface", o.surface, "draw each ideal superball translucent over its spheres");
  sub->add_option("--face-angle", o.face_angle,
                  "contact topology: a side within this angle of <100> is a face (degrees)")
      ->check(CLI::Range(1.0, 22.5));
  sub->add_option("--report", o.report,
                  "JSON file with the choice and the rule's numbers (default: OUTPUT with .json)");
  add_common(*sub, common, "oblique");
  return sub;
}

Rgb colour_option(const std::string& text, const char* option) {
  Rgb c;
  if (!parse_colour(text, c))
    throw Error(option, "`" + text + "` is not a colour (#rrggbb or a name)");
  return c;
}

/// Turns the JSON scene file into arguments for the options the command line left unset.
std::vector<std::string> scene_arguments(const std::string& file, CLI::App& sub) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot open the scene file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw Error(file, "the scene file must hold one JSON object");
  std::vector<std::string> args;
  for (const auto& [key, value] : j.items()) {
    const std::string where = file + ": /" + key;
    if (key == "scene") throw Error(where, "a scene file cannot name another");
    CLI::Option* opt = sub.get_option_no_throw("--" + key);
    if (!opt)
      throw Error(where,
                  "unknown key (keys are the long option names of `" + sub.get_name() + "`)");
    if (opt->count() > 0) continue;  // the command line wins
    auto scalar = [&](const nlohmann::json& v) -> std::string {
      if (v.is_string()) return v.get<std::string>();
      if (v.is_number()) return v.dump();
      throw Error(where, "expected a string or a number");
    };
    if (value.is_boolean()) {
      if (opt->get_items_expected_max() != 0)
        throw Error(where, "expected a value, not true/false");
      if (value.get<bool>()) args.push_back("--" + key);
    } else if (value.is_array()) {
      args.push_back("--" + key);
      for (const auto& v : value) args.push_back(scalar(v));
    } else {
      args.push_back("--" + key);
      args.push_back(scalar(value));
    }
  }
  return args;
}

int axis_index(const std::string& a, const char* option) {
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  throw Error(option, "`" + a + "` is not an axis (x, y or z)");
}

Vec3 vec_option(const std::vector<double>& v) {
  return Vec3(v[0], v[1], v[2]);
}

/// Everything after the scene is built: camera, render, legend, PNG.
struct Frame {
  PlacedScene scene;
  std::vector<ShapeGeometry> shapes;
  std::vector<BoundingSphere> bounds;
  /// What must lie between the near and far planes, when more than `bounds` (faded context).
  std::vector<BoundingSphere> depth_bounds;
  DrawOptions draw;
  double ao_radius = 0.5;
};

Camera make_camera(const CommonOptions& o, const std::vector<BoundingSphere>& bounds, int width,
                   int height) {
  CameraPreset preset = *camera_preset(o.camera);
  if (!o.up.empty()) preset.up = vec_option(o.up);
  Vec3 centre = Vec3::Zero();
  for (const BoundingSphere& b : bounds) centre += b.centre / double(bounds.size());
  const Vec3 target = o.target.empty() ? centre : vec_option(o.target);
  if (!o.eye.empty()) {
    preset.to_eye = vec_option(o.eye) - target;
    if (preset.to_eye.norm() < 1e-12) throw Error("--eye", "the eye sits on the target");
  }
  const Projection projection =
      o.projection == "perspective" ? Projection::perspective : Projection::orthographic;
  Camera cam = fit_camera(bounds, preset, projection, double(width) / height, o.margin, o.fov);
  if (!o.target.empty() || !o.eye.empty()) {
    const Vec3 shift = target - cam.target;
    cam.target = target;
    cam.eye = o.eye.empty() ? cam.eye + shift : vec_option(o.eye);
  }
  cam.ortho_height /= o.zoom;
  if (o.zoom != 1 && o.eye.empty() && projection == Projection::perspective)
    cam.eye = cam.target + (cam.eye - cam.target) / o.zoom;
  fit_depth_range(cam, bounds);
  return cam;
}

int render_frame(Frame& f, const CommonOptions& o,
                 const std::function<void(Image&, const Camera&)>& annotate) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  CameraPreset preset = *camera_preset(o.camera);
  if (!o.eye.empty())
    preset.to_eye = vec_option(o.eye) - (o.target.empty() ? Vec3::Zero() : vec_option(o.target));
  if (!o.up.empty()) preset.up = vec_option(o.up);
  const int width = o.size.empty() ? 1600 : o.size[0];
  int height = o.size.size() > 1 ? o.size[1] : 0;
  if (width < 1 || height < 0) throw Error("--size", "the image size must be positive");
  if (height == 0) {
    const double aspect = bounds_aspect(f.bounds, preset);
    height = std::max(1, static_cast<int>(std::lround(width / aspect)));
  }
  Camera camera = make_camera(o, f.bounds, width, height);
  if (!f.depth_bounds.empty()) {
    std::vector<BoundingSphere> all = f.bounds;
    all.insert(all.end(), f.depth_bounds.begin(), f.depth_bounds.end());
    fit_depth_range(camera, all);
  }
  f.draw.pixels_per_a = pixels_per_unit(camera, height);
  f.draw.surface_colour = colour_option(o.surface_colour, "--surface-colour");
  f.draw.surface_alpha = o.surface_alpha;
  const DrawList list = make_draw_list(f.scene, f.shapes, f.draw);
  RenderSettings settings;
  settings.width = width, settings.height = height, settings.supersample = o.supersample;
  settings.background = colour_option(o.background, "--background");
  settings.ao.enabled = !o.no_ao;
  settings.ao.radius = o.ao_radius > 0 ? o.ao_radius : f.ao_radius;
  settings.ao.strength = o.ao_strength;
  settings.outline = o.outline;
  settings.occlusion_culling = !o.no_cull;
  settings.profile = o.profile;
  settings.surface_grid = o.surface_grid;
  const double build_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  Renderer renderer;
  RenderStats stats;
  Image image = renderer.render(list, camera, settings, &stats);
  annotate(image, camera);
  const auto t1 = Clock::now();
  write_png(image, o.output);
  const double png_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!o.quiet)
    std::cerr << fmt::format(
        "superdem-render: wrote {} ({}x{}, {}x{} supersampled); {} bodies, spheres {} of {} drawn, "
        "meshes {} of {}; scene {:.2f} s, cull {:.2f} s, GPU {:.2f} s, PNG {:.2f} s, total {:.2f} "
        "s\n",
        o.output, width, height, o.supersample, o.supersample, f.scene.bodies.size(),
        stats.spheres_drawn, stats.spheres_given, stats.mesh_instances_drawn,
        stats.mesh_instances_given, build_seconds, stats.cull_seconds, stats.gpu_seconds,
        png_seconds, total);
  for (const auto& [name, seconds] : stats.pass_seconds)
    std::cerr << fmt::format("  {:<26} {:.3f} s\n", name, seconds);
  return 0;
}

int run_clump(const ClumpOptions& o, const CommonOptions& common) {
  if (o.files.empty()) throw Error("clump", "give at least one clump file");
  if (!o.s.empty() && o.s.size() != 1 && o.s.size() != o.files.size())
    throw Error("--s", "give one exponent for all files or one per file");
  Frame f;
  for (std::size_t i = 0; i < o.files.size(); ++i) {
    ShapeGeometry shape = read_clump_file(o.files[i]);
    if (!o.s.empty()) shape.superball_s = o.s.size() == 1 ? o.s[0] : o.s[i];
    if (shape.superball_s && *shape.superball_s < 2) throw Error("--s", "s must be >= 2");
    f.shapes.push_back(std::move(shape));
  }
  // A row along the camera's right axis, each clump in its body frame, `gap` apart.
  const CameraPreset preset = *camera_preset(common.camera);
  const ViewAxes axes =
      view_axes(common.eye.empty() ? preset.to_eye : vec_option(common.eye), preset.up);
  const Rgb colour = colour_option(o.colour, "--colour");
  std::vector<double> half_extent;
  for (const ShapeGeometry& s : f.shapes) {
    double e = 0;
    for (const Sphere& sp : s.spheres)
      e = std::max(e, std::abs(sp.centre.dot(axes.right)) + sp.radius);
    if (o.surface && s.superball_s) {  // the support function a ||n||_q, q = s / (s - 1)
      const double q = *s.superball_s / (*s.superball_s - 1);
      const Vec3 n = axes.right.cwiseAbs();
      e = std::max(
          e, s.half_width *
                 std::pow(std::pow(n.x(), q) + std::pow(n.y(), q) + std::pow(n.z(), q), 1 / q));
    }
    half_extent.push_back(e);
  }
  double x = 0;
  for (std::size_t i = 0; i < f.shapes.size(); ++i) {
    if (i > 0) x += half_extent[i - 1] + o.gap + half_extent[i];
    PlacedBody b;
    b.shape = static_cast<int>(i);
    b.position = x * axes.right;
    b.colour = colour;
    f.scene.bodies.push_back(b);
    double r = clump_bounding_radius(f.shapes[i]);
    if (o.surface && f.shapes[i].superball_s)
      r = std::max(r, f.shapes[i].half_width * std::sqrt(3.0) *
                          std::pow(3.0, -1.0 / *f.shapes[i].superball_s));
    f.bounds.push_back({b.position, r});
  }
  f.draw.ideal_surface = o.surface;
  f.ao_radius = 0.35;
  for (const ShapeGeometry& s : f.shapes)
    if (o.surface && !s.superball_s)
      throw Error(s.source, "no `# s = ...` header line: give the exponent with --s");
  double largest = 0;
  for (std::size_t i = 0; i < f.shapes.size(); ++i) largest = std::max(largest, f.bounds[i].radius);
  if (o.labels)  // room for a label under each clump
    for (std::size_t i = 0; i < f.shapes.size(); ++i)
      f.bounds.push_back({f.bounds[i].centre - axes.up * (largest + 0.4), 0.0});
  return render_frame(f, common, [&](Image& image, const Camera& camera) {
    if (!o.labels) return;
    const int scale = label_scale(image);
    for (std::size_t i = 0; i < f.shapes.size(); ++i) {
      if (!f.shapes[i].superball_s) continue;
      const std::string text = "s = " + legend_number(*f.shapes[i].superball_s);
      const Vec3 below = f.scene.bodies[i].position - axes.up * (largest + 0.2);  // one baseline
      const Eigen::Vector2d p = project_to_pixel(camera, image.width, image.height, below);
      draw_text(image, int(p.x()) - text_width(text, scale) / 2, int(p.y()) - 7 * scale / 2, text,
                scale, Rgb{0.15f, 0.15f, 0.15f});
    }
  });
}

int run_packing(const PackingOptions& o, const CommonOptions& common) {
  if (o.states.empty()) throw Error("packing", "give the snapshot, checkpoint or body states file");
  const StateInput input = read_state_input(o.states, {o.clump, o.s});
  Packing packing = packing_of(input);
  if (o.colour_by == "contacts") {
    if (!o.scalar.empty()) throw Error("--scalar", "--colour-by contacts counts the contacts itself");
    const std::vector<int> counts = contact_counts(input);
    for (std::size_t k = 0; k < packing.bodies.size(); ++k) packing.bodies[k].scalar = counts[k];
    packing.scalar_name = "contacts";
  }
  if (!o.scalar.empty()) read_body_scalars(o.scalar, packing, o.scalar_name);
  if (!o.species.empty()) read_body_species(o.species, packing);
  PackingStyle style;
  const std::map<std::string, ColourBy> by = {{"body", ColourBy::body},
                                              {"orientation", ColourBy::orientation},
                                              {"species", ColourBy::species},
                                              {"scalar", ColourBy::scalar},
                                              {"contacts", ColourBy::contacts},
                                              {"uniform", ColourBy::uniform}};
  style.colour_by = by.at(o.colour_by);
  style.orientation_axis = Vec3::Unit(axis_index(o.axis, "--axis"));
  style.uniform_colour = colour_option(o.colour, "--colour");
  style.clip_to_box = o.clip;
  if (!o.slab.empty()) {
    double lo = 0, hi = 0;
    try {
      lo = std::stod(o.slab[1]), hi = std::stod(o.slab[2]);
    } catch (const std::exception&) {
      throw Error("--slab", "expected AXIS LO HI, e.g. `--slab z 4 6`");
    }
    style.slab = std::tuple<int, double, double>{axis_index(o.slab[0], "--slab"), lo, hi};
  }
  if (!o.range.empty()) style.scalar_range = std::pair{o.range[0], o.range[1]};
  Frame f;
  f.shapes = packing.shapes;
  f.scene = place_packing(packing, style);
  f.bounds = scene_bounds(f.scene, f.shapes);
  f.draw.draw_as = o.draw == "superballs" ? DrawAs::superballs : DrawAs::spheres;
  f.draw.ideal_surface = o.surface;
  f.ao_radius = 0.6;
  const Rgb text{0.15f, 0.15f, 0.15f};
  return render_frame(f, common, [&](Image& image, const Camera&) {
    if (o.no_legend) return;
    if (style.colour_by == ColourBy::orientation) draw_orientation_legend(image, text);
    if (style.colour_by == ColourBy::species) draw_species_legend(image, f.scene.species, text);
    if (style.colour_by == ColourBy::scalar)
      draw_colour_bar(image, f.scene.scalar_range->first, f.scene.scalar_range->second, text);
    if (style.colour_by == ColourBy::contacts)
      draw_count_legend(image, static_cast<int>(f.scene.scalar_range->first),
                        static_cast<int>(f.scene.scalar_range->second), text);
  });
}

/// The camera of a local structure (structure.hpp): the image's horizontal axis h along the
/// structure (a pair's contact normal, a chain's outer branch), the view perpendicular to h so
/// that every contact plane is seen edge-on, turned by 25 degrees about h to show the bodies'
/// faces in relief. The base view direction a (perpendicular to h) is, for an edge-face pair,
/// along the edge (the edge's profile shows, not its length); for a face-face pair along a
/// face axis of the first body; for a bent chain the normal of the plane of the three centres
/// (both contacts edge-on); for a straight chain a face axis of the middle body.
std::pair<Vec3, Vec3> structure_view(const StructureChoice& c, const SystemState& state,
                                     double face_angle) {
  auto axis_most_perpendicular = [&](int body, const Vec3& h) {
    const Mat3 r = state.bodies.orientation[body].toRotationMatrix();
    int best = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(r.col(k).dot(h)) < std::abs(r.col(best).dot(h))) best = k;
    return Vec3((r.col(best) - r.col(best).dot(h) * h).normalized());
  };
  Vec3 h, a;
  if (c.bodies.size() == 2) {
    h = c.normals[0].normalized();
    int body = c.bodies[0];
    if (c.kind == StructureKind::edge_face) {
      // The edge body: its side of the contact is the one classified `edge`.
      const TopologyThresholds t{face_angle};
      const Vec3 u_i = state.bodies.orientation[c.bodies[0]].conjugate() * (-h);
      if (classify_side(u_i, t) == SurfaceElement::face) body = c.bodies[1];
    }
    a = axis_most_perpendicular(body, h);
  } else {
    h = (c.positions[2] - c.positions[0]).normalized();
    const Vec3 p = (c.positions[0] - c.positions[1]).cross(c.positions[2] - c.positions[1]);
    const double scale = (c.positions[0] - c.positions[1]).norm() * (c.positions[2] - c.positions[1]).norm();
    a = p.norm() > 0.2 * scale ? Vec3(p.normalized()) : axis_most_perpendicular(c.bodies[1], h);
  }
  if (a.z() < 0) a = -a;  // a fixed side, from above where the choice is free
  const double turn = 25.0 * std::numbers::pi / 180.0;
  const Vec3 to_eye = std::cos(turn) * a + std::sin(turn) * h.cross(a);
  Vec3 up = to_eye.cross(h).normalized();
  if (up.z() < 0) up = -up;
  return {to_eye, up};
}

int run_structure(const StructureOptions& o, CommonOptions common) {
  if (o.input.empty()) throw Error("structure", "give the snapshot, checkpoint or body states file");
  if (o.kind.empty()) throw Error("--kind", "give face-face, edge-face or face-face-face");
  const StructureKind kind = structure_kind(o.kind);
  const StateInput input = read_state_input(o.input, {o.clump, o.s});
  SystemState state = input.state;
  state.contact_history.clear();
  state.forces_current = false;
  const Simulation sim(std::move(state), SimulationSettings{});
  const BodyContacts contacts = group_body_contacts(sim.contacts());
  const ContactTopology topology = contact_topology(sim.state(), contacts, {o.face_angle});
  const StructureChoice choice = find_structure(sim.state(), contacts, topology, kind);

  Frame f;
  f.shapes = input.shapes;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : choice.positions) centre += p / double(choice.positions.size());
  const Bodies& bodies = sim.state().bodies;
  for (std::size_t k = 0; k < choice.bodies.size(); ++k) {
    PlacedBody b;
    b.shape = bodies.shape[choice.bodies[k]];
    b.position = choice.positions[k] - centre;
    b.orientation = bodies.orientation[choice.bodies[k]];
    b.colour = species_colour(static_cast<int>(k));
    f.scene.bodies.push_back(b);
  }
  // Framed by the clump spheres themselves, not the bodies' bounding spheres: a cube's bounding
  // sphere leaves a wide empty border around a pair.
  for (const PlacedBody& b : f.scene.bodies) {
    const Mat3 r = b.orientation.toRotationMatrix();
    for (const Sphere& sp : f.shapes[b.shape].spheres) f.bounds.push_back({b.position + r * sp.centre, sp.radius});
  }
  if (common.eye.empty()) {
    const auto [to_eye, up] = structure_view(choice, sim.state(), o.face_angle);
    const Vec3 eye = (common.target.empty() ? Vec3::Zero() : vec_option(common.target)) + 20.0 * to_eye;
    common.eye = {eye.x(), eye.y(), eye.z()};
    if (common.up.empty()) common.up = {up.x(), up.y(), up.z()};
  }
  const Vec3 view_back =
      (vec_option(common.eye) - (common.target.empty() ? Vec3::Zero() : vec_option(common.target))).normalized();
  if (o.neighbours == "faded") {
    // Every other body touching the structure, placed by the minimum image next to it; those
    // whose centre lies in front of the structure's centre (towards the eye) are left out, so
    // that no veil lies over the structure itself.
    std::set<int> in_structure(choice.bodies.begin(), choice.bodies.end()), shown;
    for (const BodyContact& c : contacts.pairs)
      for (const auto& [mine, other] : {std::pair{c.body_i, c.body_j}, std::pair{c.body_j, c.body_i}}) {
        if (!in_structure.count(mine) || in_structure.count(other) || !shown.insert(other).second) continue;
        const std::size_t at = static_cast<std::size_t>(
            std::find(choice.bodies.begin(), choice.bodies.end(), mine) - choice.bodies.begin());
        Vec3 d = bodies.position[other] - bodies.position[mine];
        for (int a = 0; a < 3; ++a)
          if (sim.state().box.periodic[a])
            d[a] -= sim.state().box.length[a] * std::round(d[a] / sim.state().box.length[a]);
        PlacedBody b;
        b.shape = bodies.shape[other];
        b.position = choice.positions[at] + d - centre;
        b.orientation = bodies.orientation[other];
        b.colour = Rgb{0.78f, 0.80f, 0.83f};
        b.faded = true;
        if (b.position.dot(view_back) > 0) continue;
        f.scene.bodies.push_back(b);
        f.depth_bounds.push_back({b.position, clump_bounding_radius(f.shapes[b.shape])});
      }
  }
  f.draw.draw_as = o.draw == "superballs" ? DrawAs::superballs : DrawAs::spheres;
  f.draw.ideal_surface = o.surface;
  f.draw.faded_alpha = o.faded_alpha;
  if (o.neighbours == "faded" && !o.surface) common.surface_grid = 0;  // plain ghosts
  f.ao_radius = 0.35;

  nlohmann::json report = choice;
  std::vector<std::int64_t> ids;
  for (int b : choice.bodies) ids.push_back(bodies.id[b]);
  report["body_ids"] = ids;
  report["input"] = o.input;
  report["shapes_from"] = input.shapes_source;
  report["topology"] = topology;
  report["body_contacts"] = contacts.pairs.size();
  const std::string report_file =
      o.report.empty() ? std::filesystem::path(common.output).replace_extension(".json").string() : o.report;
  {
    const std::string partial = report_file + ".partial";
    std::ofstream out(partial);
    out << report.dump(2) << "\n";
    if (!out) throw Error(report_file, "cannot write the report");
    out.close();
    std::filesystem::rename(partial, report_file);
  }
  if (!common.quiet)
    std::cerr << fmt::format(
        "superdem-render: {} of bodies {}: d = {:.4f} a (class peak {:.3f} a, g(r) peak {:.3f} a), "
        "disorientation {:.2f} deg (class median {:.2f}), {} candidates, score {:.3f}\n",
        to_string(kind), fmt::join(ids, ", "), choice.separation, choice.peak_r, choice.g_peak_r,
        choice.disorientation_deg, choice.median_disorientation_deg, choice.candidates, choice.score);
  return render_frame(f, common, [](Image&, const Camera&) {});
}

/// Builds the command line; `options` receives the values.
std::unique_ptr<CLI::App> make_app(Options& options, CLI::App*& clump, CLI::App*& packing,
                                   CLI::App*& structure) {
  auto app = std::make_unique<CLI::App>(
      "superdem-render: headless images of clumps, packings and local structures (OSMesa)");
  app->require_subcommand(1);
  clump = add_clump_command(*app, options.clump, options.common);
  packing = add_packing_command(*app, options.packing, options.common);
  structure = add_structure_command(*app, options.structure, options.common);
  return app;
}

}  // namespace

int run_render_command(int argc, const char* const* argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  Options options;
  CLI::App *clump = nullptr, *packing = nullptr, *structure = nullptr;
  auto app = make_app(options, clump, packing, structure);
  try {
    app->parse(args);
    CLI::App* sub = clump->parsed() ? clump : packing->parsed() ? packing : structure;
    if (!options.common.scene.empty()) {
      // Parse again with the scene file's values for what the command line left unset.
      std::vector<std::string> full(argv + 1, argv + argc);
      const std::vector<std::string> extra = scene_arguments(options.common.scene, *sub);
      full.insert(full.end(), extra.begin(), extra.end());
      std::reverse(full.begin(), full.end());
      options = Options{};
      app = make_app(options, clump, packing, structure);
      app->parse(full);
    }
  } catch (const CLI::CallForHelp& e) {
    return app->exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app->exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "superdem-render: " << e.what() << "\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "superdem-render: " << e.what() << "\n";
    return 2;
  }
  try {
    if (options.common.output.empty()) throw Error("--output", "give the PNG file to write");
    if (clump->parsed()) return run_clump(options.clump, options.common);
    if (packing->parsed()) return run_packing(options.packing, options.common);
    return run_structure(options.structure, options.common);
  } catch (const Error& e) {
    std::cerr << "superdem-render: " << e.what() << "\n";
    return 2;
  } catch (const GlError& e) {
    std::cerr << "superdem-render: OpenGL: " << e.what() << "\n";
    return 3;
  }
}

}  // namespace superdem::render
