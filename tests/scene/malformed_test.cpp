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

// The message is "<offending file>: <field>: <what>": the field must follow the file's name
// (a field that is also part of the file name, like "objects" in empty_objects.json, cannot
// pass by the name alone), and the reason must be the case's own (the three mesh cases share
// their field, shape.mesh, and differ in why).
TEST(MalformedInput, EveryCaseThrowsInputErrorNamingFileAndField) {
  const nlohmann::json cases = ReadJsonFile(MalformedDir() / "cases.json");
  ASSERT_GE(cases.size(), 14u);
  for (const nlohmann::json& c : cases) {
    const std::string file = c.at("file").get<std::string>();
    const std::string field = c.at("field_substring").get<std::string>();
    const std::string why = c.at("what_substring").get<std::string>();
    const std::string offending = fs::path(c.value("offending_file", file)).filename().string();
    SCOPED_TRACE(file);
    try {
      LoadScene(MalformedDir() / file);
      ADD_FAILURE() << "loaded without error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      const size_t at = what.find(offending + ": " + field);
      EXPECT_NE(at, std::string::npos) << what;
      if (at != std::string::npos) {
        EXPECT_NE(what.find(why, at + offending.size()), std::string::npos) << what;
      }
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  }
}

TEST(MalformedInput, CasesListCoversEveryScene) {
  const nlohmann::json cases = ReadJsonFile(MalformedDir() / "cases.json");
  std::set<std::string> listed;
  std::set<std::pair<std::string, std::string>> expectations;
  for (const nlohmann::json& c : cases) {
    listed.insert(c.at("file").get<std::string>());
    expectations.insert({c.at("field_substring").get<std::string>() + " in " +
                             c.value("offending_file", c.at("file").get<std::string>()),
                         c.at("what_substring").get<std::string>()});
  }
  EXPECT_EQ(listed.size(), cases.size()) << "duplicate entries";
  EXPECT_EQ(expectations.size(), cases.size()) << "two cases expect the same field and reason";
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
