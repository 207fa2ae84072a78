// SPDX-License-Identifier: MIT
// Small RAII owners of an OSMesa context and of the OpenGL objects the inspection renderer
// uses. OpenGL reports errors through glGetError and shader info logs; these types turn both
// into WorkError exceptions that say which call failed ("OpenGL: <context>: GL_INVALID_VALUE").
//
// Debian 12's libOSMesa (Mesa 22.3) is Gallium-only: llvmpipe by default (OpenGL 4.5 core and
// compatibility profiles, GLSL 4.50, up to 4x MSAA), softpipe with GALLIUM_DRIVER=softpipe
// (OpenGL 3.3). The legacy swrast OSMesa is gone. We ask OSMesaCreateContextAttribs for a 3.3
// core profile, which both drivers give, and render into framebuffer objects (the context's own
// buffer is a 1x1 placeholder), so one context draws views of any size. No window system, no
// DISPLAY, no GPU is involved. A context is current on one thread at a time.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

namespace ecvgrasp::internal {

// Throws WorkError("OpenGL: <context>: <error names>") when glGetError reports anything since
// the last check (all queued errors are drained and named).
void CheckGl(const std::string& context);
// "GL_INVALID_ENUM" etc., or "0x...." for codes without a name.
std::string GlErrorName(GLenum code);

class OsMesaContext {
 public:
  // Creates a core-profile 3.3 context and makes it current on this thread. Throws WorkError
  // when OSMesa cannot create or bind it.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  // Binds the context to the calling thread (cheap when it already is).
  void MakeCurrent();
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile)...".
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }
  int max_samples() const { return max_samples_; }

 private:
  OSMesaContext context_ = nullptr;
  std::array<std::uint8_t, 4> placeholder_{};  // the context's own 1x1 RGBA buffer
  std::string renderer_, version_;
  int max_samples_ = 1;
};

// One OpenGL object name with its deleter; the context must be current when it dies.
class GlName {
 public:
  enum class Kind { kBuffer, kVertexArray, kFramebuffer, kRenderbuffer, kProgram, kShader };
  GlName() = default;
  GlName(Kind kind, GLuint name) : kind_(kind), name_(name) {}
  ~GlName() { Reset(); }
  GlName(GlName&& o) noexcept : kind_(o.kind_), name_(o.name_) { o.name_ = 0; }
  GlName& operator=(GlName&& o) noexcept;
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;

  GLuint get() const { return name_; }
  void Reset();

 private:
  Kind kind_ = Kind::kBuffer;
  GLuint name_ = 0;
};

GlName MakeBuffer();
GlName MakeVertexArray();
GlName MakeFramebuffer();
GlName MakeRenderbuffer();
// Compiles and links a program from GLSL sources (geometry may be empty). Throws WorkError with
// the driver's info log and `name` when compiling or linking fails.
GlName MakeProgram(const std::string& name, const std::string& vertex, const std::string& geometry,
                   const std::string& fragment);

}  // namespace ecvgrasp::internal
