// SPDX-License-Identifier: MIT
#include "render/osmesa/inspection_renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "render/osmesa/gl_context.h"

namespace ecvgrasp {
namespace {

using internal::CheckGl;
using internal::GlName;

// Shared by both programs: world -> camera (with the feature offset along the viewing ray) ->
// clip. sRGB encoding happens in the fragment shader; the framebuffer stores 8-bit sRGB.
constexpr const char* kTriangleVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 colour;
uniform mat4 cam_from_world;
uniform mat4 clip_from_cam;
uniform float offset_m;
out vec3 v_normal;
out vec3 v_position;
out vec4 v_colour;
void main() {
  vec4 p = cam_from_world * vec4(position, 1.0);
  float d = length(p.xyz);
  if (d > 2.0 * offset_m) p.xyz *= 1.0 - offset_m / d;
  v_position = p.xyz;
  v_normal = mat3(cam_from_world) * normal;
  v_colour = colour;
  gl_Position = clip_from_cam * p;
}
)";

constexpr const char* kTriangleFragment = R"(#version 330 core
in vec3 v_normal;
in vec3 v_position;
in vec4 v_colour;
uniform int lit;
out vec4 frag;
vec3 Srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
void main() {
  vec3 c = v_colour.rgb;
  if (lit != 0) {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(-v_position);
    if (dot(n, v) < 0.0) n = -n;  // two-sided
    // A key light above and left of the viewer (camera y points down) plus a headlight.
    vec3 l = normalize(vec3(-0.35, -0.75, -0.55));
    c *= 0.28 + 0.52 * max(dot(n, l), 0.0) + 0.32 * max(dot(n, v), 0.0);
  }
  frag = vec4(Srgb(c), v_colour.a);
}
)";

constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 2) in vec4 colour;
uniform mat4 cam_from_world;
uniform mat4 clip_from_cam;
uniform float offset_m;
out vec4 g_colour;
void main() {
  vec4 p = cam_from_world * vec4(position, 1.0);
  float d = length(p.xyz);
  if (d > 2.0 * offset_m) p.xyz *= 1.0 - offset_m / d;
  g_colour = colour;
  gl_Position = clip_from_cam * p;
}
)";

// Each line becomes a screen-aligned quad `width_px` wide with square caps; a line crossing the
// near plane is clipped to it first (so the perspective divide stays in front of the camera).
constexpr const char* kLineGeometry = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in vec4 g_colour[];
out vec4 v_colour;
uniform vec2 viewport;
uniform float half_width_px;
void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  vec4 ca = g_colour[0], cb = g_colour[1];
  float da = a.z + a.w, db = b.z + b.w;
  if (da < 0.0 && db < 0.0) return;
  if (da < 0.0) { float t = da / (da - db); a = mix(a, b, t); ca = mix(ca, cb, t); }
  else if (db < 0.0) { float t = db / (db - da); b = mix(b, a, t); cb = mix(cb, ca, t); }
  vec2 half_vp = 0.5 * viewport;
  vec2 sa = a.xy / a.w * half_vp, sb = b.xy / b.w * half_vp;
  vec2 d = sb - sa;
  float len = length(d);
  vec2 dir = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 side = vec2(-dir.y, dir.x) * half_width_px / half_vp;
  vec2 cap = dir * half_width_px / half_vp;
  v_colour = ca; gl_Position = vec4(a.xy + (-cap - side) * a.w, a.zw); EmitVertex();
  v_colour = ca; gl_Position = vec4(a.xy + (-cap + side) * a.w, a.zw); EmitVertex();
  v_colour = cb; gl_Position = vec4(b.xy + (cap - side) * b.w, b.zw); EmitVertex();
  v_colour = cb; gl_Position = vec4(b.xy + (cap + side) * b.w, b.zw); EmitVertex();
  EndPrimitive();
}
)";

constexpr const char* kLineFragment = R"(#version 330 core
in vec4 v_colour;
out vec4 frag;
vec3 Srgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
void main() { frag = vec4(Srgb(v_colour.rgb), v_colour.a); }
)";

// Interleaved vertex: position, normal, colour.
struct Vertex {
  float p[3];
  float n[3];
  float c[4];
};

GLint Uniform(GLuint program, const char* name) {
  const GLint location = glGetUniformLocation(program, name);
  if (location < 0) throw WorkError(fmt::format("OpenGL: uniform '{}' not found", name));
  return location;
}

}  // namespace

void InspectionRenderOptions::Check() const {
  if (samples < 1 || samples > 64) {
    throw InputError("--set", "inspect.samples",
                     fmt::format("must be in [1, 64] samples per pixel, got {}", samples));
  }
  if (!(feature_offset_mm >= 0 && feature_offset_mm <= 100)) {
    throw InputError("--set", "inspect.feature_offset_mm",
                     fmt::format("must be in [0, 100] mm, got {}", feature_offset_mm));
  }
}

