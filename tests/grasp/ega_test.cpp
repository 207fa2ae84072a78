// SPDX-License-Identifier: MIT
// EGA generation on hand-built hierarchies whose grasps can be counted by hand: a rectangle
// of surflings, a ring, a strip one surfling wide, two parallel contours; and empty input.
#include "core/grasp/ega.h"

#include <gtest/gtest.h>

#include "core/hand/kinematics.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

// Surflings on an nx x ny grid of cells (cell_x by cell_y metres) in the plane z = depth of
// the camera frame, facing the camera; each surfling covers 90% of its cell, so contact
// regions of neighbouring cells do not touch. Boundary flags, outward directions and corners
// as BuildSurfaces would set them.
struct Hierarchy {
  std::vector<Surfling> surflings;
  std::vector<Surface> surfaces;
  std::vector<Contour> contours;
  std::vector<ContourPair> pairs;
  GraspInput Input() const {
    GraspInput in;
    in.surflings = &surflings;
    in.surfaces = &surfaces;
    in.contours = &contours;
    in.contour_pairs = &pairs;
    return in;
  }
};

void AddGridSurface(Hierarchy& h, int nx, int ny, double cell_x, double cell_y, double depth) {
  Surface surface;
  surface.id = SurfaceId(static_cast<int>(h.surfaces.size()));
  surface.normal = Vector3d(0, 0, -1);
  Vector3d sum = Vector3d::Zero();
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      Surfling s;
      s.id = SurflingId(static_cast<int>(h.surflings.size()));
      s.centre = Vector3d((i + 0.5) * cell_x, (j + 0.5) * cell_y, depth);
      s.normal = Vector3d(0, 0, -1);
      s.major_axis = Vector3d(1, 0, 0);
      s.length = 0.9 * cell_x;
      s.width = 0.9 * cell_y;
      s.confidence = 0.8;
      s.surface = surface.id;
      Vector3d out = Vector3d::Zero();
      double half = 0;
      if (i == 0) out.x() -= 1, half = cell_x / 2;
      if (i == nx - 1) out.x() += 1, half = cell_x / 2;
      if (j == 0) out.y() -= 1, half = cell_y / 2;
      if (j == ny - 1) out.y() += 1, half = cell_y / 2;
      s.boundary = !out.isZero();
      s.corner = s.boundary && out.x() != 0 && out.y() != 0;
      if (s.boundary) {
        s.boundary_direction = out.normalized();
        s.boundary_point = s.centre + half * s.boundary_direction;
        surface.boundary_surflings.push_back(s.id);
      }
      surface.surflings.push_back(s.id);
      sum += s.centre;
      h.surflings.push_back(s);
    }
  }
  surface.centroid = sum / static_cast<double>(surface.surflings.size());
  surface.texlet_count = 7 * static_cast<int>(surface.surflings.size());
  h.surfaces.push_back(surface);
}

// Two 8 cm contours 6 cm apart along x in the plane z = 0.6 (the top edges of a box), paired.
Hierarchy TwoParallelContours() {
  Hierarchy h;
  for (int k = 0; k < 2; ++k) {
    Contour c;
    c.id = ContourId{k};
    c.centre = Vector3d(0.06 * k, 0, 0.6);
    c.direction = Vector3d(0, 1, 0);
    c.length = 0.08;
    c.confidence = 0.9;
    h.contours.push_back(c);
  }
  ContourPair p;
  p.a = ContourId{0};
  p.b = ContourId{1};
  p.normal = Vector3d(0, 0, -1);
  h.pairs.push_back(p);
  return h;
}

GraspOptions NoCollisions() {
  GraspOptions o;
  o.check_collisions = false;
  return o;
}

int Count(const GraspSet& s, EgaType t) {
  int n = 0;
  for (const Grasp& g : s.grasps) n += g.type == t;
  return n;
}

