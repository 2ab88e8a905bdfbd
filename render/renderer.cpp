#include "renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <string>

#include "gl_context.hpp"
#include "occlusion.hpp"
#include "shaders.hpp"

namespace superdem::render {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) {
  return m.cast<float>();
}

GLint uniform(const Program& p, const char* name) {
  return glGetUniformLocation(p.get(), name);
}
void set(const Program& p, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = to_float(m);  // column-major, as GL wants
  glUniformMatrix4fv(uniform(p, name), 1, GL_FALSE, f.data());
}
void set(const Program& p, const char* name, float v) {
  glUniform1f(uniform(p, name), v);
}
void set(const Program& p, const char* name, int v) {
  glUniform1i(uniform(p, name), v);
}
void set(const Program& p, const char* name, const Vec3& v) {
  glUniform3f(uniform(p, name), float(v.x()), float(v.y()), float(v.z()));
}
void set(const Program& p, const char* name, float x, float y) {
  glUniform2f(uniform(p, name), x, y);
}

void bind_texture(const Program& p, const char* name, int unit, const Texture& t) {
  glActiveTexture(GL_TEXTURE0 + unit);
  glBindTexture(GL_TEXTURE_2D, t.get());
  set(p, name, unit);
}

void set_lighting(const Program& p, const Lighting& l) {
  set(p, "key_direction", l.key_direction.normalized());
  set(p, "fill_direction", l.fill_direction.normalized());
  set(p, "key_intensity", float(l.key));
  set(p, "fill_intensity", float(l.fill));
  set(p, "ambient_intensity", float(l.ambient));
  set(p, "specular", float(l.specular));
  set(p, "shininess", float(l.shininess));
}

/// The clip box as view-space planes n.p + w >= 0 (inside).
std::vector<Eigen::Vector4f> clip_planes(const std::optional<ClipBox>& clip,
                                         const Eigen::Matrix4d& view) {
  std::vector<Eigen::Vector4f> planes;
  if (!clip) return planes;
  const Eigen::Matrix3d r = view.block<3, 3>(0, 0);
  const Vec3 t = view.block<3, 1>(0, 3);
  for (int axis = 0; axis < 3; ++axis)
    for (const double sign : {1.0, -1.0}) {
      const Vec3 n = sign * Vec3::Unit(axis);
      const double w = sign > 0 ? -clip->lo[axis] : clip->hi[axis];
      const Vec3 nv = r * n;
      planes.emplace_back(float(nv.x()), float(nv.y()), float(nv.z()), float(w - nv.dot(t)));
    }
  return planes;
}

void set_clip(const Program& p, const std::vector<Eigen::Vector4f>& planes) {
  set(p, "clip_count", static_cast<int>(planes.size()));
  if (!planes.empty())
    glUniform4fv(uniform(p, "clip_planes"), static_cast<GLsizei>(planes.size()), planes[0].data());
}

/// 16 directions in the upper hemisphere (z >= 0.1) with lengths growing towards 1, so that
/// nearby geometry weighs more; fixed, so the output is deterministic.
std::vector<float> ao_kernel() {
  std::vector<float> k;
  const double golden_angle = 3.14159265358979 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < 16; ++i) {
    const double z = 0.1 + 0.9 * (i + 0.5) / 16.0;
    const double rho = std::sqrt(1 - z * z);
    const double scale = 0.2 + 0.8 * std::pow((i * 7 % 16 + 0.5) / 16.0, 2.0);
    k.push_back(float(scale * rho * std::cos(golden_angle * i)));
    k.push_back(float(scale * rho * std::sin(golden_angle * i)));
    k.push_back(float(scale * z));
  }
  return k;
}

/// GPU copies of one mesh batch, its instances in draw order.
struct MeshBuffers {
  VertexArray vao;
  Buffer vertices, normals, indices, instances, uvs;
  GLsizei index_count = 0, instance_count = 0;
};

