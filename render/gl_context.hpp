#pragma once
/// A headless OpenGL 4.5 core context (OSMesa, Mesa's llvmpipe) and small owners of GL objects.
/// Guarantees: while a GlContext lives, it is current on this thread; every GL name made through
/// these helpers is deleted by its owner; GL failures (no context, shader compile or link error,
/// incomplete framebuffer) throw GlError with the driver's message, never abort.
#include <stdexcept>
#include <string>
#include <vector>

#define GL_GLEXT_PROTOTYPES 1  // OSMesa exports the core entry points; no loader is needed
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

namespace superdem::render {

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GlContext {
 public:
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  std::string renderer() const;
  /// Another context may have been made current since (several renderers in one process).
  void make_current();

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> dummy_;  // OSMesa wants a window buffer; we draw into FBOs
};

/// Owner of one GL name; `Delete` is the matching glDelete* call.
template <void (*Delete)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) : id_(id) {}
  ~GlName() { reset(); }
  GlName(GlName&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) reset(), id_ = o.id_, o.id_ = 0;
    return *this;
  }
  GLuint get() const { return id_; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void delete_texture(GLuint id);
void delete_buffer(GLuint id);
void delete_framebuffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_program(GLuint id);

using Texture = GlName<delete_texture>;
using Buffer = GlName<delete_buffer>;
using Framebuffer = GlName<delete_framebuffer>;
using VertexArray = GlName<delete_vertex_array>;
using Program = GlName<delete_program>;

/// Compiles and links a vertex + fragment program; throws GlError with the info log.
Program make_program(const char* name, const char* vertex_source, const char* fragment_source);

/// A 2-D texture with nearest or linear filtering and clamp-to-edge.
Texture make_texture(GLenum internal_format, int width, int height, bool linear);

/// A framebuffer with the given colour attachments (in order) and an optional depth texture;
/// checks completeness.
Framebuffer make_framebuffer(const std::vector<GLuint>& colour, GLuint depth);

/// Throws GlError if the GL error flag is set, naming `where`.
void check_gl(const char* where);

}  // namespace superdem::render
