// SPDX-License-Identifier: MIT
// Every malformed scene or model in tests/data/malformed/ (listed in cases.json, which the
// CLI test shares) is rejected with an InputError naming the offending file and field.
#include <gtest/gtest.h>

#include <set>

#include "core/common/errors.h"
#include "core/io/json_file.h"
#include "core/scene/scene_loader.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

namespace fs = std::filesystem;

fs::path MalformedDir() { return testing::SourceDir() / "tests/data/malformed"; }

TEST(MalformedInput, EveryCaseThrowsInputErrorNamingFileAndField) {
  const nlohmann::json cases = ReadJsonFile(MalformedDir() / "cases.json");
  ASSERT_GE(cases.size(), 14u);
  for (const nlohmann::json& c : cases) {
    const std::string file = c.at("file").get<std::string>();
    const std::string field = c.at("field_substring").get<std::string>();
    const std::string offending = c.value("offending_file", file);
    SCOPED_TRACE(file);
    try {
      LoadScene(MalformedDir() / file);
      ADD_FAILURE() << "loaded without error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(fs::path(offending).filename().string()), std::string::npos) << what;
      EXPECT_NE(what.find(field), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  }
}

TEST(MalformedInput, CasesListCoversEveryScene) {
  const nlohmann::json cases = ReadJsonFile(MalformedDir() / "cases.json");
  std::set<std::string> listed;
  for (const nlohmann::json& c : cases) listed.insert(c.at("file").get<std::string>());
  EXPECT_EQ(listed.size(), cases.size()) << "duplicate entries";
  for (const auto& e : fs::directory_iterator(MalformedDir())) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && e.path().extension() == ".json" && name != "cases.json") {
      EXPECT_EQ(listed.count(name), 1u) << name << " is not listed in cases.json";
    }
  }
}

TEST(MalformedInput, GoodModelNextToTheCasesLoads) {
  // The cases differ from a valid scene in one place: the shared good model is valid.
  EXPECT_NO_THROW(LoadObjectModel(MalformedDir() / "objects/good_box.json"));
}

}  // namespace
}  // namespace ecvgrasp
