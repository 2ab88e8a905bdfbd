#include "gl_context.hpp"

namespace superdem::render {

GlContext::GlContext() {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) throw GlError("OSMesa could not create an OpenGL 4.5 core context");
  dummy_.assign(4 * 4 * 4, 0);
  if (!OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, 4, 4)) {
    OSMesaDestroyContext(context_);
    throw GlError("OSMesa could not make its context current");
  }
}

void GlContext::make_current() {
  if (!OSMesaMakeCurrent(context_, dummy_.data(), GL_UNSIGNED_BYTE, 4, 4))
    throw GlError("OSMesa could not make its context current");
}

GlContext::~GlContext() {
  if (context_) OSMesaDestroyContext(context_);
}

std::string GlContext::renderer() const {
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", " + (v ? v : "?");
}

void delete_texture(GLuint id) {
  glDeleteTextures(1, &id);
}
void delete_buffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
void delete_framebuffer(GLuint id) {
  glDeleteFramebuffers(1, &id);
}
void delete_vertex_array(GLuint id) {
  glDeleteVertexArrays(1, &id);
}
void delete_program(GLuint id) {
  glDeleteProgram(id);
}

namespace {

GLuint compile(const char* name, GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw GlError(std::string("shader ") + name +
                  (type == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") +
                  " does not compile: " + log);
  }
  return shader;
}

}  // namespace

Program make_program(const char* name, const char* vertex_source, const char* fragment_source) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  Program program(glCreateProgram());
  glAttachShader(program.get(), vs);
  glAttachShader(program.get(), fs);
  glLinkProgram(program.get());
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program.get(), sizeof log, nullptr, log);
    throw GlError(std::string("program ") + name + " does not link: " + log);
  }
  return program;
}

Texture make_texture(GLenum internal_format, int width, int height, bool linear) {
  GLuint id = 0;
  glGenTextures(1, &id);
  Texture texture(id);
  glBindTexture(GL_TEXTURE_2D, id);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal_format, width, height);
  const GLint filter = linear ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check_gl("creating a texture");
  return texture;
}

Framebuffer make_framebuffer(const std::vector<GLuint>& colour, GLuint depth) {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  Framebuffer fb(id);
  glBindFramebuffer(GL_FRAMEBUFFER, id);
  std::vector<GLenum> buffers;
  for (std::size_t i = 0; i < colour.size(); ++i) {
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_TEXTURE_2D, colour[i], 0);
    buffers.push_back(GL_COLOR_ATTACHMENT0 + i);
  }
  if (depth) glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, depth, 0);
  glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlError("an off-screen framebuffer is incomplete");
  return fb;
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR)
    throw GlError(std::string("OpenGL error ") + std::to_string(e) + " while " + where);
}

}  // namespace superdem::render
