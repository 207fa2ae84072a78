// SPDX-License-Identifier: MIT
// The ground-truth overlay's numbers (issue 14): each surface's majority object and purity as
// the scene page shows them (ComputeSurfacesTruth) equal an independent count over
// hierarchy.json's texlets at their pixels in gt/ids.png as written beside the page.
#include "core/texture/surface_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "core/io/stereo_frame.h"
#include "core/texture/texture_branch.h"
#include "tests/testing/test_paths.h"
#include "tests/texture/texture_case.h"

namespace ecvgrasp {
namespace {

// Returns the lowest purity among surfaces of 20+ texlets.
double CheckAgainstIdsPng(const StereoFrame& frame, const TextureBranchResult& result,
                          const cv::Mat& ids) {
  const nlohmann::json h = TextureHierarchyToJson(result);
  // Per surface: GT id counts of its texlets, via the texlets' "surfling" and the surflings'
  // "surface" in hierarchy.json.
  std::vector<std::map<int, int>> votes(h.at("surfaces").size());
  for (const auto& t : h.at("texlets")) {
    const int s = t.at("surfling");
    if (s < 0) continue;
    const int f = h.at("surflings")[s].at("surface");
    const int u = static_cast<int>(std::lround(t.at("pixel")[0].get<double>()));
    const int v = static_cast<int>(std::lround(t.at("pixel")[1].get<double>()));
    ++votes[f][ids.at<std::uint16_t>(v, u)];
  }
  const SurfacesTruth truth =
      ComputeSurfacesTruth(result.texlets, result.surflings, result.surfaces, frame.gt.ids);
  EXPECT_EQ(truth.surfaces.size(), votes.size());
  if (truth.surfaces.size() != votes.size()) return NAN;
  long foreign = 0;
  double lowest = 1;
  for (size_t f = 0; f < votes.size(); ++f) {
    int best = 0, best_n = 0, n = 0;
    for (const auto& [id, k] : votes[f]) {
      n += k;
      if (k > best_n) best = id, best_n = k;
    }
    foreign += n - best_n;
    EXPECT_EQ(n, h.at("surfaces")[f].at("texlet_count").get<int>()) << "surface " << f;
    EXPECT_EQ(truth.surfaces[f].gt_id, best) << "surface " << f;
    EXPECT_NEAR(truth.surfaces[f].purity, n ? static_cast<double>(best_n) / n : 0, 1e-12)
        << "surface " << f;
    if (n >= 20) {
      lowest = std::min(lowest, static_cast<double>(best_n) / n);
      std::cout << "surface " << f << ": " << n << " texlets, majority GT id " << best
                << ", purity " << static_cast<double>(best_n) / n << "\n";
    }
  }
  EXPECT_EQ(static_cast<long>(truth.foreign_texlets.size()), foreign);
  // The scene has a table and two boxes; each is the majority of at least one surface.
  EXPECT_GE(truth.surfaces_per_object.size(), 3u);
  return lowest;
}

TEST(SurfaceTruth, PurityEqualsAnIndependentCountFromGtIdsPng) {
  const testing::TextureCase& c = testing::GetTextureCase("demo/double_touching");
  const auto dir = testing::ScratchDir();
  WriteStereoFrame(dir, c.frame);
  const cv::Mat ids = cv::imread((dir / "gt" / "ids.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ids.type(), CV_16UC1);
  std::cout << "seams on:\n";
  CheckAgainstIdsPng(c.frame, c.result, ids);
  // Without the seams the two boxes' fronts are one surface: purities below 1 to count.
  TextureBranchOptions off;
  off.seams.enabled = false;
  const TextureBranchResult merged =
      RunTextureBranch(c.frame, off, {&c.edges.segments, &c.edges.contours});
  std::cout << "seams off:\n";
  EXPECT_LT(CheckAgainstIdsPng(c.frame, merged, ids), 0.9);
}

}  // namespace
}  // namespace ecvgrasp
