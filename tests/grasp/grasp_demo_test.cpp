// SPDX-License-Identifier: MIT
// Grasp generation on the demo suite (scenes/demo), against the renderer's ground truth, not
// the visual representation: every EGA type appears, the standing box's s2EGA1 contacts lie
// on its true faces, and no kept grasp's pre-grasp hand penetrates the true geometry.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "core/edges/edge_branch.h"
#include "core/grasp/ega.h"
#include "core/hand/shapes.h"
#include "core/scene/scene_loader.h"
#include "core/texture/texture_branch.h"
#include "render/embree/stereo_renderer.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

const char* kDemoScenes[] = {"single_standing", "single_lying", "double_apart", "double_touching"};

struct DemoRun {
  Scene scene;
  StereoFrame frame;
  EdgeBranchResult edges;
  TextureBranchResult texture;
  GraspSet grasps;  // world frame
};

class GraspDemo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const HandModel hand = MakeSdh2();
    for (const char* name : kDemoScenes) {
      auto run = std::make_unique<DemoRun>();
      run->scene = LoadScene(testing::ScenesDir() / "demo" / (std::string(name) + ".json"));
      run->frame = RenderStereo(run->scene, RenderOptions{});
      run->edges = RunEdgeBranch(run->frame, EdgeBranchOptions{});
      run->texture = RunTextureBranch(run->frame, TextureBranchOptions{},
                                      {&run->edges.segments, &run->edges.contours});
      GraspInput in;
      in.segments = &run->edges.segments;
      in.contours = &run->edges.contours;
      in.contour_pairs = &run->edges.contour_pairs;
      in.texlets = &run->texture.texlets;
      in.surflings = &run->texture.surflings;
      in.surfaces = &run->texture.surfaces;
      in.table = &run->texture.table;
      run->grasps = GenerateGrasps(in, hand, GraspOptions{});
      TransformToWorld(run->grasps, *run->frame.rig.world_from_cam);
      runs_[name] = std::move(run);
    }
  }
  static void TearDownTestSuite() { runs_.clear(); }
  static const DemoRun& Run(const std::string& name) { return *runs_.at(name); }
  static std::map<std::string, std::unique_ptr<DemoRun>> runs_;
};
std::map<std::string, std::unique_ptr<DemoRun>> GraspDemo::runs_;