TEST(SurfaceEgas, RectangleCountsFollowFromItsGeometry) {
  // A 6 x 9 cm top face, 1.5 cm cells: 4 x 6 surflings, 16 on the boundary, 4 of them corners.
  // Contacts: 4 on each long side (x = 0 and x = 6 cm), 2 on each short side: 12.
  Hierarchy h;
  AddGridSurface(h, 4, 6, 0.015, 0.015, 0.6);
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), NoCollisions());
  const EgaCounts& s2 = set.counts.at(EgaType::kS2Ega1);
  EXPECT_EQ(s2.candidates, 66);  // C(12, 2)
  // Closer than 2 cm: neighbours on one side, 1.5 cm apart: 3 + 3 + 1 + 1.
  EXPECT_EQ(s2.span, 8);
  // Opposite sides pass friction (exactly antiparallel, facing); of those only the aligned
  // ones overlap (regions are 1.35 cm long, offsets multiples of 1.5 cm): 4 + 2 kept,
  // 12 + 2 rejected by region; every other pair (same side, adjacent sides) fails friction.
  EXPECT_EQ(s2.region, 14);
  EXPECT_EQ(s2.friction, 66 - 8 - 14 - 6);
  EXPECT_EQ(Count(set, EgaType::kS2Ega1), 6);
  // Axis-aligned normals can never strictly positively span the plane (three of four
  // directions leave a 180 deg gap), so no triplet survives.
  const EgaCounts& s3 = set.counts.at(EgaType::kS3Ega1);
  EXPECT_EQ(s3.candidates, 220);  // C(12, 3)
  EXPECT_EQ(Count(set, EgaType::kS3Ega1), 0);
  EXPECT_EQ(s3.span + s3.spanning, 220);
  // One side pinch per contact.
  EXPECT_EQ(Count(set, EgaType::kS2Ega3), 12);
  for (const Grasp& g : set.grasps) {
    EXPECT_TRUE(g.reachable) << g;
    if (g.type == EgaType::kS2Ega1) {
      // Encompassing: approach into the surface (away from the camera), contacts pushing
      // towards each other across it.
      EXPECT_LT((g.approach - Vector3d(0, 0, 1)).norm(), 1e-9);
      EXPECT_LT((g.contacts[0].normal + g.contacts[1].normal).norm(), 1e-9);
      EXPECT_NEAR(g.quality.normal_agreement, 1, 1e-12);
      EXPECT_EQ(g.source.surface, SurfaceId(0));
    }
    if (g.type == EgaType::kS2Ega3) {
      // Side pinch: approach in the plane, towards the inside; fingers above and below.
      EXPECT_NEAR(g.approach.z(), 0, 1e-9);
      EXPECT_LT((g.contacts[0].normal - Vector3d(0, 0, 1)).norm(), 1e-9);  // above, pushing down
      EXPECT_NEAR((g.contacts[0].point - g.contacts[1].point).norm(), 0.01, 1e-12);
    }
  }
  EXPECT_TRUE(set.notes.empty() || set.notes[0].find("contour") != std::string::npos);
}

TEST(SurfaceEgas, RingOfContactsGivesTheTrianglesThatContainItsCentre) {
  // Eight boundary surflings on a 3 cm circle, pushing towards its centre. A triplet of
  // points on a circle positively spans and its cones meet exactly when its triangle holds
  // the centre strictly: C(8,3) - 8 x C(4,2) = 56 - 48 = 8 triangles (those with a diameter
  // as a side are on the boundary and fail).
  Hierarchy h;
  Surface surface;
  surface.id = SurfaceId(0);
  surface.normal = Vector3d(0, 0, -1);
  surface.centroid = Vector3d(0, 0, 0.6);
  for (int k = 0; k < 8; ++k) {
    const double a = 2 * kPi * k / 8;
    const Vector3d dir(std::cos(a), std::sin(a), 0);
    Surfling s;
    s.id = SurflingId(k);
    s.centre = surface.centroid + 0.025 * dir;
    s.normal = Vector3d(0, 0, -1);
    s.major_axis = Vector3d(0, 0, -1).cross(dir);
    s.length = 0.01;
    s.width = 0.01;
    s.surface = surface.id;
    s.boundary = true;
    s.boundary_direction = dir;
    s.boundary_point = surface.centroid + 0.03 * dir;
    surface.surflings.push_back(s.id);
    surface.boundary_surflings.push_back(s.id);
    h.surflings.push_back(s);
  }
  h.surfaces.push_back(surface);
  GraspOptions o = NoCollisions();
  o.contacts.strips = false;
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), o);
  EXPECT_EQ(set.counts.at(EgaType::kS3Ega1).candidates, 56);
  EXPECT_EQ(Count(set, EgaType::kS3Ega1), 8);
  // Pairs: only the 4 diametrically opposite ones oppose within beta = 26.6 deg (the next
  // nearest are 45 deg off).
  EXPECT_EQ(Count(set, EgaType::kS2Ega1), 4);
  const HandModel hand = MakeSdh2();
  for (const Grasp& g : set.grasps) {
    if (g.type != EgaType::kS3Ega1) continue;
    EXPECT_EQ(g.fingers, 3);
    EXPECT_TRUE(g.reachable) << g;
    std::vector<int> fingers;
    for (const GraspContact& c : g.contacts) fingers.push_back(c.finger);
    std::sort(fingers.begin(), fingers.end());
    EXPECT_EQ(fingers, (std::vector<int>{1, 2, 3}));
    EXPECT_TRUE(hand.WithinLimits(g.preshape));
  }
}

