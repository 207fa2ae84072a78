// SPDX-License-Identifier: MIT
#include "tests/texture/texture_case.h"

#include <cmath>
#include <map>
#include <memory>

#include "core/scene/scene_loader.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp::testing {

const TextureCase& GetTextureCase(const std::string& name) {
  static std::map<std::string, std::unique_ptr<TextureCase>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  auto c = std::make_unique<TextureCase>();
  const std::string demo = "demo/";
  c->scene = name.rfind(demo, 0) == 0
                 ? LoadScene(ScenesDir() / "demo" / (name.substr(demo.size()) + ".json"))
                 : MakeTextureScene(name, kTestWidth, kTestHeight);
  c->frame = RenderTextureScene(c->scene);
  c->edges = RunEdgeBranch(c->frame, EdgeBranchOptions{});
  c->result =
      RunTextureBranch(c->frame, TextureBranchOptions{}, {&c->edges.segments, &c->edges.contours});
  c->faces = LabelPlanarFaces(c->frame.gt);
  for (const Texlet& t : c->result.texlets) {
    const int u = static_cast<int>(std::lround(t.pixel.x()));
    const int v = static_cast<int>(std::lround(t.pixel.y()));
    c->texlet_face.push_back(c->faces.labels.at<int>(v, u));
    c->texlet_gt_id.push_back(c->frame.gt.ids.at<std::uint16_t>(v, u));
  }
  return *cache.emplace(name, std::move(c)).first->second;
}

}  // namespace ecvgrasp::testing
