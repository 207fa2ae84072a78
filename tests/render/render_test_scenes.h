// SPDX-License-Identifier: MIT
// Small scenes built in code for the renderer's tests and benchmark: planes and boxes as
// TriangleMesh + Material, procedural checker and value-noise textures, a camera rig.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>

#include "core/scene/scene.h"

namespace ecvgrasp::testing {

// Rectangle in its own z = 0 plane, centred, extents (sx, sy) m, normal +z; uv (0,0) at
// (-sx/2, +sy/2) so the texture reads upright seen from +z with +y up. `uv_repeat` tiles.
TriangleMesh MakeRectangle(double sx, double sy, double uv_repeat = 1.0);

// Box centred at the origin with full extents `size`, 24 vertices with flat outward normals,
// each face's texture covering [0,1]^2.
TriangleMesh MakeBox(const Eigen::Vector3d& size);

// Closed cylinder about z, centred, smooth radial side normals, `segments` around.
TriangleMesh MakeCylinder(double radius, double height, int segments);

// Linear-RGB textures (CV_32FC3, RGB order).
std::shared_ptr<const cv::Mat> CheckerTexture(int size_px, int squares, const Eigen::Vector3f& a,
                                              const Eigen::Vector3f& b);
// Smooth value noise (bilinear-interpolated random lattice, several octaves) around `mean`
// with relative amplitude `amplitude`; coarsest cell `cell_px` texels; seeded.
std::shared_ptr<const cv::Mat> NoiseTexture(int size_px, int cell_px, const Eigen::Vector3f& mean,
                                            float amplitude, unsigned seed);
// Wood-like rings along one axis with grain noise.
std::shared_ptr<const cv::Mat> WoodTexture(int width_px, int height_px, unsigned seed);

// A rig at (width x height) whose intrinsics scale the 1280x960 / f = 1100 px default, with a
// left camera at `eye` looking at `target` (world, m).
StereoRig MakeRig(int width, int height, const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

// Scene with a table of `table_size` (m) with the given material, one point light, no objects.
Scene MakeTableScene(const StereoRig& rig, const Material& table_material,
                     const Eigen::Vector2d& table_size = {1.2, 0.8});

// Adds an object made of one mesh part; returns its index in scene.objects.
int AddObject(Scene& scene, const std::string& name, TriangleMesh mesh, const Material& material,
              const Eigen::Isometry3d& world_from_object);

// A demo-like scene (wood table, two label-textured boxes, a can), `width` x `height`.
Scene MakeDemoLikeScene(int width, int height);

}  // namespace ecvgrasp::testing
