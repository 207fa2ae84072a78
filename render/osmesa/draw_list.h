// SPDX-License-Identifier: MIT
// What the inspection renderer draws: plain lists of triangles and wide lines in the world
// frame (metres), with linear-RGB colours and alpha, plus builders for the shapes the report
// uses (meshes, discs, rectangles, cones, spheres, cylinders, arrows, polylines). A DrawList
// knows nothing about OpenGL; the renderer uploads it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/scene/scene.h"

namespace ecvgrasp {

// Linear RGB in [0,1] and alpha (1 = opaque).
using Rgba = Eigen::Vector4f;
inline Rgba Opaque(const Eigen::Vector3f& rgb) { return {rgb.x(), rgb.y(), rgb.z(), 1.0f}; }

// How a triangle batch is drawn.
struct TriangleStyle {
  bool lit = true;  // headlight shading from the view; false: the flat colour (silhouettes)
  // Context geometry (the scene's true meshes, the table) sits slightly behind features in
  // depth, so a feature lying on a surface is drawn over it, not half-hidden.
  bool context = false;
  bool operator==(const TriangleStyle& o) const { return lit == o.lit && context == o.context; }
};

struct TriangleBatch {
  TriangleStyle style;
  std::vector<Eigen::Vector3f> positions;  // m, world; three per triangle
  std::vector<Eigen::Vector3f> normals;    // unit, world, per vertex
  std::vector<Rgba> colours;               // per vertex
  bool translucent = false;                // alpha < 1: drawn after the opaque ones, blended
};

struct LineBatch {
  float width_px = 2;                      // on screen, independent of depth
  bool context = false;                    // as TriangleStyle::context
  std::vector<Eigen::Vector3f> positions;  // m, world; two per segment
  std::vector<Rgba> colours;               // per vertex
};

class DrawList {
 public:
  // Triangles of `mesh` placed by world_from_mesh. Colours: the mesh's per-vertex colours when
  // it has them and `use_vertex_colours`, else `colour`. Missing normals are computed per face.
  void AddMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& world_from_mesh,
               const Rgba& colour, const TriangleStyle& style = {}, bool use_vertex_colours = true);
  // One triangle with its face normal (either orientation; shading is two-sided).
  void AddTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Rgba& colour, const TriangleStyle& style = {});
  // A flat disc (regular polygon with `sides` sides) of `radius` m facing along `normal`.
  void AddDisc(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double radius,
               const Rgba& colour, int sides = 12, const TriangleStyle& style = {});
  // A flat rectangle centre +- half_u +- half_v (half_u, half_v: in-plane half extents, m).
  void AddRectangle(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_u,
                    const Eigen::Vector3d& half_v, const Rgba& colour,
                    const TriangleStyle& style = {});
  // A cone with its apex at `apex` opening along `axis` (unit) to `length` m with half-angle
  // `half_angle` rad; open at the base when `open` (a friction cone), else capped.
  void AddCone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double length,
               double half_angle, const Rgba& colour, bool open = true, int sides = 24,
               const TriangleStyle& style = {});
  void AddSphere(const Eigen::Vector3d& centre, double radius, const Rgba& colour, int rings = 8,
                 int sectors = 16, const TriangleStyle& style = {});
  // A capped cylinder from a to b.
  void AddCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                   const Rgba& colour, int sides = 12, const TriangleStyle& style = {});
  // An axis-aligned box in `world_from_box`'s frame, centred, with full extents `size` m.
  void AddBox(const Eigen::Isometry3d& world_from_box, const Eigen::Vector3d& size,
              const Rgba& colour, const TriangleStyle& style = {});
  // A wide line shaft from `tail` to `head` and a 3D cone head whose length is `head_fraction`
  // of the arrow.
  void AddArrow(const Eigen::Vector3d& tail, const Eigen::Vector3d& head, const Rgba& colour,
                float width_px = 2, double head_fraction = 0.3);

  void AddLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Rgba& colour,
               float width_px = 2, bool context = false);
  void AddPolyline(const std::vector<Eigen::Vector3d>& points, const Rgba& colour,
                   float width_px = 2, bool closed = false);

  // Everything of `other`, appended.
  void Append(const DrawList& other);

  const std::vector<TriangleBatch>& triangles() const { return triangles_; }
  const std::vector<LineBatch>& lines() const { return lines_; }
  size_t triangle_count() const;
  size_t line_count() const;
  bool empty() const { return triangle_count() == 0 && line_count() == 0; }
  // Bounds of every vertex (empty box when nothing is drawn).
  Eigen::AlignedBox3d bounds() const;

 private:
  TriangleBatch& Triangles(const TriangleStyle& style, bool translucent);
  LineBatch& Lines(float width_px, bool context);
  // A triangle fan or list helper: appends one triangle with per-vertex normals.
  void Push(const TriangleStyle& style, const Rgba& colour, const Eigen::Vector3d (&p)[3],
            const Eigen::Vector3d (&n)[3]);

  std::vector<TriangleBatch> triangles_;
  std::vector<LineBatch> lines_;
};

}  // namespace ecvgrasp