MeshBuffers upload_mesh(const MeshBatch& batch, const std::vector<std::uint32_t>& order) {
  MeshBuffers b;
  GLuint ids[5], vao = 0;
  glGenVertexArrays(1, &vao);
  glGenBuffers(5, ids);
  b.vao = VertexArray(vao);
  b.vertices = Buffer(ids[0]), b.normals = Buffer(ids[1]), b.indices = Buffer(ids[2]);
  b.instances = Buffer(ids[3]), b.uvs = Buffer(ids[4]);
  glBindVertexArray(vao);
  const Mesh& m = *batch.mesh;
  glBindBuffer(GL_ARRAY_BUFFER, ids[0]);
  glBufferData(GL_ARRAY_BUFFER, m.positions.size() * sizeof(float), m.positions.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, ids[1]);
  glBufferData(GL_ARRAY_BUFFER, m.normals.size() * sizeof(float), m.normals.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(1);
  glBindBuffer(GL_ARRAY_BUFFER, ids[4]);
  glBufferData(GL_ARRAY_BUFFER, m.patch_uv.size() * sizeof(float), m.patch_uv.data(),
               GL_STATIC_DRAW);
  glVertexAttribPointer(5, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glEnableVertexAttribArray(5);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids[2]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, m.triangles.size() * sizeof(std::uint32_t),
               m.triangles.data(), GL_STATIC_DRAW);
  std::vector<MeshInstance> ordered;
  ordered.reserve(order.size());
  for (const std::uint32_t i : order) ordered.push_back(batch.instances[i]);
  glBindBuffer(GL_ARRAY_BUFFER, ids[3]);
  glBufferData(GL_ARRAY_BUFFER, ordered.size() * sizeof(MeshInstance), ordered.data(),
               GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(MeshInstance));
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(MeshInstance, position_scale)));
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(MeshInstance, rotation)));
  glVertexAttribPointer(4, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                        reinterpret_cast<void*>(offsetof(MeshInstance, colour)));
  for (GLuint a = 2; a <= 4; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribDivisor(a, 1);
  }
  b.index_count = static_cast<GLsizei>(m.triangles.size());
  b.instance_count = static_cast<GLsizei>(ordered.size());
  glBindVertexArray(0);
  check_gl("uploading a mesh");
  return b;
}

}  // namespace

struct Renderer::Impl {
  GlContext context;
  Program sphere, sphere_unclipped, mesh, translucent, ao, ao_blur, composite, downsample;
  VertexArray empty;  // full-screen passes take no attributes, but core GL wants a VAO bound

  Impl() {
    using namespace shaders;
    const std::string composite_source =
        std::string(composite_fragment_head) + lighting + composite_fragment_body;
    const std::string translucent_source =
        std::string(translucent_fragment_head) + lighting + translucent_fragment_body;
    sphere = make_program("sphere", sphere_vertex, sphere_fragment);
    // Without clip planes the loop over them is dead code; a constant count lets the compiler
    // drop it (about 20% of the impostor pass on llvmpipe).
    std::string unclipped = sphere_fragment;
    unclipped.replace(unclipped.find("uniform int clip_count;"), 23, "const int clip_count = 0;");
    sphere_unclipped = make_program("sphere_unclipped", sphere_vertex, unclipped.c_str());
    mesh = make_program("mesh", mesh_vertex, mesh_fragment);
    translucent = make_program("translucent", mesh_vertex, translucent_source.c_str());
    ao = make_program("ao", fullscreen_vertex, ao_fragment);
    ao_blur = make_program("ao_blur", fullscreen_vertex, ao_blur_fragment);
    composite = make_program("composite", fullscreen_vertex, composite_source.c_str());
    downsample = make_program("downsample", fullscreen_vertex, downsample_fragment);
    GLuint vao = 0;
    glGenVertexArrays(1, &vao);
    empty = VertexArray(vao);
    check_gl("setting up the renderer");
  }

