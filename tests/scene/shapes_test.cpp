// SPDX-License-Identifier: MIT
// Tessellations against the exact shapes: extents, radii, unit outward normals, winding, and
// the enclosed volume (a closed, consistently outward-wound mesh has the solid's volume).
#include "core/scene/shapes.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ecvgrasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Signed volume enclosed by all parts (divergence theorem); positive when wound outward.
double SignedVolume(const std::vector<ShapePart>& parts) {
  double v = 0;
  for (const ShapePart& p : parts) {
    for (const Eigen::Vector3i& t : p.mesh.triangles) {
      const Eigen::Vector3d a = p.mesh.vertices[t[0]].cast<double>();
      const Eigen::Vector3d b = p.mesh.vertices[t[1]].cast<double>();
      const Eigen::Vector3d c = p.mesh.vertices[t[2]].cast<double>();
      v += a.dot(b.cross(c)) / 6.0;
    }
  }
  return v;
}

// Every vertex normal is unit and agrees with the winding of the triangles that use it.
void ExpectConsistentNormals(const std::vector<ShapePart>& parts) {
  for (const ShapePart& p : parts) {
    ASSERT_EQ(p.mesh.normals.size(), p.mesh.vertices.size()) << p.name;
    ASSERT_EQ(p.mesh.uvs.size(), p.mesh.vertices.size()) << p.name;
    for (const Eigen::Vector3f& n : p.mesh.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f) << p.name;
    for (const Eigen::Vector3i& t : p.mesh.triangles) {
      const Eigen::Vector3f a = p.mesh.vertices[t[0]], b = p.mesh.vertices[t[1]],
                            c = p.mesh.vertices[t[2]];
      const Eigen::Vector3f face = (b - a).cross(c - a);
      ASSERT_GT(face.norm(), 0.0f) << p.name << ": degenerate triangle";
      for (int k = 0; k < 3; ++k) {
        EXPECT_GT(face.normalized().dot(p.mesh.normals[t[k]]), 0.5f) << p.name;
      }
    }
  }
}

// Area of a regular n-gon inscribed in a circle of radius 1, over pi.
double PolygonFactor(int n) { return n / 2.0 * std::sin(2 * kPi / n) / kPi; }

// Volume of the solid of revolution of a profile, with the n-gon cross-section.
double RevolutionVolume(const std::vector<Eigen::Vector2d>& profile, int n) {
  double v = 0;
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const double r0 = profile[i].x(), r1 = profile[i + 1].x();
    const double h = profile[i + 1].y() - profile[i].y();
    v += kPi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
  }
  return v * PolygonFactor(n);
}

TEST(BoxTessellation, MatchesExactBox) {
  const Eigen::Vector3d size(0.09, 0.06, 0.14);
  const std::vector<ShapePart> parts = TessellateBox(size);
  ASSERT_EQ(parts.size(), 6u);
  size_t vertices = 0;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const ShapePart& p : parts) {
    vertices += p.mesh.vertices.size();
    EXPECT_EQ(p.mesh.triangles.size(), 2u);
    for (const Eigen::Vector3f& v : p.mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
      // Flat outward normal: the vertex lies on the face plane n.x = half extent.
      const Eigen::Vector3f n = p.mesh.normals.front();
      EXPECT_NEAR(n.dot(v), std::abs(n.cast<double>().dot(size / 2)), 1e-7);
    }
  }
  EXPECT_EQ(vertices, 24u);
  EXPECT_TRUE(hi.cast<double>().isApprox(size / 2, 1e-7));
  EXPECT_TRUE(lo.cast<double>().isApprox(-size / 2, 1e-7));
  ExpectConsistentNormals(parts);
  EXPECT_NEAR(SignedVolume(parts), size.prod(), 1e-9);
}

TEST(BoxTessellation, SideLabelsReadUpright) {
  const Eigen::Vector3d size(0.09, 0.06, 0.14);
  for (const ShapePart& p : TessellateBox(size)) {
    const Eigen::Vector3f n = p.mesh.normals.front();
    if (std::abs(n.z()) > 0.5f) continue;  // top and bottom
    // Texture top row (v = 0) at the top of the face, u running to the viewer's right:
    // right x up = outward normal.
    Eigen::Vector3f u0 = Eigen::Vector3f::Zero(), u1 = Eigen::Vector3f::Zero();
    for (size_t i = 0; i < p.mesh.vertices.size(); ++i) {
      const Eigen::Vector3f& v = p.mesh.vertices[i];
      EXPECT_EQ(p.mesh.uvs[i].y() == 0.0f, v.z() > 0) << p.name;
      if (p.mesh.uvs[i].y() == 0.0f) (p.mesh.uvs[i].x() == 0.0f ? u0 : u1) = v;
    }
    const Eigen::Vector3f right = (u1 - u0).normalized();
    EXPECT_TRUE(right.cross(Eigen::Vector3f::UnitZ()).isApprox(n, 1e-6f)) << p.name;
    EXPECT_NEAR(p.texture_size.y(), size.z(), 1e-12) << p.name;
  }
}