// A strip one surfling wide: 6 surflings of 3 x 1.5 cm in a column along y, each on the
// boundary of both long sides; BuildSurfaces gives each one direction, -x here.
void AddStrip(Hierarchy& h) {
  Surface surface;
  surface.id = SurfaceId(0);
  surface.normal = Vector3d(0, 0, -1);
  surface.centroid = Vector3d(0.015, 0.045, 0.6);
  for (int j = 0; j < 6; ++j) {
    Surfling s;
    s.id = SurflingId(j);
    s.centre = Vector3d(0.015, (j + 0.5) * 0.015, 0.6);
    s.normal = Vector3d(0, 0, -1);
    s.major_axis = Vector3d(1, 0, 0);
    s.length = 0.027;
    s.width = 0.0135;
    s.surface = surface.id;
    s.boundary = true;
    s.boundary_direction = Vector3d(-1, 0, 0);
    s.boundary_point = s.centre - Vector3d(0.015, 0, 0);
    surface.surflings.push_back(s.id);
    surface.boundary_surflings.push_back(s.id);
    h.surflings.push_back(s);
  }
  h.surfaces.push_back(surface);
}

TEST(SurfaceEgas, AStripOneSurflingWideGivesContactsOnBothSides) {
  // No surfling of the strip has a same-surface neighbour inwards (+x), so each gets a
  // far-side contact at x = 3 cm pushing -x.
  Hierarchy h;
  AddStrip(h);
  const SurfaceContacts sc =
      ExtractSurfaceContacts(h.surfaces[0], h.surflings, SurfaceContactOptions{});
  ASSERT_EQ(sc.contacts.size(), 12u);  // 6 near-side + 6 far-side
  int far = 0;
  for (const SurfaceContact& c : sc.contacts) {
    if (!c.far_side) {
      EXPECT_NEAR(c.point.x(), 0.0, 1e-12);
      EXPECT_LT((c.normal - Vector3d(1, 0, 0)).norm(), 1e-12);
    } else {
      ++far;
      EXPECT_NEAR(c.point.x(), 0.03, 1e-12);
      EXPECT_LT((c.normal - Vector3d(-1, 0, 0)).norm(), 1e-12);
    }
  }
  EXPECT_EQ(far, 6);
  // Each near-side contact faces its own far side 3 cm away: 6 s2EGA1 across the strip.
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), NoCollisions());
  EXPECT_EQ(Count(set, EgaType::kS2Ega1), 6);
  SurfaceContactOptions no_strips;
  no_strips.strips = false;
  EXPECT_EQ(ExtractSurfaceContacts(h.surfaces[0], h.surflings, no_strips).contacts.size(), 6u);
}

TEST(SurfaceEgas, TableSurfacesGiveNothingAndAreCounted) {
  Hierarchy h;
  AddGridSurface(h, 4, 6, 0.015, 0.015, 0.6);
  h.surfaces[0].is_table = true;
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), NoCollisions());
  EXPECT_TRUE(set.grasps.empty());
  EXPECT_EQ(set.counts.at(EgaType::kS2Ega1).table, 1);
  EXPECT_EQ(set.counts.at(EgaType::kS2Ega1).candidates, 0);
}

