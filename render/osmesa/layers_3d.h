// SPDX-License-Identifier: MIT
// The 3D layers of the scene report as DrawLists: the scene's true geometry as context, and
// every level of both ECV branches (3D line segments, contours, contour pairs, texlets,
// surflings, surfaces with their boundary directions) in the world frame of the views
// (ViewWorldFromCam). Colours follow the 2D layers (render/overlay): DistinctColour per contour
// and per surface, the table grey, mean colours for texlets and surflings.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/scene/scene.h"
#include "core/texture/texture_branch.h"
#include "render/osmesa/draw_list.h"
#include "render/osmesa/gltf_export.h"

namespace ecvgrasp {

// A part's colour as the 3D views show it: its texture's mean, else its albedo (linear RGB).
Eigen::Vector3f MeanColour(const MeshPart& part);

// The scene's objects (each part in its albedo, or its texture's mean colour) and the table, lit,
// as context geometry. `alpha` < 1 draws them see-through.
void AddSceneGeometry(const Scene& scene, DrawList& draw, float alpha = 1.0f);
// The same geometry in neutral greys: the backdrop of feature layers, so a texlet in its mean
// colour stands out from the object it lies on.
void AddSceneBackdrop(const Scene& scene, DrawList& draw);

// Bounds of the scene's objects (their tessellation, world frame); empty when it has none.
Eigen::AlignedBox3d SceneObjectBounds(const Scene& scene);

struct Layer3D {
  std::string id;       // "3d-segments", ...: file stem and HTML id
  std::string title;    // shown to the user
  std::string branch;   // page group, e.g. "edges (3D)"
  std::string caption;  // what the colours mean
  DrawList draw;        // world frame of the views
  std::vector<std::pair<std::string, long>> counts;
  bool with_backdrop = true;  // drawn over the scene's backdrop (AddSceneBackdrop) when known
  // The layer's nodes in the glTF export; empty: one node holding `draw`.
  std::vector<ExportNode> export_parts = {};
};

// The scene's true geometry as a 3D layer ("3d-scene"): one export node per object and the
// table.
Layer3D SceneLayer3D(const Scene& scene);

// Layers of the edge branch: segments (bars along their direction, coloured by the contour they
// joined, grey when none), contours (polylines, spheres at the ends), contour pairs.
std::vector<Layer3D> EdgeLayers3D(const EdgeBranchResult& edges,
                                  const Eigen::Isometry3d& world_from_cam);

// Layers of the texture branch: texlets (discs of the cell's size along their normals, mean
// colours), surflings (rectangles, mean colours), surfaces (one colour each, the table grey;
// boundary surflings' outward directions as arrows, corners as spheres). `fx` (px) sizes the
// texlet discs from the hex grid's radius.
std::vector<Layer3D> TextureLayers3D(const TextureBranchResult& texture,
                                     const Eigen::Isometry3d& world_from_cam, double fx);

// A grasp contact: a sphere at the point, the contact normal as an arrow (pointing into the
// object, the direction the finger pushes) and the friction cone of coefficient `mu` about it,
// translucent. Sizes in metres.
void AddContact(DrawList& draw, const Eigen::Vector3d& point_in_world,
                const Eigen::Vector3d& inward_normal_in_world, double mu, const Rgba& colour,
                double size = 0.02);

// An 8-bit BGR colour (cv::Scalar order, as render/overlay returns them) as linear RGB + alpha.
Rgba RgbaFromBgr(double b, double g, double r, float alpha = 1.0f);

}  // namespace ecvgrasp
