// SPDX-License-Identifier: MIT
// Invariants of the texture hierarchy with fixed seeds, determinism, bad input and options.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/common/errors.h"
#include "render/overlay/texture_layers.h"
#include "tests/texture/texture_case.h"

namespace ecvgrasp::testing {
namespace {

// True when some number in the JSON is not finite (nlohmann writes NaN as null).
bool HasNull(const nlohmann::json& j) {
  if (j.is_null()) return true;
  if (j.is_number_float() && !std::isfinite(j.get<double>())) return true;
  if (j.is_array() || j.is_object()) {
    for (const auto& v : j) {
      if (HasNull(v)) return true;
    }
  }
  return false;
}

TEST(TextureInvariants, UnitNormalsSizesAndMembership) {
  const TextureCase& c = GetTextureCase("touching");
  const TextureBranchResult& r = c.result;
  const SurflingOptions defaults;
  ASSERT_FALSE(r.surflings.empty());
  for (const Texlet& t : r.texlets) {
    EXPECT_NEAR(t.normal.norm(), 1.0, 1e-9) << t;
    EXPECT_LT(t.normal.dot(t.position), 0) << "texlet normal must face the camera: " << t;
  }
  std::vector<int> texlet_uses(r.texlets.size(), 0);
  std::vector<int> surfling_uses(r.surflings.size(), 0);
  for (const Surfling& s : r.surflings) {
    EXPECT_NEAR(s.normal.norm(), 1.0, 1e-9) << s;
    EXPECT_NEAR(s.major_axis.norm(), 1.0, 1e-9) << s;
    EXPECT_NEAR(s.major_axis.dot(s.normal), 0.0, 1e-9) << s;
    EXPECT_GE(static_cast<int>(s.texlets.size()), defaults.min_texlets) << s;
    EXPECT_LE(static_cast<int>(s.texlets.size()), defaults.max_texlets) << s;
    for (TexletId t : s.texlets) {
      ++texlet_uses[t.value];
      EXPECT_EQ(r.texlets[t.value].surfling, s.id);
    }
    if (s.boundary) {
      EXPECT_NEAR(s.boundary_direction.norm(), 1.0, 1e-9) << s;
      EXPECT_NEAR(s.boundary_direction.dot(s.normal), 0.0, 1e-6) << "direction in the plane";
    }
  }
  for (size_t i = 0; i < r.texlets.size(); ++i) {
    EXPECT_LE(texlet_uses[i], 1) << "texlet " << i << " in several surflings";
    EXPECT_EQ(texlet_uses[i] == 1, r.texlets[i].surfling.valid());
  }
  for (const Surface& f : r.surfaces) {
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-9) << f;
    for (SurflingId s : f.surflings) {
      ++surfling_uses[s.value];
      EXPECT_EQ(r.surflings[s.value].surface, f.id);
    }
    for (SurflingId s : f.boundary_surflings) EXPECT_TRUE(r.surflings[s.value].boundary);
  }
  for (size_t i = 0; i < r.surflings.size(); ++i) {
    EXPECT_EQ(surfling_uses[i], 1) << "surfling " << i << " must be in exactly one surface";
  }
  // Links are symmetric.
  for (const Texlet& t : r.texlets) {
    for (TexletId j : t.neighbours) {
      const auto& back = r.texlets[j.value].neighbours;
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), t.id));
    }
  }
}

TEST(TextureInvariants, SurflingSizesFollowTheOptions) {
  const TextureCase& c = GetTextureCase("touching");
  TextureBranchOptions options;
  options.surflings.min_texlets = 5;
  options.surflings.target_texlets = 8;
  options.surflings.max_texlets = 12;
  options.surflings.seed = 7;
  std::vector<Texlet> texlets = c.result.texlets;
  const auto surflings = BuildSurflings(texlets, c.result.grid, c.frame.rig, options.surflings);
  ASSERT_GT(surflings.size(), 100u);
  for (const Surfling& s : surflings) {
    EXPECT_GE(s.texlets.size(), 5u);
    EXPECT_LE(s.texlets.size(), 12u);
  }
}

TEST(TextureInvariants, SameInputTwiceGivesIdenticalJson) {
  const TextureCase& c = GetTextureCase("touching");
  const TextureBranchResult again =
      RunTextureBranch(c.frame, TextureBranchOptions{}, {&c.edges.segments, &c.edges.contours});
  const nlohmann::json a = TextureHierarchyToJson(c.result);
  const nlohmann::json b = TextureHierarchyToJson(again);
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_FALSE(HasNull(a)) << "NaN in the hierarchy";
  for (const char* key : {"texlets", "surflings", "surfaces", "table"})
    EXPECT_TRUE(a.contains(key));
  EXPECT_EQ(a["table"]["source"], "calibration");
}

