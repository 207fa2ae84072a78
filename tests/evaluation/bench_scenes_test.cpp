// SPDX-License-Identifier: MIT
// The committed benchmark suite (scenes/bench, written by make_bench.py): 256 scenes in the
// four categories of DESIGN 9 with the right counts, every one loads, and a sample (pose 0 of
// every object standing and lying, of every pair apart and touching) is physically at rest:
// no object moves more than 1 mm over 1 s of simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/scene/scene_loader.h"
#include "core/sim/bullet_world.h"
#include "core/sim/scene_bodies.h"
#include "core/sim/scene_physics.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {
namespace fs = std::filesystem;

SceneLoadOptions FastLoad() {
  SceneLoadOptions o;
  o.texels_per_metre = 20;  // textures play no part here
  return o;
}

std::vector<fs::path> BenchScenes() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(testing::ScenesDir() / "bench"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(BenchSuite, HasTheCategoriesObjectsAndPairsOfThePaper) {
  std::map<std::string, int> per_category;
  std::set<std::string> singles, pairs;
  for (const fs::path& f : BenchScenes()) {
    const Scene s = LoadScene(f, FastLoad());
    ++per_category[s.category];
    EXPECT_EQ(s.name, f.stem().string());
    if (s.objects.size() == 1) singles.insert(s.objects[0].name);
    if (s.objects.size() == 2) pairs.insert(s.objects[0].name + "+" + s.objects[1].name);
  }
  EXPECT_EQ(per_category["single/standing"], 88);
  EXPECT_EQ(per_category["single/lying"], 88);
  EXPECT_EQ(per_category["double/apart"], 40);
  EXPECT_EQ(per_category["double/touching"], 40);
  EXPECT_EQ(per_category.size(), 4u);
  EXPECT_EQ(singles.size(), 11u);
  EXPECT_EQ(pairs.size(), 5u);
}

double BoundingRadius(const SceneObject& o) {
  double r = 0;
  for (const MeshPart& p : o.parts)
    for (const Eigen::Vector3f& v : p.mesh.vertices) r = std::max(r, double(v.norm()));
  return r;
}

TEST(BenchSuite, SampledScenesAreAtRestWithin1mmOver1s) {
  int checked = 0;
  for (const fs::path& f : BenchScenes()) {
    const std::string stem = f.stem().string();
    if (stem.size() < 2 || stem.substr(stem.size() - 2) != "-0") continue;
    const Scene scene = LoadScene(f, FastLoad());
    SimOptions options;
    const SimSceneModel model = MakeSimSceneModel(scene, options);
    internal::BulletWorld world(options);
    const internal::SceneBodies bodies = internal::AddSceneBodies(world, model);
    const long steps = std::lround(1.0 / options.time_step);
    std::vector<double> drift(scene.objects.size(), 0);
    for (long s = 0; s < steps; ++s) {
      world.Step();
      for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Eigen::Isometry3d a = scene.objects[i].world_from_object;
        const Eigen::Isometry3d b = bodies.WorldFromObject(i);
        const double angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
        drift[i] = std::max(drift[i], (a.translation() - b.translation()).norm() +
                                          angle * BoundingRadius(scene.objects[i]));
      }
    }
    for (size_t i = 0; i < drift.size(); ++i)
      EXPECT_LT(drift[i], 0.001) << stem << " object " << i << " moved " << drift[i] * 1000
                                 << " mm";
    ++checked;
  }
  EXPECT_EQ(checked, 11 * 2 + 5 * 2);
}

}  // namespace
}  // namespace ecvgrasp
