// SPDX-License-Identifier: MIT
// The simulator's collision geometry follows the true shapes: volumes and centres of mass
// against closed-form values, convex pieces that cover the solid and nothing outside it.
#include "core/sim/collision_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scene/scene_loader.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

SceneObject Revolution(std::vector<Eigen::Vector2d> profile, bool open_top = false,
                       double wall = 0) {
  SceneObject o;
  o.name = "test";
  o.shape.kind = Shape::Kind::kRevolution;
  o.shape.profile = std::move(profile);
  o.shape.open_top = open_top;
  o.shape.wall = wall;
  return o;
}

// Area of a regular n-gon of circumradius r over the circle's area.
double PolygonFraction(int n) { return n * std::sin(2 * M_PI / n) / (2 * M_PI); }

TEST(ConvexHullMass, UnitCubeAboutItsCorner) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // interior points do not count
  const HullMass m = ConvexHullMass(pts);
  EXPECT_NEAR(m.volume, 1.0, 1e-12);
  EXPECT_NEAR((m.centroid - Eigen::Vector3d(0.5, 0.5, 0.5)).norm(), 0, 1e-12);
  // integral of x^2 over the unit cube = 1/3, of x y = 1/4.
  EXPECT_NEAR(m.second_moment(0, 0), 1.0 / 3, 1e-12);
  EXPECT_NEAR(m.second_moment(0, 1), 1.0 / 4, 1e-12);
  EXPECT_EQ(ConvexHullVertices(pts).size(), 8u);
}

TEST(CollisionGeometry, BoxAndCylinderAreExactPrimitives) {
  SceneObject box;
  box.shape.kind = Shape::Kind::kBox;
  box.shape.box_size = {0.06, 0.1, 0.2};
  const CollisionGeometry b = MakeCollisionGeometry(box);
  EXPECT_EQ(b.kind, CollisionGeometry::Kind::kBox);
  EXPECT_NEAR(b.mass.volume, 0.06 * 0.1 * 0.2, 1e-15);
  EXPECT_NEAR(b.mass.unit_inertia.z(), (0.06 * 0.06 + 0.1 * 0.1) / 12, 1e-15);

  SceneObject can;
  can.shape.kind = Shape::Kind::kCylinder;
  can.shape.radius = 0.033;
  can.shape.height = 0.12;
  const CollisionGeometry c = MakeCollisionGeometry(can);
  EXPECT_EQ(c.kind, CollisionGeometry::Kind::kCylinder);
  EXPECT_NEAR(c.mass.volume, M_PI * 0.033 * 0.033 * 0.12, 1e-15);
}

TEST(CollisionGeometry, FrustumProfileMatchesTheClosedFormVolume) {
  // A cone frustum r 0.04 -> 0.02 over 0.1 m: V = pi h (R^2 + R r + r^2) / 3, times the
  // polygon's area fraction (the pieces are 32-gons inscribed in the circles).
  const int n = 32;
  CollisionGeometryOptions options;
  options.round_segments = n;
  const CollisionGeometry g =
      MakeCollisionGeometry(Revolution({{0, 0}, {0.04, 0}, {0.02, 0.1}, {0, 0.1}}), options);
  ASSERT_EQ(g.kind, CollisionGeometry::Kind::kConvexPieces);
  EXPECT_EQ(g.pieces.size(), 1u);  // the two flat caps add no slab
  const double exact = M_PI * 0.1 * (0.04 * 0.04 + 0.04 * 0.02 + 0.02 * 0.02) / 3;
  EXPECT_NEAR(g.mass.volume, exact * PolygonFraction(n), 1e-9);
  // Centroid of a frustum on the axis: h (R^2 + 2Rr + 3r^2) / (4 (R^2 + Rr + r^2)).
  const double zc = 0.1 * (0.0016 + 2 * 0.0008 + 3 * 0.0004) / (4 * (0.0016 + 0.0008 + 0.0004));
  EXPECT_NEAR(g.mass.centre_of_mass.z(), zc, 1e-9);
  EXPECT_NEAR(g.mass.centre_of_mass.head<2>().norm(), 0, 1e-12);
  EXPECT_TRUE(g.mass.object_from_principal.isIdentity(1e-12));
}

TEST(CollisionGeometry, OpenCupIsHollowWithAFloor) {
  // Straight cup: outer radius 0.04, height 0.1, wall 0.003: volume = floor disc + wall ring.
  const int n = 64;
  CollisionGeometryOptions options;
  options.round_segments = n;
  const double r = 0.04, h = 0.1, w = 0.003;
  const CollisionGeometry g =
      MakeCollisionGeometry(Revolution({{0, 0}, {r, 0}, {r, h}}, true, w), options);
  const double exact =
      (M_PI * r * r * w + M_PI * (r * r - (r - w) * (r - w)) * (h - w)) * PolygonFraction(n);
  EXPECT_NEAR(g.mass.volume, exact, exact * 1e-3);
  EXPECT_EQ(g.pieces.size(), 1u + n);  // floor slab + n wedges
  // Its centre of mass sits far below the middle of a solid's (0.05): the floor weighs in.
  EXPECT_LT(g.mass.centre_of_mass.z(), 0.05);
  EXPECT_GT(g.mass.centre_of_mass.z(), 0.03);
}

TEST(CollisionGeometry, EveryLibraryObjectGetsAVolumeNearItsTessellation) {
  // The mesh carton and the revolution solids: the physical volume agrees with the rendered
  // shape's enclosed volume (divergence theorem over the triangles) within 3%.
  SceneLoadOptions load;
  load.texels_per_metre = 50;
  for (const char* name : {"bottle", "tub", "carton", "can", "saltbox"}) {
    const SceneObject o =
        LoadObjectModel(testing::ScenesDir() / "objects" / (std::string(name) + ".json"), load);
    const CollisionGeometry g = MakeCollisionGeometry(o);
    double rendered = 0;
    for (const MeshPart& part : o.parts) {
      for (const Eigen::Vector3i& t : part.mesh.triangles) {
        const Eigen::Vector3d a = part.mesh.vertices[t[0]].cast<double>();
        const Eigen::Vector3d b = part.mesh.vertices[t[1]].cast<double>();
        const Eigen::Vector3d c = part.mesh.vertices[t[2]].cast<double>();
        rendered += a.dot(b.cross(c)) / 6;
      }
    }
    EXPECT_NEAR(g.mass.volume, rendered, 0.03 * rendered) << name << ": " << g;
  }
}

}  // namespace
}  // namespace ecvgrasp
