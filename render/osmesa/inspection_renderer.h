// SPDX-License-Identifier: MIT
// Headless OpenGL rasteriser (OSMesa, no display, no GPU) for the inspection views: draws a
// DrawList from an InspectionView into an 8-bit sRGB BGR image. The projection is the pinhole
// model of core/geometry/camera.h, exactly: a point p_in_cam lands on pixel
// camera.Project(p_in_cam), pixel (c, r) is sampled at its centre (u, v) = (c, r), so with one
// sample per pixel a silhouette covers the same pixels as the Embree renderer's ground-truth ids
// for the same camera.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "core/common/options.h"
#include "render/osmesa/draw_list.h"
#include "render/osmesa/views.h"

namespace ecvgrasp {

struct InspectionRenderOptions {
  int samples = 4;  // multisample anti-aliasing samples per pixel, 1..max (1: exact coverage)
  // Features are drawn this much nearer the camera (along their viewing ray, so their
  // projection is unchanged) than context geometry, so a feature lying on a true surface is
  // not half-hidden by it.
  double feature_offset_mm = 3.0;
  Eigen::Vector3f background{0.86f, 0.87f, 0.89f};  // linear RGB

  template <class V>
  void Visit(V&& v) {
    v("samples", samples,
      "samples: MSAA samples per pixel of the 3D views, 1 = aliased; in [1, 64]");
    v("feature_offset_mm", feature_offset_mm,
      "mm: features drawn this much nearer the camera than true surfaces; in [0, 100]");
  }
  void Check() const;  // throws InputError naming "inspect.<field>"
};

class InspectionRenderer {
 public:
  // Creates the OSMesa context and compiles the shaders. Throws WorkError when OSMesa or
  // OpenGL fail, InputError for bad options.
  explicit InspectionRenderer(const InspectionRenderOptions& options = {});
  ~InspectionRenderer();
  InspectionRenderer(const InspectionRenderer&) = delete;
  InspectionRenderer& operator=(const InspectionRenderer&) = delete;

  // The image (CV_8UC3, BGR, view.camera.height x view.camera.width) of `draw` seen from
  // `view`. Throws WorkError naming the failing step on any OpenGL error. Not thread-safe:
  // one renderer per thread.
  cv::Mat Render(const DrawList& draw, const InspectionView& view);

  // The OpenGL implementation, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) ...".
  std::string gl_description() const;
  int samples() const;  // as used (clamped to what the driver offers)

 private:
  struct Gl;
  InspectionRenderOptions options_;
  std::unique_ptr<Gl> gl_;
};

// OpenGL's clip_from_cam for `camera` (OpenCV frame) with depth range [near, far] m: maps the
// camera's pixel (u, v) to window coordinates (u + 0.5, v + 0.5) with window row 0 at the top
// image row, so glReadPixels returns rows top-down.
Eigen::Matrix4f ClipFromCam(const PinholeCamera& camera, double near, double far);

}  // namespace ecvgrasp
