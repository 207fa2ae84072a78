// SPDX-License-Identifier: MIT
#include "core/common/options.h"

#include <gtest/gtest.h>

namespace ecvgrasp {
namespace {

struct DemoOptions {
  double spacing = 6.0;
  int count = 3;
  bool enabled = true;
  float ratio = 0.8f;
  template <class V>
  void Visit(V&& v) {
    v("spacing", spacing, "px");
    v("count", count, "");
    v("enabled", enabled, "");
    v("ratio", ratio, "");
  }
};

TEST(Options, ParseOverrideSplitsStageNameValue) {
  const OptionOverride o = ParseOverride("edges.spacing=7.5");
  EXPECT_EQ(o.stage, "edges");
  EXPECT_EQ(o.name, "spacing");
  EXPECT_EQ(o.value, "7.5");
  // A value may itself contain '=' and '.'.
  EXPECT_EQ(ParseOverride("a.b=c=d.e").value, "c=d.e");
}

TEST(Options, ParseOverrideRejectsMalformedText) {
  for (const char* bad : {"spacing=3", "edges.spacing", ".x=1", "edges.=1", "edges.x=", "="}) {
    EXPECT_THROW(ParseOverride(bad), InputError) << bad;
  }
}

TEST(Options, ApplyOverridesSetsEveryFieldType) {
  std::vector<OptionOverride> o = {ParseOverride("edges.spacing=4.25"),
                                   ParseOverride("edges.count=9"),
                                   ParseOverride("edges.enabled=false"),
                                   ParseOverride("edges.ratio=0.5"), ParseOverride("other.x=1")};
  DemoOptions d;
  ApplyOverrides("edges", o, d);
  EXPECT_DOUBLE_EQ(d.spacing, 4.25);
  EXPECT_EQ(d.count, 9);
  EXPECT_FALSE(d.enabled);
  EXPECT_FLOAT_EQ(d.ratio, 0.5f);
  EXPECT_TRUE(o[0].used);
  EXPECT_FALSE(o[4].used);
  EXPECT_THROW(CheckAllOverridesUsed(o, {"edges", "texture"}), InputError);
  EXPECT_NO_THROW(CheckAllOverridesUsed(o, {"edges", "other"}));
}

TEST(Options, BadValuesAndUnknownNamesNameTheOption) {
  DemoOptions d;
  for (const char* bad : {"edges.count=3.5", "edges.spacing=abc", "edges.spacing=nan",
                          "edges.spacing=1e999", "edges.enabled=maybe", "edges.nosuch=1"}) {
    std::vector<OptionOverride> o = {ParseOverride(bad)};
    try {
      ApplyOverrides("edges", o, d);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      const std::string text = e.what();
      EXPECT_NE(text.find("--set"), std::string::npos) << text;
      const std::string name = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(text.find(name), std::string::npos) << text;
    }
  }
}

TEST(Options, UnknownOptionListsTheStagesOptions) {
  DemoOptions d;
  std::vector<OptionOverride> o = {ParseOverride("edges.spacng=1")};
  try {
    ApplyOverrides("edges", o, d);
    FAIL() << "accepted a misspelt option";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "edges.spacng");
    EXPECT_NE(std::string(e.what()).find("options: spacing, count, enabled, ratio"),
              std::string::npos)
        << e.what();
  }
}

struct DemoGroup {
  DemoOptions first;
  DemoOptions second;
  template <class V>
  void VisitStages(V&& v) {
    v("first", first);
    v("second", second);
  }
};

TEST(Options, StageGroupsNameEachStageOnce) {
  DemoGroup g;
  EXPECT_EQ(StageNames(g), (std::vector<std::string>{"first", "second"}));
  std::vector<OptionOverride> o = {ParseOverride("second.count=7"), ParseOverride("third.x=1")};
  ApplyStageOverrides(o, g);
  EXPECT_EQ(g.first.count, 3);
  EXPECT_EQ(g.second.count, 7);
  EXPECT_TRUE(o[0].used);
  EXPECT_FALSE(o[1].used);  // left for CheckAllOverridesUsed
  EXPECT_THROW(CheckAllOverridesUsed(o, StageNames(g)), InputError);
  const nlohmann::json j = StageOptionsToJson(g);
  EXPECT_EQ(j.size(), 2u);
  EXPECT_EQ(j["second"]["count"].get<int>(), 7);
  EXPECT_EQ(j["first"]["count"].get<int>(), 3);
}

TEST(Options, ToJsonListsEveryField) {
  const nlohmann::json j = OptionsToJson(DemoOptions{});
  EXPECT_EQ(j.size(), 4u);
  EXPECT_DOUBLE_EQ(j["spacing"].get<double>(), 6.0);
  EXPECT_EQ(j["count"].get<int>(), 3);
}

}  // namespace
}  // namespace ecvgrasp