Eigen::Matrix4f ClipFromCam(const PinholeCamera& camera, double near, double far) {
  const double w = camera.width, h = camera.height;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  // x_ndc = 2 (u + 0.5) / W - 1 with u = fx x / z + cx; likewise y with v (row 0 at the top, as
  // window row 0).
  m(0, 0) = 2.0 * camera.fx / w;
  m(0, 2) = 2.0 * (camera.cx + 0.5) / w - 1.0;
  m(1, 1) = 2.0 * camera.fy / h;
  m(1, 2) = 2.0 * (camera.cy + 0.5) / h - 1.0;
  m(2, 2) = (far + near) / (far - near);
  m(2, 3) = -2.0 * far * near / (far - near);
  m(3, 2) = 1.0;
  return m.cast<float>();
}

struct InspectionRenderer::Gl {
  internal::OsMesaContext context;
  GlName triangles, lines;
  GlName vao, vbo;
  // Multisampled target (when samples > 1) and the single-sample one that is read back.
  GlName ms_fbo, ms_colour, ms_depth;
  GlName fbo, colour, depth;
  int width = 0, height = 0, samples = 1;

  void Resize(int w, int h) {
    if (w == width && h == height && fbo.get() != 0) return;
    width = w;
    height = h;
    auto make_target = [&](GlName& f, GlName& c, GlName& d, int s, const char* what) {
      f = internal::MakeFramebuffer();
      c = internal::MakeRenderbuffer();
      d = internal::MakeRenderbuffer();
      glBindRenderbuffer(GL_RENDERBUFFER, c.get());
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_RGBA8, w, h);
      glBindRenderbuffer(GL_RENDERBUFFER, d.get());
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, GL_DEPTH_COMPONENT24, w, h);
      glBindFramebuffer(GL_FRAMEBUFFER, f.get());
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c.get());
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, d.get());
      const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
      if (status != GL_FRAMEBUFFER_COMPLETE) {
        throw WorkError(fmt::format("OpenGL: {} framebuffer {}x{} ({} samples) incomplete: 0x{:x}",
                                    what, w, h, s, status));
      }
      CheckGl(fmt::format("creating the {} framebuffer {}x{}", what, w, h));
    };
    if (samples > 1) make_target(ms_fbo, ms_colour, ms_depth, samples, "multisample");
    make_target(fbo, colour, depth, 0, "resolve");
  }
};

InspectionRenderer::InspectionRenderer(const InspectionRenderOptions& options) : options_(options) {
  options_.Check();
  gl_ = std::make_unique<Gl>();
  gl_->samples = std::min(options_.samples, gl_->context.max_samples());
  gl_->triangles = internal::MakeProgram("triangles", kTriangleVertex, "", kTriangleFragment);
  gl_->lines = internal::MakeProgram("lines", kLineVertex, kLineGeometry, kLineFragment);
  gl_->vao = internal::MakeVertexArray();
  gl_->vbo = internal::MakeBuffer();
  glBindVertexArray(gl_->vao.get());
  glBindBuffer(GL_ARRAY_BUFFER, gl_->vbo.get());
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, p)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, n)));
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, c)));
  for (GLuint i = 0; i < 3; ++i) glEnableVertexAttribArray(i);
  CheckGl("setting up the vertex layout");
}

InspectionRenderer::~InspectionRenderer() {
  // GL names are deleted with the context current; the context goes last (declared first).
  if (gl_) gl_->context.MakeCurrent();
}

std::string InspectionRenderer::gl_description() const {
  return gl_->context.renderer() + " / OpenGL " + gl_->context.version();
}

int InspectionRenderer::samples() const { return gl_->samples; }

