// SPDX-License-Identifier: MIT
// Physics sanity of the scene model: objects placed on the table stay where the scene puts
// them (within 1 mm over 2 s), standing and lying, alone and touching; a dropped box falls
// as gravity says; the same world stepped twice gives identical poses.
#include "core/sim/scene_physics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scene/scene_loader.h"
#include "core/sim/bullet_world.h"
#include "core/sim/scene_bodies.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using internal::BulletWorld;
using internal::SceneBodies;

SceneLoadOptions FastLoad() {
  SceneLoadOptions o;
  o.texels_per_metre = 50;  // textures play no part in physics
  return o;
}

// Largest displacement (m) of any point of the object's bounding sphere between two poses:
// translation plus rotation angle times the radius.
double PointDrift(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double radius) {
  const double angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return (a.translation() - b.translation()).norm() + angle * radius;
}

double BoundingRadius(const SceneObject& o) {
  double r = 0;
  for (const MeshPart& p : o.parts) {
    for (const Eigen::Vector3f& v : p.mesh.vertices) r = std::max(r, double(v.norm()));
  }
  return r;
}

// Steps `seconds` and returns the largest drift of any object over every step.
std::vector<double> MaxDrifts(const Scene& scene, double seconds) {
  SimOptions options;
  const SimSceneModel model = MakeSimSceneModel(scene, options);
  BulletWorld world(options);
  const SceneBodies bodies = internal::AddSceneBodies(world, model);
  std::vector<double> drift(scene.objects.size(), 0);
  const long steps = std::lround(seconds / options.time_step);
  for (long s = 0; s < steps; ++s) {
    world.Step();
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      drift[i] = std::max(drift[i],
                          PointDrift(scene.objects[i].world_from_object, bodies.WorldFromObject(i),
                                     BoundingRadius(scene.objects[i])));
    }
  }
  return drift;
}

Scene OneObjectScene(const std::string& model, const Eigen::Vector3d& rpy_deg) {
  Scene scene;
  scene.name = model;
  SceneObject o = LoadObjectModel(testing::ScenesDir() / "objects" / (model + ".json"), FastLoad());
  const Eigen::Vector3d r = rpy_deg * M_PI / 180;
  o.world_from_object.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  o.world_from_object.translation().z() = -LowestPointZ(o);
  scene.objects.push_back(std::move(o));
  return scene;
}

TEST(RestingObjects, EveryLibraryObjectStandingStaysWithin1mmOver2s) {
  for (const char* name : {"bottle", "can", "carton", "cereal_box", "cracker_box", "cup",
                           "plain_box", "saltbox", "spice_jar", "tea_box", "tub"}) {
    const std::vector<double> drift = MaxDrifts(OneObjectScene(name, {0, 0, 25}), 2.0);
    EXPECT_LT(drift[0], 0.001) << name << " standing drifted " << drift[0] * 1000 << " mm";
  }
}

TEST(RestingObjects, LyingObjectsStayWithin1mmOver2s) {
  // Boxes on a side and a can on its side (a line contact: only rolling resistance and the
  // exact cylinder keep it still).
  for (const char* name : {"saltbox", "cereal_box", "tea_box", "can", "spice_jar"}) {
    const std::vector<double> drift = MaxDrifts(OneObjectScene(name, {90, 0, 10}), 2.0);
    EXPECT_LT(drift[0], 0.001) << name << " lying drifted " << drift[0] * 1000 << " mm";
  }
}

TEST(RestingObjects, DemoScenesStayWithin1mmOver2s) {
  for (const char* name : {"single_standing", "single_lying", "double_apart", "double_touching"}) {
    const Scene scene =
        LoadScene(testing::ScenesDir() / "demo" / (std::string(name) + ".json"), FastLoad());
    const std::vector<double> drift = MaxDrifts(scene, 2.0);
    for (size_t i = 0; i < drift.size(); ++i) {
      EXPECT_LT(drift[i], 0.001) << name << " object " << i << " drifted " << drift[i] * 1000
                                 << " mm";
    }
  }
}

TEST(FallingObjects, ABoxDroppedFromAHeightFallsAsGravitySays) {
  Scene scene = OneObjectScene("saltbox", {0, 0, 0});
  const double z0 = scene.objects[0].world_from_object.translation().z();
  scene.objects[0].world_from_object.translation().z() += 0.5;
  SimOptions options;
  BulletWorld world(options);
  const SceneBodies bodies = internal::AddSceneBodies(world, MakeSimSceneModel(scene, options));
  const double t = 0.25;  // s: falls g t^2 / 2 = 0.31 m, still in the air
  for (long s = 0; s < std::lround(t / options.time_step); ++s) world.Step();
  const double fallen = z0 + 0.5 - bodies.WorldFromObject(0).translation().z();
  // Semi-implicit Euler falls g dt^2 n(n+1)/2: a fraction of a millimetre more.
  EXPECT_NEAR(fallen, 0.5 * options.gravity * t * t, 0.002);
  for (int s = 0; s < 1500; ++s) world.Step();  // lands and comes to rest on its base
  EXPECT_NEAR(bodies.WorldFromObject(0).translation().z(), z0, 0.001);
}

TEST(SceneWorld, TwoWorldsFromTheSameSceneAgreeBitForBit) {
  const Scene scene = LoadScene(testing::ScenesDir() / "demo" / "double_touching.json", FastLoad());
  SimOptions options;
  const SimSceneModel model = MakeSimSceneModel(scene, options);
  auto run = [&] {
    BulletWorld world(options);
    SceneBodies bodies = internal::AddSceneBodies(world, model);
    bodies.objects[0]->setLinearVelocity(btVector3(0.3, 0.1, 0));  // push one into the other
    for (int s = 0; s < 500; ++s) world.Step();
    std::vector<double> out;
    for (size_t i = 0; i < bodies.objects.size(); ++i) {
      const Eigen::Isometry3d p = bodies.WorldFromObject(i);
      out.insert(out.end(), p.data(), p.data() + 16);
    }
    return out;
  };
  EXPECT_EQ(run(), run());
}

}  // namespace
}  // namespace ecvgrasp
