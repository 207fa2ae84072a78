// SPDX-License-Identifier: MIT
// Table-top scenes built in code for the texture branch's tests and benchmark (boxes and cans
// with printed-label-like textures on a wood-like table), rendered by the Embree renderer,
// plus ground-truth helpers: face labels from GT ids and normals, GT 3D points.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/io/stereo_frame.h"
#include "core/scene/scene.h"

namespace ecvgrasp::testing {

// A rig at width x height (intrinsics scale the 1280x960, f = 1100 px default), baseline
// 0.12 m, looking from `eye` at `target` (world, m).
StereoRig TextureTestRig(int width, int height, const Eigen::Vector3d& eye,
                         const Eigen::Vector3d& target);

// An empty scene: wood-textured table 1.2 x 0.8 m, one point light; the default camera sits
// ~0.6 m from the table centre, ~40 deg above it.
Scene TextureTestTable(int width, int height, int seed);

// Objects with label-like textures (one texture per face, seeded). Sizes in m, yaw in rad;
// (x, y) the footprint centre on the table. Returns the object index.
int AddLabelBox(Scene& scene, const Eigen::Vector3d& size, double x, double y, double yaw,
                int seed);
int AddLabelCan(Scene& scene, double radius, double height, double x, double y, int seed);

// A folded card standing on the table: two label-textured vertical faces, `width` x `height` m
// each, meeting along a vertical ridge at (x, y) that points at the camera (which looks along
// +y); their outward normals are `angle_deg` apart, symmetric about -y. Returns the object index.
int AddLabelFold(Scene& scene, double angle_deg, double width, double height, double x, double y,
                 int seed);

// The four scenes of the tests: "standing_box", "can", "lying_box", "touching" (a tall and a
// short box side by side), and "demo" (boxes and a can together, for the benchmark).
Scene MakeTextureScene(const std::string& name, int width, int height);

// Renders with the renderer's defaults (anti-aliasing, shadows, noise).
StereoFrame RenderTextureScene(const Scene& scene);

// GT 3D point (left camera, m) at sub-pixel (u, v): depth interpolated bilinearly when the four
// surrounding pixels belong to one GT id, else the nearest pixel's. False where nothing.
bool GroundTruthPoint(const GroundTruth& gt, const StereoRig& rig, double u, double v,
                      Eigen::Vector3d& p_in_cam);

// Planar faces from GT ids and normals: per pixel a face label (0 = none), pixels of one GT id
// whose normals agree within `max_angle_deg` of the face's first pixel. Faces are numbered
// from 1; `face_id[i]`, `face_normal[i]` give GT id and mean normal of face label i.
struct FaceLabels {
  cv::Mat labels;  // CV_32S
  std::vector<int> face_id;
  std::vector<Eigen::Vector3d> face_normal;
  std::vector<int> face_pixels;
};
FaceLabels LabelPlanarFaces(const GroundTruth& gt, double max_angle_deg = 8.0);

}  // namespace ecvgrasp::testing
