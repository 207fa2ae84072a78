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

// libOSMesa is opened at run time (dlopen) when the first context is made, not linked: it
// brings in LLVM (llvmpipe), and loading that costs every ecvgrasp process ~60 ms of CPU and
// 3,300 page faults, also the processes that never draw (analyze). Each OSMesa and OpenGL
// function used is a pointer in ecvgrasp::internal::gl, filled from the library; the macros
// below make the usual names call through it. A function not listed here does not link.
#define ECVGRASP_GL_FUNCTIONS(X)      \
  X(OSMesaCreateContextAttribs)       \
  X(OSMesaDestroyContext)             \
  X(OSMesaGetCurrentContext)          \
  X(OSMesaMakeCurrent)                \
  X(glAttachShader)                   \
  X(glBindBuffer)                     \
  X(glBindFramebuffer)                \
  X(glBindRenderbuffer)               \
  X(glBindVertexArray)                \
  X(glBlendFunc)                      \
  X(glBlitFramebuffer)                \
  X(glBufferData)                     \
  X(glCheckFramebufferStatus)         \
  X(glClear)                          \
  X(glClearColor)                     \
  X(glClearDepth)                     \
  X(glCompileShader)                  \
  X(glCreateProgram)                  \
  X(glCreateShader)                   \
  X(glDeleteBuffers)                  \
  X(glDeleteFramebuffers)             \
  X(glDeleteProgram)                  \
  X(glDeleteRenderbuffers)            \
  X(glDeleteShader)                   \
  X(glDeleteVertexArrays)             \
  X(glDepthFunc)                      \
  X(glDepthMask)                      \
  X(glDisable)                        \
  X(glDrawArrays)                     \
  X(glEnable)                         \
  X(glEnableVertexAttribArray)        \
  X(glFramebufferRenderbuffer)        \
  X(glGenBuffers)                     \
  X(glGenFramebuffers)                \
  X(glGenRenderbuffers)               \
  X(glGenVertexArrays)                \
  X(glGetError)                       \
  X(glGetIntegerv)                    \
  X(glGetProgramInfoLog)              \
  X(glGetProgramiv)                   \
  X(glGetShaderInfoLog)               \
  X(glGetShaderiv)                    \
  X(glGetString)                      \
  X(glGetUniformLocation)             \
  X(glLinkProgram)                    \
  X(glPixelStorei)                    \
  X(glReadPixels)                     \
  X(glRenderbufferStorageMultisample) \
  X(glShaderSource)                   \
  X(glUniform1f)                      \
  X(glUniform1i)                      \
  X(glUniform2f)                      \
  X(glUniformMatrix4fv)               \
  X(glUseProgram)                     \
  X(glVertexAttribPointer)            \
  X(glViewport)

namespace ecvgrasp::internal::gl {
#define ECVGRASP_GL_DECLARE(name) extern decltype(&::name) name##_;
ECVGRASP_GL_FUNCTIONS(ECVGRASP_GL_DECLARE)
#undef ECVGRASP_GL_DECLARE
}  // namespace ecvgrasp::internal::gl

namespace ecvgrasp::internal {
// Opens libOSMesa and fills the table (once per process; thread-safe). Throws WorkError
// naming the library when it cannot be opened or lacks a function.
void LoadOsMesa();
}  // namespace ecvgrasp::internal