  ~Impl() { context.make_current(); }  // the GL names below are deleted in this context

  void fullscreen() {
    glBindVertexArray(empty.get());
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
std::string Renderer::gl_renderer() const {
  return impl_->context.renderer();
}

Image Renderer::render(const DrawList& scene, const Camera& camera, const RenderSettings& settings,
                       RenderStats* stats) {
  Impl& gl = *impl_;
  gl.context.make_current();
  const int k = settings.supersample, w = settings.width, h = settings.height;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (k < 1 || w < 1 || h < 1 || static_cast<long>(w) * k > max_size ||
      static_cast<long>(h) * k > max_size)
    throw GlError("image size x supersampling (" + std::to_string(w * k) + " x " +
                  std::to_string(h * k) + ") exceeds the GL limit of " + std::to_string(max_size));
  const int sw = w * k, sh = h * k;
  const bool perspective = camera.projection == Projection::perspective;
  const Eigen::Matrix4d view = view_matrix(camera);
  const Eigen::Matrix4d projection = projection_matrix(camera, double(w) / h);
  const Eigen::Matrix4d inverse_projection = projection.inverse();
  const std::vector<Eigen::Vector4f> planes = clip_planes(scene.clip, view);
  const double camera_pixel_size =
      1.0 / (k * pixels_per_unit(camera, h));  // a per supersampled pixel

  // Culling, on the CPU: the draw order (front to back) comes from here.
  auto t0 = Clock::now();
  const CullView cull_view{view, projection, perspective, sw, sh, camera.near_distance};
  const std::vector<std::uint32_t> sphere_order =
      cull_spheres(scene.spheres, cull_view, scene.clip, settings.occlusion_culling);
  std::vector<MeshBuffers> meshes;
  std::vector<bool> mesh_translucent;
  std::size_t mesh_drawn = 0, mesh_given = 0;
  for (const MeshBatch& batch : scene.meshes) {
    std::vector<std::uint32_t> order = cull_mesh_instances(
        batch, cull_view, scene.clip, settings.occlusion_culling && !batch.translucent);
    if (batch.translucent) std::reverse(order.begin(), order.end());  // blend back to front
    mesh_given += batch.instances.size();
    mesh_drawn += order.size();
    meshes.push_back(upload_mesh(batch, order));
    mesh_translucent.push_back(batch.translucent);
  }
  const double cull_seconds = seconds_since(t0);
  t0 = Clock::now();

  // Sphere instances in draw order.
  std::vector<SphereInstance> spheres;
  spheres.reserve(sphere_order.size());
  for (const std::uint32_t i : sphere_order) spheres.push_back(scene.spheres[i]);
  GLuint ids[1], vao = 0;
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, ids);
  VertexArray sphere_vao(vao);
  Buffer sphere_buffer(ids[0]);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, ids[0]);
  glBufferData(GL_ARRAY_BUFFER, spheres.size() * sizeof(SphereInstance), spheres.data(),
               GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(SphereInstance));
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(SphereInstance, centre)));
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride,
                        reinterpret_cast<void*>(offsetof(SphereInstance, colour)));
  for (GLuint a = 0; a <= 1; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribDivisor(a, 1);
  }
  glBindVertexArray(0);

  std::vector<std::pair<std::string, double>> passes;
  auto pass_done = [&, t = Clock::now()](const char* name) mutable {
    if (!settings.profile) return;
    glFinish();
    passes.emplace_back(name, seconds_since(t));
    t = Clock::now();
  };
  pass_done("upload");

  // Render targets: the G-buffer and the shaded image at k x size, occlusion and output at 1 x.
  Texture albedo = make_texture(GL_RGBA8, sw, sh, false);
  Texture normal = make_texture(GL_RGB10_A2, sw, sh, false);
  Texture depth = make_texture(GL_DEPTH_COMPONENT32F, sw, sh, false);
  Texture shaded = make_texture(GL_RGBA8, sw, sh, false);
  Texture ao_raw = make_texture(GL_R8, w, h, false);
  Texture ao = make_texture(GL_R8, w, h, true);
  Texture output = make_texture(GL_RGBA8, w, h, false);
  Framebuffer gbuffer = make_framebuffer({albedo.get(), normal.get()}, depth.get());
  Framebuffer ao_raw_fb = make_framebuffer({ao_raw.get()}, 0);
  Framebuffer ao_fb = make_framebuffer({ao.get()}, 0);
  Framebuffer shaded_fb = make_framebuffer({shaded.get()}, 0);
  Framebuffer overlay_fb = make_framebuffer({shaded.get()}, depth.get());
  Framebuffer output_fb = make_framebuffer({output.get()}, 0);

  // 1. Geometry.
  glBindFramebuffer(GL_FRAMEBUFFER, gbuffer.get());
  glViewport(0, 0, sw, sh);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  if (!spheres.empty()) {
    const Program& program = planes.empty() ? gl.sphere_unclipped : gl.sphere;
    glUseProgram(program.get());
    set(program, "view", view);
    set(program, "projection", projection);
    set(program, "inverse_projection", inverse_projection);
    set(program, "perspective", perspective ? 1 : 0);
    if (!planes.empty()) set_clip(program, planes);
    glBindVertexArray(vao);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(spheres.size()));
  }
  for (int i = 0; i < 6; ++i) {
    if (i < static_cast<int>(planes.size()))
      glEnable(GL_CLIP_DISTANCE0 + i);
    else
      glDisable(GL_CLIP_DISTANCE0 + i);
  }
  // A clipped mesh is open: its inside must show, so faces are culled only when nothing is cut.
  if (planes.empty())
    glEnable(GL_CULL_FACE);
  else
    glDisable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glUseProgram(gl.mesh.get());
  set(gl.mesh, "view", view);
  set(gl.mesh, "projection", projection);
  set(gl.mesh, "lift", 0.0f);
  set(gl.mesh, "perspective", perspective ? 1 : 0);
  set_clip(gl.mesh, planes);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    if (mesh_translucent[i] || meshes[i].instance_count == 0) continue;
    glBindVertexArray(meshes[i].vao.get());
    glDrawElementsInstanced(GL_TRIANGLES, meshes[i].index_count, GL_UNSIGNED_INT, nullptr,
                            meshes[i].instance_count);
  }
  glDisable(GL_CULL_FACE);
  glDisable(GL_DEPTH_TEST);
  check_gl("drawing the geometry");
  pass_done("geometry");

  // 2. Ambient occlusion at the output resolution, then an edge-aware blur.
  glViewport(0, 0, w, h);
  if (settings.ao.enabled && settings.ao.strength > 0) {
    glBindFramebuffer(GL_FRAMEBUFFER, ao_raw_fb.get());
    glUseProgram(gl.ao.get());
    bind_texture(gl.ao, "depth_texture", 0, depth);
    bind_texture(gl.ao, "normal_texture", 1, normal);
    set(gl.ao, "projection", projection);
    set(gl.ao, "inverse_projection", inverse_projection);
    set(gl.ao, "target_size", float(w), float(h));
    set(gl.ao, "radius", float(settings.ao.radius));
    const std::vector<float> kernel = ao_kernel();
    glUniform3fv(uniform(gl.ao, "kernel"), 16, kernel.data());
    gl.fullscreen();
    glBindFramebuffer(GL_FRAMEBUFFER, ao_fb.get());
    glUseProgram(gl.ao_blur.get());
    bind_texture(gl.ao_blur, "ao_texture", 0, ao_raw);
    bind_texture(gl.ao_blur, "depth_texture", 1, depth);
    set(gl.ao_blur, "inverse_projection", inverse_projection);
    set(gl.ao_blur, "target_size", float(w), float(h));
    set(gl.ao_blur, "radius", float(settings.ao.radius));
    gl.fullscreen();
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, ao_fb.get());
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  check_gl("computing ambient occlusion");
  pass_done("ambient occlusion");

  // 3. Shading.
  glViewport(0, 0, sw, sh);
  glBindFramebuffer(GL_FRAMEBUFFER, shaded_fb.get());
  glUseProgram(gl.composite.get());
  bind_texture(gl.composite, "albedo_texture", 0, albedo);
  bind_texture(gl.composite, "normal_texture", 1, normal);
  bind_texture(gl.composite, "depth_texture", 2, depth);
  bind_texture(gl.composite, "ao_texture", 3, ao);
  set(gl.composite, "inverse_projection", inverse_projection);
  set(gl.composite, "target_size", float(sw), float(sh));
  set(gl.composite, "perspective", perspective ? 1 : 0);
  const Rgb bg = settings.background;
  set(gl.composite, "background", Vec3(bg.r, bg.g, bg.b));
  set(gl.composite, "ao_strength", float(settings.ao.enabled ? settings.ao.strength : 0.0));
  set(gl.composite, "outline", float(settings.outline));
  set(gl.composite, "outline_step", float(k));
  set(gl.composite, "edge_depth", float(settings.outline_depth));
  set_lighting(gl.composite, settings.lighting);
  gl.fullscreen();
  check_gl("shading");
  pass_done("shading");

  // 4. Translucent meshes over the shaded image, tested against the scene's depth.
  glBindFramebuffer(GL_FRAMEBUFFER, overlay_fb.get());
  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_CULL_FACE);  // convex shapes: front faces only, one layer each
  glUseProgram(gl.translucent.get());
  set(gl.translucent, "view", view);
  set(gl.translucent, "projection", projection);
  set(gl.translucent, "perspective", perspective ? 1 : 0);
  // A clump sphere may touch the ideal surface (the s = 2 clump is the sphere itself); lifting
  // the surface by a fraction of a pixel keeps it from vanishing behind its own spheres.
  set(gl.translucent, "lift", float(0.5 * camera_pixel_size));
  set(gl.translucent, "grid_lines", float(settings.surface_grid));
  set(gl.translucent, "grid_width", float(0.4 * k));  // about one output pixel wide
  set(gl.translucent, "grid_colour", Vec3(0.42, 0.45, 0.50));
  set_clip(gl.translucent, planes);
  set_lighting(gl.translucent, settings.lighting);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    if (!mesh_translucent[i] || meshes[i].instance_count == 0) continue;
    glBindVertexArray(meshes[i].vao.get());
    glDrawElementsInstanced(GL_TRIANGLES, meshes[i].index_count, GL_UNSIGNED_INT, nullptr,
                            meshes[i].instance_count);
  }
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  for (int i = 0; i < 6; ++i) glDisable(GL_CLIP_DISTANCE0 + i);
  check_gl("drawing translucent meshes");
  pass_done("translucent");

  // 5. Downsample and read back (GL rows run bottom-up; images run top-down).
  glViewport(0, 0, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, output_fb.get());
  glUseProgram(gl.downsample.get());
  bind_texture(gl.downsample, "image", 0, shaded);
  set(gl.downsample, "factor", k);
  gl.fullscreen();
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  check_gl("reading the image back");
  pass_done("downsample and read back");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glUseProgram(0);
  Image image;
  image.width = w, image.height = h;
  image.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* src = rgba.data() + 4 * (static_cast<std::size_t>(h - 1 - y) * w + x);
      std::uint8_t* dst = image.pixel(x, y);
      dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
    }
  if (stats) {
    stats->spheres_given = scene.spheres.size();
    stats->spheres_drawn = spheres.size();
    stats->mesh_instances_given = mesh_given;
    stats->mesh_instances_drawn = mesh_drawn;
    stats->cull_seconds = cull_seconds;
    stats->gpu_seconds = seconds_since(t0);
    stats->pass_seconds = passes;
  }
  return image;
}

}  // namespace superdem::render