TEST(EdgeEgas, TwoParallelContoursGiveOneEncompassingAndTwoOfEachPinch) {
  // Two 8 cm contours 6 cm apart along x in the plane z = 0.6 (the top edges of a box).
  Hierarchy h = TwoParallelContours();
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), NoCollisions());
  ASSERT_EQ(Count(set, EgaType::kE2Ega1), 1);
  EXPECT_EQ(Count(set, EgaType::kE2Ega2), 2);
  EXPECT_EQ(Count(set, EgaType::kE2Ega3), 2);
  for (const Grasp& g : set.grasps) {
    EXPECT_TRUE(g.reachable) << g;
    EXPECT_EQ(g.source.contour_pair, 0);
    if (g.type == EgaType::kE2Ega1) {
      // Contacts at the contour centres, pushing towards each other along x.
      EXPECT_LT((g.contacts[0].point - h.contours[0].centre).norm(), 1e-12);
      EXPECT_LT((g.contacts[0].normal - Vector3d(1, 0, 0)).norm(), 1e-12);
      EXPECT_LT((g.contacts[1].normal - Vector3d(-1, 0, 0)).norm(), 1e-12);
      EXPECT_LT((g.approach - Vector3d(0, 0, 1)).norm(), 1e-12);
      EXPECT_NEAR(g.quality.span, 0.06, 1e-12);
    } else if (g.type == EgaType::kE2Ega3) {
      // Side pinch: approach along the in-surface normal of the edge, into the surface.
      const Vector3d edge = h.contours[g.source.contours[0].value].centre;
      const Vector3d inward = edge.x() < 0.03 ? Vector3d(1, 0, 0) : Vector3d(-1, 0, 0);
      EXPECT_LT((g.approach - inward).norm(), 1e-12);
      // The hand's closing direction (x) is along the surface normal.
      EXPECT_NEAR(std::abs(g.frame_from_hand.linear().col(0).z()), 1, 1e-9);
    }
  }
  // A table pair gives nothing, counted once per edge type.
  h.pairs[0].on_table = true;
  const GraspSet table = GenerateGrasps(h.Input(), MakeSdh2(), NoCollisions());
  EXPECT_TRUE(table.grasps.empty());
  EXPECT_EQ(table.counts.at(EgaType::kE2Ega1).table, 1);
}

TEST(Egas, EmptyHierarchyGivesNoGraspsAndSaysWhy) {
  Hierarchy h;
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), GraspOptions{});
  EXPECT_TRUE(set.grasps.empty());
  ASSERT_EQ(set.notes.size(), 2u);
  EXPECT_EQ(set.notes[0], "no contour pairs: no edge grasps");
  EXPECT_EQ(set.notes[1], "no surfaces: no surface grasps");
  EXPECT_EQ(set.skipped_no_contour_pairs, 1);
  EXPECT_EQ(set.skipped_no_surfaces, 1);
  EXPECT_EQ(set.counts.size(), 6u);
  for (const auto& [type, c] : set.counts) EXPECT_EQ(c, EgaCounts{}) << ToString(type);
  GraspInput nothing;  // null pointers: the same
  const GraspSet none = GenerateGrasps(nothing, MakeSdh2(), GraspOptions{});
  EXPECT_TRUE(none.grasps.empty());
  EXPECT_EQ(none.notes.size(), 2u);
  EXPECT_EQ(none.skipped_no_contour_pairs + none.skipped_no_surfaces, 2);
}

