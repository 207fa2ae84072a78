// SPDX-License-Identifier: MIT
// Embree ray tracer for camera images: the rectified stereo pair of a Scene with ground truth.
// Takes the in-memory scene (core/scene/scene.h); knows nothing about scene files.
#pragma once

#include "core/common/options.h"
#include "core/io/stereo_frame.h"
#include "core/scene/scene.h"

namespace ecvgrasp {

struct RenderOptions {
  int samples_per_pixel = 4;  // anti-aliasing samples per pixel (stratified jitter), >= 1
  bool shadows = true;        // shadow rays towards every light
  bool noise = true;          // apply the scene's sensor-noise model
  int threads = 0;            // 0 = all cores
  double exposure = 1.0;      // linear gain on the rendered radiance before the sensor curve
                              // (a soft shoulder above 0.8, then sRGB), > 0

  template <class V>
  void Visit(V&& v) {
    v("spp", samples_per_pixel, "samples: anti-aliasing samples per pixel; in [1, 256]");
    v("shadows", shadows, "cast shadow rays");
    v("noise", noise, "apply the scene's sensor noise");
    v("threads", threads, "threads: worker threads (0 = all cores); in [0, inf)");
    v("exposure", exposure, "gain: linear gain from irradiance to sensor level; in (0, inf)");
  }
  void Check() const;  // throws InputError naming the field
};

// Renders left and right images (8-bit sRGB, BGR) and left-camera ground truth (depth, ids,
// normals at pixel centres), and fills frame.rig from scene.rig plus table_plane_in_cam.
// Deterministic: the same scene (including its seed) and options give identical pixels for
// any thread count. Throws InputError for bad options ("--set", "render.<field>") or a scene
// it cannot draw (no camera pose, mesh indices or attribute sizes out of range, a texture
// that is not CV_32FC3), WorkError when Embree fails.
StereoFrame RenderStereo(const Scene& scene, const RenderOptions& options);

}  // namespace ecvgrasp