// Signed distance (m) from a world point to a box's true surface.
double BoxDistance(const SceneObject& o, const Vector3d& p_in_world) {
  const Vector3d p = o.world_from_object.inverse() * p_in_world;
  const Vector3d q = p.cwiseAbs() - o.shape.box_size / 2;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// The same for a box or a cylinder (axis along the object's z, centred); the demo suite has
// nothing else.
double TrueDistance(const SceneObject& o, const Vector3d& p_in_world) {
  if (o.shape.kind == Shape::Kind::kBox) return BoxDistance(o, p_in_world);
  const Vector3d p = o.world_from_object.inverse() * p_in_world;
  const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - o.shape.radius,
                          std::abs(p.z()) - o.shape.height / 2);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

double BoundingRadius(const SceneObject& o) {
  if (o.shape.kind == Shape::Kind::kBox) return o.shape.box_size.norm() / 2;
  return std::hypot(o.shape.radius, o.shape.height / 2);
}

// Deepest penetration (m, >= 0) of the hand at (world_from_hand, q) into the scene's true
// boxes and cylinders (sampling every collision shape's volume on a 1.5 mm grid) and into the
// table top
// (exact, the plane z = 0).
double TruePenetration(const Scene& scene, const HandModel& hand,
                       const Eigen::Isometry3d& world_from_hand, const JointVector& q) {
  double worst = 0;
  for (const PlacedShape& s : PlaceHandShapes(hand, world_from_hand, q)) {
    worst = std::max(worst, -LowestAbovePlane(s, Eigen::Vector4d(0, 0, 1, 0)));
    const CollisionShape& c = *s.shape;
    const Vector3d extent =
        c.kind == CollisionShape::Kind::kBox
            ? c.half_extents
            : Vector3d(c.radius, c.radius,
                       c.half_height + (c.kind == CollisionShape::Kind::kCapsule ? c.radius : 0.0));
    // Cheap rejection: the shape's bounding sphere against each box's.
    for (const SceneObject& o : scene.objects) {
      const double reach = s.bounding_radius + BoundingRadius(o);
      if ((s.world_from_shape.translation() - o.world_from_object.translation()).norm() > reach) {
        continue;
      }
      constexpr double step = 0.0015;
      for (double x = -extent.x(); x <= extent.x(); x += step) {
        for (double y = -extent.y(); y <= extent.y(); y += step) {
          for (double z = -extent.z(); z <= extent.z(); z += step) {
            const Vector3d p(x, y, z);
            if (SignedDistanceInShape(c, p) > 0) continue;
            worst = std::max(worst, -TrueDistance(o, s.world_from_shape * p));
          }
        }
      }
    }
  }
  return worst;
}

TEST_F(GraspDemo, EveryEgaTypeIsGeneratedAndCountsArePrinted) {
  std::map<EgaType, long> generated, kept;
  std::printf("%-16s %8s %8s %8s %8s %8s %8s | %5s %5s %5s | discarded vis/table, unreachable\n",
              "scene", "e2EGA1", "e2EGA2", "e2EGA3", "s2EGA1", "s3EGA1", "s2EGA3", "e2", "s2",
              "s3");
  for (const char* name : kDemoScenes) {
    const GraspSet& set = Run(name).grasps;
    long vis = 0, table = 0, unreachable = 0;
    std::printf("%-16s", name);
    for (EgaType t : kAllEgaTypes) {
      const EgaCounts& c = set.counts.at(t);
      generated[t] += c.generated;
      kept[t] += c.kept;
      vis += c.collision_visual;
      table += c.collision_table;
      unreachable += c.unreachable;
      std::printf(" %3ld/%-4ld", c.kept, c.generated);
    }
    auto family = [&](std::initializer_list<EgaType> types) {
      long n = 0;
      for (EgaType t : types) n += set.counts.at(t).kept;
      return n;
    };
    std::printf(" | %5ld %5ld %5ld | %ld/%ld, %ld\n",
                family({EgaType::kE2Ega1, EgaType::kE2Ega2, EgaType::kE2Ega3}),
                family({EgaType::kS2Ega1, EgaType::kS2Ega3}), family({EgaType::kS3Ega1}), vis,
                table, unreachable);
  }
  std::printf(
      "(kept/generated per type; families: kept e2, s2, s3 per scene; the paper: "
      "20-40 per family and scene)\n");
  for (EgaType t : kAllEgaTypes) {
    EXPECT_GT(generated[t], 0) << ToString(t) << " never generated on the demo suite";
    RecordProperty(std::string(ToString(t)) + "_kept", static_cast<int>(kept[t]));
  }
}

TEST_F(GraspDemo, StandingBoxS2Ega1ContactsLieOnOppositeTrueFaces) {
  const DemoRun& run = Run("single_standing");
  const SceneObject& box = run.scene.objects.at(0);
  ASSERT_EQ(box.shape.kind, Shape::Kind::kBox);
  const Eigen::Matrix3d r = box.world_from_object.linear();
  std::vector<const Grasp*> s2;
  for (const Grasp& g : run.grasps.grasps) {
    if (g.type == EgaType::kS2Ega1) s2.push_back(&g);
  }
  for (const auto& d : run.grasps.discarded) {
    if (d.first.type == EgaType::kS2Ega1) s2.push_back(&d.first);
  }
  ASSERT_FALSE(s2.empty()) << "no s2EGA1 on the standing box";
  for (const Grasp* g : s2) {
    ASSERT_EQ(g->contacts.size(), 2u);
    for (const GraspContact& c : g->contacts) {
      EXPECT_LT(std::abs(BoxDistance(box, c.point)), 0.01)
          << "grasp " << g->id << " contact " << c.point.transpose();
    }
    // The pushes oppose the outward normals of two opposite faces, each within 15 deg.
    double best = 1e9;
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        const Vector3d face = sign * r.col(axis);  // outward normal of one face
        const double a0 = std::acos(std::clamp(g->contacts[0].normal.dot(-face), -1.0, 1.0));
        const double a1 = std::acos(std::clamp(g->contacts[1].normal.dot(face), -1.0, 1.0));
        best = std::min(best, std::max(a0, a1));
      }
    }
    EXPECT_LT(best * kRadToDeg, 15.0) << *g;
  }
}

TEST_F(GraspDemo, NoKeptGraspPenetratesTheTrueGeometryByMoreThan5mm) {
  const HandModel hand = MakeSdh2();
  int checked = 0;
  double worst = 0;
  for (const char* name : kDemoScenes) {
    const DemoRun& run = Run(name);
    for (const SceneObject& o : run.scene.objects) {
      ASSERT_TRUE(o.shape.kind == Shape::Kind::kBox || o.shape.kind == Shape::Kind::kCylinder);
    }
    for (const Grasp& g : run.grasps.grasps) {
      if (!g.reachable) continue;  // kept and marked, never executed
      const double p = TruePenetration(run.scene, hand, g.frame_from_hand, g.preshape);
      worst = std::max(worst, p);
      ++checked;
      EXPECT_LE(p, 0.005) << name << " " << g;
    }
  }
  std::printf("%d kept reachable grasps, deepest pre-grasp penetration %.1f mm\n", checked,
              worst * 1000);
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace ecvgrasp