TEST(Egas, AHierarchyWithoutContoursOrWithoutSurfacesSkipsThatFamilyAndCountsWhy) {
  // Surfaces only (the 4 x 6 rectangle of SurfaceEgas): surface grasps, no edge grasps.
  Hierarchy surfaces_only;
  AddGridSurface(surfaces_only, 4, 6, 0.015, 0.015, 0.6);
  const GraspSet s = GenerateGrasps(surfaces_only.Input(), MakeSdh2(), NoCollisions());
  EXPECT_FALSE(s.grasps.empty());
  for (const Grasp& g : s.grasps) EXPECT_EQ(ToString(g.type)[0], 's') << g;
  EXPECT_EQ(s.skipped_no_contour_pairs, 1);
  EXPECT_EQ(s.skipped_no_surfaces, 0);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_EQ(s.notes[0], "no contour pairs: no edge grasps");
  // Contours without a single pair are no contour pairs either.
  Contour lone;
  lone.id = ContourId{0};
  lone.direction = Vector3d(0, 1, 0);
  lone.length = 0.08;
  surfaces_only.contours.push_back(lone);
  EXPECT_EQ(
      GenerateGrasps(surfaces_only.Input(), MakeSdh2(), NoCollisions()).skipped_no_contour_pairs,
      1);

  // Contour pairs only: edge grasps, no surface grasps.
  const Hierarchy contours_only = TwoParallelContours();
  const GraspSet e = GenerateGrasps(contours_only.Input(), MakeSdh2(), NoCollisions());
  EXPECT_EQ(e.grasps.size(), 5u);  // 1 e2EGA1, 2 e2EGA2, 2 e2EGA3 (see EdgeEgas above)
  for (const Grasp& g : e.grasps) EXPECT_EQ(ToString(g.type)[0], 'e') << g;
  EXPECT_EQ(e.skipped_no_contour_pairs, 0);
  EXPECT_EQ(e.skipped_no_surfaces, 1);
  ASSERT_EQ(e.notes.size(), 1u);
  EXPECT_EQ(e.notes[0], "no surfaces: no surface grasps");
}

TEST(Egas, UnreachableGraspsAreKeptAndMarked) {
  // Two 40 cm apart contours: within max_span raised to 0.45, beyond the hand.
  Hierarchy h;
  for (int k = 0; k < 2; ++k) {
    Contour c;
    c.id = ContourId{k};
    c.centre = Vector3d(0.4 * k, 0, 0.6);
    c.direction = Vector3d(0, 1, 0);
    c.length = 0.08;
    h.contours.push_back(c);
  }
  ContourPair p;
  p.a = ContourId{0};
  p.b = ContourId{1};
  p.normal = Vector3d(0, 0, -1);
  h.pairs.push_back(p);
  GraspOptions o = NoCollisions();
  o.max_span = 0.45;
  const GraspSet set = GenerateGrasps(h.Input(), MakeSdh2(), o);
  ASSERT_EQ(Count(set, EgaType::kE2Ega1), 1);
  const EgaCounts& c = set.counts.at(EgaType::kE2Ega1);
  EXPECT_EQ(c.unreachable, 1);
  EXPECT_EQ(c.kept, 1);
  for (const Grasp& g : set.grasps) {
    if (g.type == EgaType::kE2Ega1) {
      EXPECT_FALSE(g.reachable);
    }
  }
}

}  // namespace
}  // namespace ecvgrasp

namespace ecvgrasp {
namespace {

TEST(SurfaceContacts, NormalsFollowTheBoundaryLineNotASurflingsTiltedDirection) {
  // The 6 x 9 cm rectangle with every boundary direction of the x = 0 side turned 20 deg in
  // the plane (what a few noisy texlets do): the 4 contacts there lie on the line x = 0, so
  // their refined normals are +x again (to rounding); unrefined they keep the 20 deg error.
  Hierarchy h;
  AddGridSurface(h, 4, 6, 0.015, 0.015, 0.6);
  const Eigen::AngleAxisd turn(20 * kDegToRad, Vector3d(0, 0, -1));
  for (Surfling& s : h.surflings) {
    if (s.boundary && !s.corner && s.boundary_direction.x() < -0.5) {
      s.boundary_direction = turn * s.boundary_direction;
    }
  }
  SurfaceContactOptions raw;
  raw.refine_normals = false;
  int left = 0;
  for (const SurfaceContact& c :
       ExtractSurfaceContacts(h.surfaces[0], h.surflings, SurfaceContactOptions{}).contacts) {
    if (c.point.x() > 0.001) continue;
    ++left;
    EXPECT_LT(std::acos(std::min(1.0, c.normal.dot(Vector3d(1, 0, 0)))) * kRadToDeg, 1e-6);
  }
  EXPECT_EQ(left, 4);
  for (const SurfaceContact& c : ExtractSurfaceContacts(h.surfaces[0], h.surflings, raw).contacts) {
    if (c.point.x() > 0.001) continue;
    EXPECT_NEAR(std::acos(c.normal.dot(Vector3d(1, 0, 0))) * kRadToDeg, 20, 1e-6);
  }
}

}  // namespace
}  // namespace ecvgrasp