TEST(CylinderTessellation, VerticesOnRadiusAndVolume) {
  const double r = 0.033, h = 0.12;
  const int n = 96;
  const std::vector<ShapePart> parts = TessellateCylinder(r, h, n);
  ASSERT_EQ(parts.size(), 3u);  // side, bottom, top
  for (const ShapePart& p : parts) {
    for (size_t i = 0; i < p.mesh.vertices.size(); ++i) {
      const Eigen::Vector3f& v = p.mesh.vertices[i];
      const double radial = std::hypot(v.x(), v.y());
      if (p.name == "side") {
        EXPECT_NEAR(radial, r, 1e-7);
        // Smooth radial normals.
        EXPECT_NEAR(p.mesh.normals[i].x() * r, v.x(), 1e-6);
        EXPECT_NEAR(p.mesh.normals[i].y() * r, v.y(), 1e-6);
      } else {
        EXPECT_TRUE(radial < 1e-9 || std::abs(radial - r) < 1e-7);
      }
      EXPECT_NEAR(std::abs(v.z()), h / 2, 1e-7);
    }
  }
  ExpectConsistentNormals(parts);
  EXPECT_NEAR(SignedVolume(parts), kPi * r * r * h * PolygonFactor(n), 1e-9);
  EXPECT_EQ(parts[0].texture_size.x(), 2 * kPi * r);
}

TEST(RevolutionTessellation, BottleIsClosedAndOnProfile) {
  const std::vector<Eigen::Vector2d> profile = {{0.0, 0.0},     {0.036, 0.0},   {0.037, 0.01},
                                                {0.037, 0.15},  {0.03, 0.175},  {0.016, 0.2},
                                                {0.014, 0.225}, {0.015, 0.245}, {0.0, 0.245}};
  const int n = 64;
  const std::vector<ShapePart> parts = TessellateRevolution(profile, n, false, 0);
  ASSERT_EQ(parts.size(), 1u);  // both ends close on the axis: no caps needed
  ExpectConsistentNormals(parts);
  EXPECT_NEAR(SignedVolume(parts), RevolutionVolume(profile, n), 1e-9);
  for (const Eigen::Vector3f& v : parts[0].mesh.vertices) {
    const double radial = std::hypot(v.x(), v.y());
    bool on_profile = false;
    for (const Eigen::Vector2d& p : profile) {
      on_profile =
          on_profile || (std::abs(radial - p.x()) < 1e-6 && std::abs(v.z() - p.y()) < 1e-6);
    }
    EXPECT_TRUE(on_profile) << radial << " " << v.z();
  }
}

TEST(RevolutionTessellation, SmoothNormalsExceptAtCreases) {
  // A gentle bend (10 degrees) is smoothed, a right angle is kept sharp.
  const double t = std::tan(10 * kPi / 180) * 0.05;
  const std::vector<Eigen::Vector2d> profile = {{0.03, 0.0}, {0.03, 0.05}, {0.03 - t, 0.10}};
  const std::vector<ShapePart> parts = TessellateRevolution(profile, 32, false, 0);
  const ShapePart& side = parts[0];
  // Vertices at the smooth joint z = 0.05 carry the average normal (5 degrees up from radial).
  for (size_t i = 0; i < side.mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& n = side.mesh.normals[i];
    const float z = side.mesh.vertices[i].z();
    if (std::abs(z - 0.05f) < 1e-6f) {
      EXPECT_NEAR(std::asin(n.z()), 5 * kPi / 180, 1e-4);
    }
    if (std::abs(z) < 1e-6f) {
      EXPECT_NEAR(n.z(), 0.0f, 1e-6f);  // the bottom crease stays sharp
    }
  }
}

TEST(RevolutionTessellation, OpenCupWithWallEnclosesItsMaterial) {
  const std::vector<Eigen::Vector2d> outer = {{0.0, 0.0}, {0.028, 0.0}, {0.04, 0.095}};
  const double wall = 0.003;
  const int n = 96;
  const std::vector<ShapePart> parts = TessellateRevolution(outer, n, true, wall);
  ExpectConsistentNormals(parts);
  // Inner cavity: the outer profile moved in by `wall`, from the floor at z = wall up.
  const double slope = (0.04 - 0.028) / 0.095;
  const std::vector<Eigen::Vector2d> cavity = {
      {0.0, wall}, {0.028 + slope * wall - wall, wall}, {0.04 - wall, 0.095}};
  const double expected = RevolutionVolume(outer, n) - RevolutionVolume(cavity, n);
  EXPECT_NEAR(SignedVolume(parts), expected, 1e-9);
  bool has_inside = false;
  for (const ShapePart& p : parts) has_inside = has_inside || p.name == "inside";
  EXPECT_TRUE(has_inside);
}

}  // namespace
}  // namespace ecvgrasp
