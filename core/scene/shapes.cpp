// SPDX-License-Identifier: MIT
#include "core/scene/shapes.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/units.h"

namespace ecvgrasp {
namespace {

// Appends a quad (corners counter-clockwise seen from outside) with a flat normal.
void AddQuad(TriangleMesh& m, const Eigen::Vector3d& centre, const Eigen::Vector3d& right,
             const Eigen::Vector3d& up, const Eigen::Vector3d& normal) {
  const int base = static_cast<int>(m.vertices.size());
  const Eigen::Vector3d corners[4] = {centre - right - up, centre + right - up, centre + right + up,
                                      centre - right + up};
  const Eigen::Vector2f uvs[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  for (int i = 0; i < 4; ++i) {
    m.vertices.push_back(corners[i].cast<float>());
    m.normals.push_back(normal.cast<float>());
    m.uvs.push_back(uvs[i]);
  }
  m.triangles.emplace_back(base, base + 1, base + 2);
  m.triangles.emplace_back(base, base + 2, base + 3);
}

// Ring of segments + 1 vertices (the seam is duplicated so u runs 0..1) at radius r, height z,
// with the profile normal (radial, z) turned around the axis. Returns the first index.
int AddRing(TriangleMesh& m, double r, double z, const Eigen::Vector2d& normal_rz, float v,
            int segments) {
  const int first = static_cast<int>(m.vertices.size());
  for (int k = 0; k <= segments; ++k) {
    // Exact multiples of pi/2 land on the axes, so axis-aligned extents are exact.
    const double theta = 2.0 * kPi * (k % segments) / segments;
    const double c = std::cos(theta), s = std::sin(theta);
    m.vertices.emplace_back(static_cast<float>(r * c), static_cast<float>(r * s),
                            static_cast<float>(z));
    m.normals.push_back(Eigen::Vector3d(normal_rz.x() * c, normal_rz.x() * s, normal_rz.y())
                            .normalized()
                            .cast<float>());
    m.uvs.emplace_back(static_cast<float>(k) / static_cast<float>(segments), v);
  }
  return first;
}

// Connects ring a (lower along the profile) to ring b with quads facing outward (or inward
// when `inward`), skipping triangles that collapse where a ring has radius 0.
void ConnectRings(TriangleMesh& m, int a, int b, int segments, bool a_point, bool b_point,
                  bool inward) {
  for (int k = 0; k < segments; ++k) {
    const int a0 = a + k, a1 = a + k + 1, b0 = b + k, b1 = b + k + 1;
    if (!a_point) {
      m.triangles.push_back(inward ? Eigen::Vector3i(a0, b1, a1) : Eigen::Vector3i(a0, a1, b1));
    }
    if (!b_point) {
      m.triangles.push_back(inward ? Eigen::Vector3i(a0, b0, b1) : Eigen::Vector3i(a0, b1, b0));
    }
  }
}

// Flat disc (r_inner = 0) or annulus at height z facing +z (up) or -z, with a planar UV
// mapping that covers a square of side 2 * uv_radius.
void AddDisc(TriangleMesh& m, double r_outer, double r_inner, double z, bool up, int segments,
             double uv_radius) {
  const Eigen::Vector3f normal(0, 0, up ? 1.0f : -1.0f);
  auto uv = [&](double x, double y) {
    // Seen from below the image is mirrored so that it reads upright from outside.
    return Eigen::Vector2f(static_cast<float>(0.5 + x / (2 * uv_radius)),
                           static_cast<float>(0.5 + (up ? -y : y) / (2 * uv_radius)));
  };
  // A ring of `count` vertices at `radius` (a single centre vertex when radius is 0).
  auto add_ring = [&](double radius, int count) {
    const int first = static_cast<int>(m.vertices.size());
    for (int k = 0; k < count; ++k) {
      const double theta = 2.0 * kPi * k / segments;
      const double x = radius * std::cos(theta), y = radius * std::sin(theta);
      m.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      m.normals.push_back(normal);
      m.uvs.push_back(uv(x, y));
    }
    return first;
  };
  const int outer = add_ring(r_outer, segments);
  const int inner = add_ring(r_inner, r_inner > 0 ? segments : 1);
  for (int k = 0; k < segments; ++k) {
    const int o0 = outer + k, o1 = outer + (k + 1) % segments;
    const int i0 = r_inner > 0 ? inner + k : inner;
    const int i1 = r_inner > 0 ? inner + (k + 1) % segments : inner;
    const Eigen::Vector3i t1 = up ? Eigen::Vector3i(o0, o1, i1) : Eigen::Vector3i(o0, i1, o1);
    m.triangles.push_back(t1);
    if (r_inner > 0) {
      m.triangles.push_back(up ? Eigen::Vector3i(o0, i1, i0) : Eigen::Vector3i(o0, i0, i1));
    }
  }
}

// Outward normal (radial, z) of a profile segment from a to b (z non-decreasing).
Eigen::Vector2d SegmentNormal(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  return Eigen::Vector2d(d.y(), -d.x()).normalized();
}

// Side surface of a profile: one ring pair per segment so that creases stay sharp; smooth
// joints share the averaged normal. `inward` flips normals and winding (inside of a vessel).
void AddProfileSurface(TriangleMesh& m, const std::vector<Eigen::Vector2d>& profile, int segments,
                       double crease_deg, bool inward) {
  const size_t n = profile.size();
  std::vector<Eigen::Vector2d> seg_normal(n - 1);
  std::vector<double> arclength(n, 0.0);
  for (size_t j = 0; j + 1 < n; ++j) {
    seg_normal[j] = SegmentNormal(profile[j], profile[j + 1]);
    arclength[j + 1] = arclength[j] + (profile[j + 1] - profile[j]).norm();
  }
  const double total = std::max(arclength.back(), 1e-12);
  const double cos_crease = std::cos(crease_deg * kPi / 180.0);
  // Normal of segment j at its end `i` (i = j or j + 1), averaged with the neighbour segment
  // when the joint is smooth.
  auto end_normal = [&](size_t j, size_t i) {
    const size_t other = i == j ? j - 1 : j + 1;  // neighbouring segment sharing vertex i
    const bool has_other = i == j ? j > 0 : j + 1 < n - 1;
    if (!has_other || seg_normal[j].dot(seg_normal[other]) < cos_crease) return seg_normal[j];
    return Eigen::Vector2d((seg_normal[j] + seg_normal[other]).normalized());
  };
  const double sign = inward ? -1.0 : 1.0;
  for (size_t j = 0; j + 1 < n; ++j) {
    const Eigen::Vector2d& a = profile[j];
    const Eigen::Vector2d& b = profile[j + 1];
    if (a.x() == 0 && b.x() == 0) continue;  // a segment on the axis has no surface
    const int ring_a = AddRing(m, a.x(), a.y(), sign * end_normal(j, j),
                               static_cast<float>(1.0 - arclength[j] / total), segments);
    const int ring_b = AddRing(m, b.x(), b.y(), sign * end_normal(j, j + 1),
                               static_cast<float>(1.0 - arclength[j + 1] / total), segments);
    ConnectRings(m, ring_a, ring_b, segments, a.x() == 0, b.x() == 0, inward);
  }
}

double ProfileLength(const std::vector<Eigen::Vector2d>& profile) {
  double length = 0;
  for (size_t j = 0; j + 1 < profile.size(); ++j) length += (profile[j + 1] - profile[j]).norm();
  return length;
}

double MaxRadius(const std::vector<Eigen::Vector2d>& profile) {
  double r = 0;
  for (const Eigen::Vector2d& p : profile) r = std::max(r, p.x());
  return r;
}

}  // namespace

std::vector<ShapePart> TessellateBox(const Eigen::Vector3d& size) {
  struct Face {
    const char* name;
    Eigen::Vector3d normal, right, up;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  // right = up x normal, so right x up = normal: counter-clockwise seen from outside.
  const Face faces[6] = {{"+x", x, y, z},  {"-x", -x, -y, z}, {"+y", y, -x, z},
                         {"-y", -y, x, z}, {"+z", z, x, y},   {"-z", -z, x, -y}};
  const Eigen::Vector3d half = size / 2;
  std::vector<ShapePart> parts;
  for (const Face& f : faces) {
    ShapePart part;
    part.name = f.name;
    const double hr = std::abs(f.right.dot(half)), hu = std::abs(f.up.dot(half));
    AddQuad(part.mesh, f.normal * std::abs(f.normal.dot(half)), f.right * hr, f.up * hu, f.normal);
    part.texture_size = {2 * hr, 2 * hu};
    parts.push_back(std::move(part));
  }
  return parts;
}

std::vector<ShapePart> TessellateCylinder(double radius, double height, int segments) {
  return TessellateRevolution({{radius, -height / 2}, {radius, height / 2}}, segments, false, 0);
}

std::vector<ShapePart> TessellateRevolution(const std::vector<Eigen::Vector2d>& profile,
                                            int segments, bool open_top, double wall,
                                            double crease_deg) {
  std::vector<ShapePart> parts;
  const double r_max = MaxRadius(profile);
  ShapePart side;
  side.name = "side";
  AddProfileSurface(side.mesh, profile, segments, crease_deg, false);
  side.texture_size = {2 * kPi * r_max, ProfileLength(profile)};
  parts.push_back(std::move(side));

  const Eigen::Vector2d& first = profile.front();
  const Eigen::Vector2d& last = profile.back();
  if (first.x() > 0) {
    ShapePart bottom;
    bottom.name = "bottom";
    AddDisc(bottom.mesh, first.x(), 0, first.y(), false, segments, first.x());
    bottom.texture_size = {2 * first.x(), 2 * first.x()};
    parts.push_back(std::move(bottom));
  }
  if (last.x() > 0 && !open_top) {
    ShapePart top;
    top.name = "top";
    AddDisc(top.mesh, last.x(), 0, last.y(), true, segments, last.x());
    top.texture_size = {2 * last.x(), 2 * last.x()};
    parts.push_back(std::move(top));
  }
  if (open_top && wall > 0) {
    // Inner wall: the outer profile moved inwards by `wall`, from the floor (z0 + wall) up.
    const double floor_z = first.y() + wall;
    std::vector<Eigen::Vector2d> inner;
    for (size_t j = 0; j + 1 < profile.size(); ++j) {
      const Eigen::Vector2d& a = profile[j];
      const Eigen::Vector2d& b = profile[j + 1];
      if (inner.empty() && b.y() > floor_z) {
        const double t = a.y() >= floor_z ? 0.0 : (floor_z - a.y()) / (b.y() - a.y());
        inner.emplace_back(a.x() + t * (b.x() - a.x()) - wall, std::max(a.y(), floor_z));
      }
      if (!inner.empty()) inner.emplace_back(b.x() - wall, b.y());
    }
    ShapePart inside;
    inside.name = "inside";
    if (inner.size() >= 2) {
      AddProfileSurface(inside.mesh, inner, segments, crease_deg, true);
      AddDisc(inside.mesh, inner.front().x(), 0, floor_z, true, segments, r_max);
    }
    ShapePart rim;
    rim.name = "top";
    AddDisc(rim.mesh, last.x(), last.x() - wall, last.y(), true, segments, last.x());
    rim.texture_size = {2 * last.x(), 2 * last.x()};
    inside.texture_size = {2 * kPi * r_max, ProfileLength(inner)};
    parts.push_back(std::move(rim));
    if (!inside.mesh.triangles.empty()) parts.push_back(std::move(inside));
  }
  return parts;
}

std::string DescribeShape(const Shape& shape) {
  switch (shape.kind) {
    case Shape::Kind::kBox:
      return fmt::format("box {:.1f} x {:.1f} x {:.1f} cm", shape.box_size.x() * 100,
                         shape.box_size.y() * 100, shape.box_size.z() * 100);
    case Shape::Kind::kCylinder:
      return fmt::format("cylinder r {:.1f} cm, h {:.1f} cm", shape.radius * 100,
                         shape.height * 100);
    case Shape::Kind::kRevolution: {
      double lo = 0, hi = 0;
      if (!shape.profile.empty()) {
        lo = hi = shape.profile.front().y();
        for (const Eigen::Vector2d& p : shape.profile) {
          lo = std::min(lo, p.y());
          hi = std::max(hi, p.y());
        }
      }
      return fmt::format("revolution, {} profile points, {:.1f} cm tall{}", shape.profile.size(),
                         (hi - lo) * 100, shape.open_top ? ", open top" : "");
    }
    case Shape::Kind::kMesh:
      return fmt::format("mesh {} x {}", shape.mesh_file.filename().string(), shape.scale);
  }
  return "shape";
}

}  // namespace ecvgrasp