TEST(TextureBadInput, ImpossibleDisparityRangeIsInputError) {
  const StereoRig rig = TextureTestRig(640, 480, {0, -0.45, 0.42}, {0, 0, 0.04});
  DisparityOptions options;
  options.z_min = 0.05;  // needs > 1000 px of disparity at f = 550 px, B = 0.12 m
  try {
    DisparityRangeFor(rig, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--set");
    EXPECT_EQ(e.field(), "disparity.z_min");
  }
  options.z_min = 1.0;
  options.z_max = 0.8;
  EXPECT_THROW(DisparityRangeFor(rig, options), InputError);
  StereoFrame frame;
  frame.rig = rig;
  frame.left = cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  frame.right = frame.left.clone();
  TextureBranchOptions branch;
  branch.disparity.z_min = 0.05;
  EXPECT_THROW(RunTextureBranch(frame, branch), InputError);
}

TEST(TextureBadInput, UniformGreyPairGivesEmptyValidHierarchy) {
  StereoFrame frame;
  frame.rig = TextureTestRig(640, 480, {0, -0.45, 0.42}, {0, 0, 0.04});
  frame.rig.table_plane_in_cam.reset();
  frame.left = cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  frame.right = frame.left.clone();
  const TextureBranchResult r = RunTextureBranch(frame, TextureBranchOptions{});
  // NaN != NaN: no pixel compares equal to itself. An empty matrix would pass that too.
  ASSERT_EQ(r.disparity.size(), frame.left.size());
  ASSERT_EQ(r.disparity.type(), CV_32FC1);
  EXPECT_EQ(cv::countNonZero(r.disparity == r.disparity), 0) << "no pixel can be matched";
  EXPECT_TRUE(r.texlets.empty());
  EXPECT_TRUE(r.surflings.empty());
  EXPECT_TRUE(r.surfaces.empty());
  EXPECT_FALSE(r.table.found());
  const nlohmann::json j = TextureHierarchyToJson(r);
  EXPECT_FALSE(HasNull(j));
  EXPECT_TRUE(j["texlets"].is_array() && j["texlets"].empty());
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
  const auto layers = DrawTextureLayers(frame, r);
  ASSERT_EQ(layers.size(), 5u);
  for (const ReportLayer& l : layers) EXPECT_EQ(l.image.size(), frame.left.size()) << l.id;
}

TEST(TextureOptions, OverridesReachEveryStageAndNonsenseIsRejected) {
  TextureBranchOptions options;
  std::vector<OptionOverride> overrides = {
      ParseOverride("texlets.cell_radius=8"), ParseOverride("surflings.colour_delta_e=14.5"),
      ParseOverride("surfaces.max_normal_angle_deg=25"),
      ParseOverride("table.use_calibration=false"), ParseOverride("disparity.z_max=2.0")};
  ApplyStageOverrides(overrides, options);
  options.Check();
  EXPECT_EQ(options.texlets.cell_radius, 8);
  EXPECT_EQ(options.surflings.colour_delta_e, 14.5);
  EXPECT_EQ(options.surfaces.max_normal_angle_deg, 25);
  EXPECT_FALSE(options.table.use_calibration);
  EXPECT_EQ(options.disparity.z_max, 2.0);
  for (const auto& o : overrides) EXPECT_TRUE(o.used);
  const nlohmann::json j = StageOptionsToJson(options);
  for (const std::string& stage : StageNames(options)) EXPECT_TRUE(j.contains(stage)) << stage;
  EXPECT_EQ(j["texlets"]["cell_radius"], 8.0);

  std::vector<OptionOverride> bad = {ParseOverride("texlets.no_such_option=1")};
  EXPECT_THROW(ApplyStageOverrides(bad, options), InputError);
  std::vector<OptionOverride> nonsense = {ParseOverride("surflings.max_texlets=2")};
  try {
    ApplyStageOverrides(nonsense, options);
    options.Check();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "surflings.max_texlets");
  }
}

TEST(TextureLayers, FiveLayersWithCountsMatchingTheHierarchy) {
  const TextureCase& c = GetTextureCase("standing_box");
  const auto layers = DrawTextureLayers(c.frame, c.result);
  ASSERT_EQ(layers.size(), 5u);
  const std::vector<std::string> ids = {"texture-disparity", "texture-texlets", "texture-surflings",
                                        "texture-surfaces", "texture-boundaries"};
  for (size_t i = 0; i < layers.size(); ++i) {
    EXPECT_EQ(layers[i].id, ids[i]);
    EXPECT_EQ(layers[i].branch, "texture");
    EXPECT_EQ(layers[i].image.type(), CV_8UC3);
    EXPECT_EQ(layers[i].image.size(), c.frame.left.size());
    EXPECT_FALSE(layers[i].counts.empty());
    EXPECT_NE(layers[i].caption.find('.'), std::string::npos);
  }
  EXPECT_EQ(layers[1].counts[0].second, static_cast<long>(c.result.texlets.size()));
  EXPECT_EQ(layers[2].counts[0].second, static_cast<long>(c.result.surflings.size()));
  EXPECT_EQ(layers[3].counts[0].second, static_cast<long>(c.result.surfaces.size()));
  // Captions name the options that shape the layer.
  EXPECT_NE(layers[0].caption.find("disparity.z_min"), std::string::npos);
  EXPECT_NE(layers[3].caption.find("surfaces.max_normal_angle_deg"), std::string::npos);
  // Invalid disparity is drawn black.
  const cv::Mat& d = c.result.disparity;
  for (int v = 0; v < d.rows; v += 37) {
    for (int u = 0; u < d.cols; u += 41) {
      if (!std::isfinite(d.at<float>(v, u))) {
        EXPECT_EQ(layers[0].image.at<cv::Vec3b>(v, u), cv::Vec3b(0, 0, 0));
      }
    }
  }
}

}  // namespace
}  // namespace ecvgrasp::testing