cv::Mat InspectionRenderer::Render(const DrawList& draw, const InspectionView& view) {
  const PinholeCamera& camera = view.camera;
  if (camera.width < 1 || camera.height < 1 || camera.width > 16384 || camera.height > 16384) {
    throw WorkError(fmt::format("inspection view '{}': image size {}x{} out of range", view.id,
                                camera.width, camera.height));
  }
  Gl& gl = *gl_;
  gl.context.MakeCurrent();
  gl.Resize(camera.width, camera.height);

  // Depth range from what is drawn, seen from this camera.
  const Eigen::Isometry3d cam_from_world = view.world_from_cam.inverse();
  double z_min = 1e30, z_max = 0;
  const Eigen::AlignedBox3d box = draw.bounds();
  if (!box.isEmpty()) {
    for (int i = 0; i < 8; ++i) {
      const double z =
          (cam_from_world * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i))).z();
      z_min = std::min(z_min, z);
      z_max = std::max(z_max, z);
    }
  }
  const double far = std::max(z_max * 1.05 + 0.01, 0.1);
  const double near = std::clamp(z_min * 0.9, std::max(0.005, far * 1e-4), far * 0.5);
  const Eigen::Matrix4f clip_from_cam = ClipFromCam(camera, near, far);
  const Eigen::Matrix4f cam_from_world_f = cam_from_world.matrix().cast<float>();

  glBindFramebuffer(GL_FRAMEBUFFER, gl.samples > 1 ? gl.ms_fbo.get() : gl.fbo.get());
  glViewport(0, 0, camera.width, camera.height);
  const Eigen::Vector3f bg = options_.background;
  glClearColor(LinearToSrgb(bg.x()), LinearToSrgb(bg.y()), LinearToSrgb(bg.z()), 1.0f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  if (gl.samples > 1) glEnable(GL_MULTISAMPLE);
  CheckGl(fmt::format("clearing view '{}'", view.id));

  const float offset_m = static_cast<float>(options_.feature_offset_mm * 1e-3);
  std::vector<Vertex> vertices;
  auto upload = [&](const std::vector<Eigen::Vector3f>& p, const std::vector<Eigen::Vector3f>* n,
                    const std::vector<Rgba>& c) {
    vertices.resize(p.size());
    for (size_t i = 0; i < p.size(); ++i) {
      Vertex& v = vertices[i];
      for (int k = 0; k < 3; ++k) v.p[k] = p[i][k];
      for (int k = 0; k < 3; ++k) v.n[k] = n ? (*n)[i][k] : 0.0f;
      for (int k = 0; k < 4; ++k) v.c[k] = c[i][k];
    }
    glBindBuffer(GL_ARRAY_BUFFER, gl.vbo.get());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STREAM_DRAW);
  };
  auto common_uniforms = [&](GLuint program, bool context) {
    glUseProgram(program);
    glUniformMatrix4fv(Uniform(program, "cam_from_world"), 1, GL_FALSE, cam_from_world_f.data());
    glUniformMatrix4fv(Uniform(program, "clip_from_cam"), 1, GL_FALSE, clip_from_cam.data());
    glUniform1f(Uniform(program, "offset_m"), context ? 0.0f : offset_m);
  };
  auto draw_triangles = [&](const TriangleBatch& b) {
    if (b.positions.empty()) return;
    common_uniforms(gl.triangles.get(), b.style.context);
    glUniform1i(Uniform(gl.triangles.get(), "lit"), b.style.lit ? 1 : 0);
    upload(b.positions, &b.normals, b.colours);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(b.positions.size()));
    CheckGl(fmt::format("drawing {} triangles in view '{}'", b.positions.size() / 3, view.id));
  };
  glBindVertexArray(gl.vao.get());
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  for (const TriangleBatch& b : draw.triangles()) {
    if (!b.translucent) draw_triangles(b);
  }
  for (const LineBatch& b : draw.lines()) {
    if (b.positions.empty()) continue;
    common_uniforms(gl.lines.get(), b.context);
    glUniform2f(Uniform(gl.lines.get(), "viewport"), static_cast<float>(camera.width),
                static_cast<float>(camera.height));
    glUniform1f(Uniform(gl.lines.get(), "half_width_px"), 0.5f * b.width_px);
    upload(b.positions, nullptr, b.colours);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(b.positions.size()));
    CheckGl(fmt::format("drawing {} lines in view '{}'", b.positions.size() / 2, view.id));
  }
  // Translucent surfaces (friction cones) last, blended, not hiding what lies behind them.
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  for (const TriangleBatch& b : draw.triangles()) {
    if (b.translucent) draw_triangles(b);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);

  if (gl.samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.ms_fbo.get());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, gl.fbo.get());
    glBlitFramebuffer(0, 0, camera.width, camera.height, 0, 0, camera.width, camera.height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    CheckGl(fmt::format("resolving the multisampled view '{}'", view.id));
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gl.fbo.get());
  cv::Mat rgba(camera.height, camera.width, CV_8UC4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  CheckGl(fmt::format("reading back view '{}'", view.id));
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  cv::Mat bgr(camera.height, camera.width, CV_8UC3);
  for (int r = 0; r < camera.height; ++r) {
    const cv::Vec4b* src = rgba.ptr<cv::Vec4b>(r);
    cv::Vec3b* dst = bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < camera.width; ++c) dst[c] = {src[c][2], src[c][1], src[c][0]};
  }
  return bgr;
}

}  // namespace ecvgrasp