// clang-format off
#define OSMesaCreateContextAttribs ::ecvgrasp::internal::gl::OSMesaCreateContextAttribs_
#define OSMesaDestroyContext ::ecvgrasp::internal::gl::OSMesaDestroyContext_
#define OSMesaGetCurrentContext ::ecvgrasp::internal::gl::OSMesaGetCurrentContext_
#define OSMesaMakeCurrent ::ecvgrasp::internal::gl::OSMesaMakeCurrent_
#define glAttachShader ::ecvgrasp::internal::gl::glAttachShader_
#define glBindBuffer ::ecvgrasp::internal::gl::glBindBuffer_
#define glBindFramebuffer ::ecvgrasp::internal::gl::glBindFramebuffer_
#define glBindRenderbuffer ::ecvgrasp::internal::gl::glBindRenderbuffer_
#define glBindVertexArray ::ecvgrasp::internal::gl::glBindVertexArray_
#define glBlendFunc ::ecvgrasp::internal::gl::glBlendFunc_
#define glBlitFramebuffer ::ecvgrasp::internal::gl::glBlitFramebuffer_
#define glBufferData ::ecvgrasp::internal::gl::glBufferData_
#define glCheckFramebufferStatus ::ecvgrasp::internal::gl::glCheckFramebufferStatus_
#define glClear ::ecvgrasp::internal::gl::glClear_
#define glClearColor ::ecvgrasp::internal::gl::glClearColor_
#define glClearDepth ::ecvgrasp::internal::gl::glClearDepth_
#define glCompileShader ::ecvgrasp::internal::gl::glCompileShader_
#define glCreateProgram ::ecvgrasp::internal::gl::glCreateProgram_
#define glCreateShader ::ecvgrasp::internal::gl::glCreateShader_
#define glDeleteBuffers ::ecvgrasp::internal::gl::glDeleteBuffers_
#define glDeleteFramebuffers ::ecvgrasp::internal::gl::glDeleteFramebuffers_
#define glDeleteProgram ::ecvgrasp::internal::gl::glDeleteProgram_
#define glDeleteRenderbuffers ::ecvgrasp::internal::gl::glDeleteRenderbuffers_
#define glDeleteShader ::ecvgrasp::internal::gl::glDeleteShader_
#define glDeleteVertexArrays ::ecvgrasp::internal::gl::glDeleteVertexArrays_
#define glDepthFunc ::ecvgrasp::internal::gl::glDepthFunc_
#define glDepthMask ::ecvgrasp::internal::gl::glDepthMask_
#define glDisable ::ecvgrasp::internal::gl::glDisable_
#define glDrawArrays ::ecvgrasp::internal::gl::glDrawArrays_
#define glEnable ::ecvgrasp::internal::gl::glEnable_
#define glEnableVertexAttribArray ::ecvgrasp::internal::gl::glEnableVertexAttribArray_
#define glFramebufferRenderbuffer ::ecvgrasp::internal::gl::glFramebufferRenderbuffer_
#define glGenBuffers ::ecvgrasp::internal::gl::glGenBuffers_
#define glGenFramebuffers ::ecvgrasp::internal::gl::glGenFramebuffers_
#define glGenRenderbuffers ::ecvgrasp::internal::gl::glGenRenderbuffers_
#define glGenVertexArrays ::ecvgrasp::internal::gl::glGenVertexArrays_
#define glGetError ::ecvgrasp::internal::gl::glGetError_
#define glGetIntegerv ::ecvgrasp::internal::gl::glGetIntegerv_
#define glGetProgramInfoLog ::ecvgrasp::internal::gl::glGetProgramInfoLog_
#define glGetProgramiv ::ecvgrasp::internal::gl::glGetProgramiv_
#define glGetShaderInfoLog ::ecvgrasp::internal::gl::glGetShaderInfoLog_
#define glGetShaderiv ::ecvgrasp::internal::gl::glGetShaderiv_
#define glGetString ::ecvgrasp::internal::gl::glGetString_
#define glGetUniformLocation ::ecvgrasp::internal::gl::glGetUniformLocation_
#define glLinkProgram ::ecvgrasp::internal::gl::glLinkProgram_
#define glPixelStorei ::ecvgrasp::internal::gl::glPixelStorei_
#define glReadPixels ::ecvgrasp::internal::gl::glReadPixels_
#define glRenderbufferStorageMultisample ::ecvgrasp::internal::gl::glRenderbufferStorageMultisample_
#define glShaderSource ::ecvgrasp::internal::gl::glShaderSource_
#define glUniform1f ::ecvgrasp::internal::gl::glUniform1f_
#define glUniform1i ::ecvgrasp::internal::gl::glUniform1i_
#define glUniform2f ::ecvgrasp::internal::gl::glUniform2f_
#define glUniformMatrix4fv ::ecvgrasp::internal::gl::glUniformMatrix4fv_
#define glUseProgram ::ecvgrasp::internal::gl::glUseProgram_
#define glVertexAttribPointer ::ecvgrasp::internal::gl::glVertexAttribPointer_
#define glViewport ::ecvgrasp::internal::gl::glViewport_
// clang-format on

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
