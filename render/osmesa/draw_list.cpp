// SPDX-License-Identifier: MIT
#include "render/osmesa/draw_list.h"

#include <cmath>

#include "core/common/units.h"

namespace ecvgrasp {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

Eigen::Vector3d FaceNormal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
}

// Orthonormal u, v with u x v = axis.
void Basis(const Eigen::Vector3d& axis, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = axis.unitOrthogonal();
  v = axis.cross(u);
}

}  // namespace

TriangleBatch& DrawList::Triangles(const TriangleStyle& style, bool translucent) {
  for (TriangleBatch& b : triangles_) {
    if (b.style == style && b.translucent == translucent) return b;
  }
  triangles_.push_back({});
  triangles_.back().style = style;
  triangles_.back().translucent = translucent;
  return triangles_.back();
}

LineBatch& DrawList::Lines(float width_px, bool context) {
  for (LineBatch& b : lines_) {
    if (b.width_px == width_px && b.context == context) return b;
  }
  lines_.push_back({});
  lines_.back().width_px = width_px;
  lines_.back().context = context;
  return lines_.back();
}

void DrawList::Push(const TriangleStyle& style, const Rgba& colour, const Eigen::Vector3d (&p)[3],
                    const Eigen::Vector3d (&n)[3]) {
  TriangleBatch& batch = Triangles(style, colour.w() < 1.0f);
  for (int i = 0; i < 3; ++i) {
    batch.positions.push_back(p[i].cast<float>());
    batch.normals.push_back(n[i].cast<float>());
    batch.colours.push_back(colour);
  }
}

void DrawList::AddMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& world_from_mesh,
                       const Rgba& colour, const TriangleStyle& style, bool use_vertex_colours) {
  const bool has_normals = mesh.normals.size() == mesh.vertices.size();
  const bool has_colours = use_vertex_colours && mesh.colours.size() == mesh.vertices.size();
  const Eigen::Matrix3d rotation = world_from_mesh.linear();
  TriangleBatch& batch = Triangles(style, colour.w() < 1.0f);
  const int count = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= count) continue;  // validated by the loader
    Eigen::Vector3d p[3];
    for (int i = 0; i < 3; ++i) p[i] = world_from_mesh * mesh.vertices[t[i]].cast<double>();
    const Eigen::Vector3d face = FaceNormal(p[0], p[1], p[2]);
    for (int i = 0; i < 3; ++i) {
      batch.positions.push_back(p[i].cast<float>());
      const Eigen::Vector3d n =
          has_normals ? Eigen::Vector3d(rotation * mesh.normals[t[i]].cast<double>()) : face;
      batch.normals.push_back(n.normalized().cast<float>());
      batch.colours.push_back(has_colours ? Rgba(mesh.colours[t[i]].x(), mesh.colours[t[i]].y(),
                                                 mesh.colours[t[i]].z(), colour.w())
                                          : colour);
    }
  }
}

void DrawList::AddTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const Eigen::Vector3d& c, const Rgba& colour,
                           const TriangleStyle& style) {
  const Eigen::Vector3d n = FaceNormal(a, b, c);
  Push(style, colour, {a, b, c}, {n, n, n});
}

void DrawList::AddDisc(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double radius,
                       const Rgba& colour, int sides, const TriangleStyle& style) {
  Eigen::Vector3d u, v;
  const Eigen::Vector3d n = normal.normalized();
  Basis(n, u, v);
  sides = std::max(sides, 3);
  for (int i = 0; i < sides; ++i) {
    const double a0 = kTwoPi * i / sides, a1 = kTwoPi * (i + 1) / sides;
    const Eigen::Vector3d p0 = centre + radius * (std::cos(a0) * u + std::sin(a0) * v);
    const Eigen::Vector3d p1 = centre + radius * (std::cos(a1) * u + std::sin(a1) * v);
    Push(style, colour, {centre, p0, p1}, {n, n, n});
  }
}

void DrawList::AddRectangle(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_u,
                            const Eigen::Vector3d& half_v, const Rgba& colour,
                            const TriangleStyle& style) {
  const Eigen::Vector3d a = centre - half_u - half_v, b = centre + half_u - half_v,
                        c = centre + half_u + half_v, d = centre - half_u + half_v;
  const Eigen::Vector3d n = FaceNormal(a, b, c);
  Push(style, colour, {a, b, c}, {n, n, n});
  Push(style, colour, {a, c, d}, {n, n, n});
}

void DrawList::AddCone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double length,
                       double half_angle, const Rgba& colour, bool open, int sides,
                       const TriangleStyle& style) {
  const Eigen::Vector3d w = axis.normalized();
  Eigen::Vector3d u, v;
  Basis(w, u, v);
  const double radius = length * std::tan(half_angle);
  const Eigen::Vector3d base = apex + length * w;
  sides = std::max(sides, 3);
  const double c = std::cos(half_angle), s = std::sin(half_angle);
  for (int i = 0; i < sides; ++i) {
    const double a0 = kTwoPi * i / sides, a1 = kTwoPi * (i + 1) / sides;
    const Eigen::Vector3d r0 = std::cos(a0) * u + std::sin(a0) * v;
    const Eigen::Vector3d r1 = std::cos(a1) * u + std::sin(a1) * v;
    // Side normals: perpendicular to the slant, pointing outwards.
    const Eigen::Vector3d n0 = c * r0 - s * w, n1 = c * r1 - s * w;
    const Eigen::Vector3d nm = (n0 + n1).normalized();
    Push(style, colour, {apex, base + radius * r0, base + radius * r1}, {nm, n0, n1});
    if (!open) Push(style, colour, {base, base + radius * r1, base + radius * r0}, {w, w, w});
  }
}

