// SPDX-License-Identifier: MIT
#include "render/osmesa/gl_context.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <mutex>
#include <vector>

#include "core/common/errors.h"

namespace ecvgrasp::internal {

namespace gl {
#define ECVGRASP_GL_DEFINE(name) decltype(name##_) name##_ = nullptr;
ECVGRASP_GL_FUNCTIONS(ECVGRASP_GL_DEFINE)
#undef ECVGRASP_GL_DEFINE
}  // namespace gl

void LoadOsMesa() {
  static std::once_flag once;
  static std::string failure;
  std::call_once(once, [] {
    // The soname Debian's libosmesa6 installs, then the development symlink.
    void* library = nullptr;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
      library = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (library != nullptr) break;
    }
    if (library == nullptr) {
      const char* why = dlerror();
      failure = fmt::format("OSMesa: cannot open libOSMesa.so.8 ({}; install libosmesa6)",
                            why ? why : "not found");
      return;
    }
    // Kept open for the life of the process (contexts may outlive any one owner).
#define ECVGRASP_GL_LOAD(name)                                                  \
  gl::name##_ = reinterpret_cast<decltype(gl::name##_)>(dlsym(library, #name)); \
  if (gl::name##_ == nullptr && failure.empty()) {                              \
    failure = "OSMesa: libOSMesa.so.8 has no " #name;                           \
  }
    ECVGRASP_GL_FUNCTIONS(ECVGRASP_GL_LOAD)
#undef ECVGRASP_GL_LOAD
  });
  if (!failure.empty()) throw WorkError(failure);
}

std::string GlErrorName(GLenum code) {
  switch (code) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW:
      return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW:
      return "GL_STACK_OVERFLOW";
    default:
      return fmt::format("0x{:04x}", code);
  }
}

void CheckGl(const std::string& context) {
  std::string names;
  // glGetError queues one flag per error kind; a bounded loop guards against a lost context
  // that keeps reporting.
  for (int i = 0; i < 16; ++i) {
    const GLenum code = glGetError();
    if (code == GL_NO_ERROR) break;
    if (!names.empty()) names += ", ";
    names += GlErrorName(code);
  }
  if (!names.empty()) throw WorkError(fmt::format("OpenGL: {}: {}", context, names));
}

OsMesaContext::OsMesaContext() {
  LoadOsMesa();
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context_ == nullptr) {
    throw WorkError(
        "OSMesa: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core-profile context "
        "(is libOSMesa the Gallium build? GALLIUM_DRIVER=" +
        std::string(std::getenv("GALLIUM_DRIVER") ? std::getenv("GALLIUM_DRIVER") : "unset") + ")");
  }
  MakeCurrent();
  const auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  renderer_ = str(GL_RENDERER);
  version_ = str(GL_VERSION);
  GLint samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &samples);
  max_samples_ = std::max(1, samples);
  CheckGl("querying the new context");
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void OsMesaContext::MakeCurrent() {
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(context_, placeholder_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw WorkError("OSMesa: OSMesaMakeCurrent failed");
  }
}

GlName& GlName::operator=(GlName&& o) noexcept {
  if (this != &o) {
    Reset();
    kind_ = o.kind_;
    name_ = o.name_;
    o.name_ = 0;
  }
  return *this;
}

void GlName::Reset() {
  if (name_ == 0) return;
  switch (kind_) {
    case Kind::kBuffer:
      glDeleteBuffers(1, &name_);
      break;
    case Kind::kVertexArray:
      glDeleteVertexArrays(1, &name_);
      break;
    case Kind::kFramebuffer:
      glDeleteFramebuffers(1, &name_);
      break;
    case Kind::kRenderbuffer:
      glDeleteRenderbuffers(1, &name_);
      break;
    case Kind::kProgram:
      glDeleteProgram(name_);
      break;
    case Kind::kShader:
      glDeleteShader(name_);
      break;
  }
  name_ = 0;
}

GlName MakeBuffer() {
  GLuint n = 0;
  glGenBuffers(1, &n);
  CheckGl("glGenBuffers");
  return {GlName::Kind::kBuffer, n};
}

GlName MakeVertexArray() {
  GLuint n = 0;
  glGenVertexArrays(1, &n);
  CheckGl("glGenVertexArrays");
  return {GlName::Kind::kVertexArray, n};
}

GlName MakeFramebuffer() {
  GLuint n = 0;
  glGenFramebuffers(1, &n);
  CheckGl("glGenFramebuffers");
  return {GlName::Kind::kFramebuffer, n};
}

GlName MakeRenderbuffer() {
  GLuint n = 0;
  glGenRenderbuffers(1, &n);
  CheckGl("glGenRenderbuffers");
  return {GlName::Kind::kRenderbuffer, n};
}

namespace {

GlName CompileShader(const std::string& program, GLenum stage, const char* stage_name,
                     const std::string& source) {
  GlName shader(GlName::Kind::kShader, glCreateShader(stage));
  if (shader.get() == 0) CheckGl(fmt::format("glCreateShader ({} {})", program, stage_name));
  const char* text = source.c_str();
  glShaderSource(shader.get(), 1, &text, nullptr);
  glCompileShader(shader.get());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.get(), GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader.get(), GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader.get(), length, nullptr, log.data());
    throw WorkError(fmt::format("OpenGL: compiling the {} shader of '{}': {}", stage_name, program,
                                log.data()));
  }
  CheckGl(fmt::format("compiling the {} shader of '{}'", stage_name, program));
  return shader;
}

}  // namespace

GlName MakeProgram(const std::string& name, const std::string& vertex, const std::string& geometry,
                   const std::string& fragment) {
  const GlName vs = CompileShader(name, GL_VERTEX_SHADER, "vertex", vertex);
  GlName gs;
  if (!geometry.empty()) gs = CompileShader(name, GL_GEOMETRY_SHADER, "geometry", geometry);
  const GlName fs = CompileShader(name, GL_FRAGMENT_SHADER, "fragment", fragment);
  GlName program(GlName::Kind::kProgram, glCreateProgram());
  glAttachShader(program.get(), vs.get());
  if (gs.get() != 0) glAttachShader(program.get(), gs.get());
  glAttachShader(program.get(), fs.get());
  glLinkProgram(program.get());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.get(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program.get(), GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(program.get(), length, nullptr, log.data());
    throw WorkError(fmt::format("OpenGL: linking program '{}': {}", name, log.data()));
  }
  CheckGl(fmt::format("linking program '{}'", name));
  return program;
}

}  // namespace ecvgrasp::internal