void DrawList::AddSphere(const Eigen::Vector3d& centre, double radius, const Rgba& colour,
                         int rings, int sectors, const TriangleStyle& style) {
  rings = std::max(rings, 2);
  sectors = std::max(sectors, 3);
  auto point = [&](int ring, int sector) -> Eigen::Vector3d {
    const double theta = kTwoPi * 0.5 * ring / rings, phi = kTwoPi * sector / sectors;
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < sectors; ++s) {
      const Eigen::Vector3d n00 = point(r, s), n01 = point(r, s + 1), n10 = point(r + 1, s),
                            n11 = point(r + 1, s + 1);
      if (r > 0) {
        Push(style, colour, {centre + radius * n00, centre + radius * n10, centre + radius * n01},
             {n00, n10, n01});
      }
      if (r + 1 < rings) {
        Push(style, colour, {centre + radius * n01, centre + radius * n10, centre + radius * n11},
             {n01, n10, n11});
      }
    }
  }
}

void DrawList::AddCylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                           const Rgba& colour, int sides, const TriangleStyle& style) {
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() <= 0) return;
  const Eigen::Vector3d w = axis.normalized();
  Eigen::Vector3d u, v;
  Basis(w, u, v);
  sides = std::max(sides, 3);
  for (int i = 0; i < sides; ++i) {
    const double a0 = kTwoPi * i / sides, a1 = kTwoPi * (i + 1) / sides;
    const Eigen::Vector3d r0 = std::cos(a0) * u + std::sin(a0) * v;
    const Eigen::Vector3d r1 = std::cos(a1) * u + std::sin(a1) * v;
    Push(style, colour, {a + radius * r0, b + radius * r0, b + radius * r1}, {r0, r0, r1});
    Push(style, colour, {a + radius * r0, b + radius * r1, a + radius * r1}, {r0, r1, r1});
    Push(style, colour, {b, b + radius * r0, b + radius * r1}, {w, w, w});
    Push(style, colour, {a, a + radius * r1, a + radius * r0}, {-w, -w, -w});
  }
}

void DrawList::AddBox(const Eigen::Isometry3d& world_from_box, const Eigen::Vector3d& size,
                      const Rgba& colour, const TriangleStyle& style) {
  const Eigen::Vector3d h = 0.5 * size;
  const Eigen::Matrix3d r = world_from_box.linear();
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      const Eigen::Vector3d n_box = sign * Eigen::Vector3d::Unit(axis);
      const Eigen::Vector3d u_box = Eigen::Vector3d::Unit((axis + 1) % 3) * h[(axis + 1) % 3];
      const Eigen::Vector3d v_box = Eigen::Vector3d::Unit((axis + 2) % 3) * h[(axis + 2) % 3];
      const Eigen::Vector3d centre = world_from_box * Eigen::Vector3d(n_box.cwiseProduct(h));
      AddRectangle(centre, r * u_box, r * v_box, colour, style);
    }
  }
}

void DrawList::AddArrow(const Eigen::Vector3d& tail, const Eigen::Vector3d& head,
                        const Rgba& colour, float width_px, double head_fraction) {
  const Eigen::Vector3d d = head - tail;
  const double length = d.norm();
  if (length <= 0) return;
  const double head_length = head_fraction * length;
  const Eigen::Vector3d neck = head - head_length * d / length;
  AddLine(tail, neck, colour, width_px);
  // Apex at the head, opening back towards the tail.
  AddCone(head, -d / length, head_length, 0.38, colour, /*open=*/false, 12);
}

void DrawList::AddLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Rgba& colour,
                       float width_px, bool context) {
  LineBatch& batch = Lines(width_px, context);
  batch.positions.push_back(a.cast<float>());
  batch.positions.push_back(b.cast<float>());
  batch.colours.push_back(colour);
  batch.colours.push_back(colour);
}

void DrawList::AddPolyline(const std::vector<Eigen::Vector3d>& points, const Rgba& colour,
                           float width_px, bool closed) {
  for (size_t i = 0; i + 1 < points.size(); ++i)
    AddLine(points[i], points[i + 1], colour, width_px);
  if (closed && points.size() > 2) AddLine(points.back(), points.front(), colour, width_px);
}

void DrawList::Append(const DrawList& other) {
  for (const TriangleBatch& src : other.triangles_) {
    TriangleBatch& dst = Triangles(src.style, src.translucent);
    dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
    dst.normals.insert(dst.normals.end(), src.normals.begin(), src.normals.end());
    dst.colours.insert(dst.colours.end(), src.colours.begin(), src.colours.end());
  }
  for (const LineBatch& src : other.lines_) {
    LineBatch& dst = Lines(src.width_px, src.context);
    dst.positions.insert(dst.positions.end(), src.positions.begin(), src.positions.end());
    dst.colours.insert(dst.colours.end(), src.colours.begin(), src.colours.end());
  }
}

size_t DrawList::triangle_count() const {
  size_t n = 0;
  for (const TriangleBatch& b : triangles_) n += b.positions.size() / 3;
  return n;
}

size_t DrawList::line_count() const {
  size_t n = 0;
  for (const LineBatch& b : lines_) n += b.positions.size() / 2;
  return n;
}

Eigen::AlignedBox3d DrawList::bounds() const {
  Eigen::AlignedBox3d box;
  for (const TriangleBatch& b : triangles_) {
    for (const Eigen::Vector3f& p : b.positions) box.extend(p.cast<double>());
  }
  for (const LineBatch& b : lines_) {
    for (const Eigen::Vector3f& p : b.positions) box.extend(p.cast<double>());
  }
  return box;
}

}  // namespace ecvgrasp
