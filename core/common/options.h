// SPDX-License-Identifier: MIT
// Options structs and `--set stage.option=value` overrides.
//
// Every stage's Options struct lists its fields once, in a member template
//
//   template <class V> void Visit(V&& v) {
//     v("spacing", spacing, "px: minimum distance between primitives");
//   }
//
// which gives, for free, overrides from the command line, JSON dumps of the exact
// configuration for reports, and error messages that name the field. Supported field types:
// bool, int, double, float.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "core/common/errors.h"

namespace ecvgrasp {

// One `--set stage.option=value`.
struct OptionOverride {
  std::string stage;
  std::string name;
  std::string value;
  bool used = false;
};

// Parses "stage.option=value"; throws InputError naming `--set` on malformed text.
OptionOverride ParseOverride(const std::string& text);

// Parses a field value; throws InputError naming `--set` and `stage.name`.
void ParseOptionValue(const std::string& qualified, const std::string& text, bool& out);
void ParseOptionValue(const std::string& qualified, const std::string& text, int& out);
void ParseOptionValue(const std::string& qualified, const std::string& text, double& out);
void ParseOptionValue(const std::string& qualified, const std::string& text, float& out);

// The option names of one Options struct, in declaration order.
template <class Options>
std::vector<std::string> OptionNames(const Options& options) {
  std::vector<std::string> names;
  const_cast<Options&>(options).Visit(
      [&](const char* name, auto& /*field*/, const char* /*doc*/) { names.emplace_back(name); });
  return names;
}

// "a, b, c"
std::string JoinNames(const std::vector<std::string>& names);

// Applies every override whose stage is `stage` to `options`, marking it used. Unknown option
// names for this stage throw InputError listing the stage's options.
template <class Options>
void ApplyOverrides(const std::string& stage, std::vector<OptionOverride>& overrides,
                    Options& options) {
  for (OptionOverride& o : overrides) {
    if (o.stage != stage) continue;
    bool found = false;
    options.Visit([&](const char* name, auto& field, const char* /*doc*/) {
      if (o.name == name) {
        ParseOptionValue(stage + "." + o.name, o.value, field);
        found = true;
      }
    });
    if (!found) {
      throw InputError("--set", stage + "." + o.name,
                       "no such option in stage '" + stage +
                           "' (options: " + JoinNames(OptionNames(options)) + ")");
    }
    o.used = true;
  }
}

// Throws InputError for the first override no stage took (unknown stage name).
void CheckAllOverridesUsed(const std::vector<OptionOverride>& overrides,
                           const std::vector<std::string>& known_stages);

// {"name": value, ...} in declaration order is not kept by nlohmann::json; the report shows
// the fields sorted, which is what a reader comparing two runs wants anyway.
template <class Options>
nlohmann::json OptionsToJson(const Options& options) {
  nlohmann::json j = nlohmann::json::object();
  const_cast<Options&>(options).Visit(
      [&](const char* name, auto& field, const char* /*doc*/) { j[name] = field; });
  return j;
}

// Stage groups. A struct holding several stages' Options names each stage once,
//
//   template <class V> void VisitStages(V&& v) {
//     v("primitives", primitives);
//     v("matching", matching);
//   }
//
// (a group may forward to a nested group's VisitStages), and gets its stage names, `--set`,
// JSON and Check() from the helpers below: a stage's name is typed in exactly one place.

template <class Group>
std::vector<std::string> StageNames(const Group& group) {
  std::vector<std::string> names;
  const_cast<Group&>(group).VisitStages(
      [&](const char* stage, auto& /*options*/) { names.emplace_back(stage); });
  return names;
}

// Applies the overrides of every stage in the group (marking them used). Overrides of other
// stages are left for CheckAllOverridesUsed.
template <class Group>
void ApplyStageOverrides(std::vector<OptionOverride>& overrides, Group& group) {
  group.VisitStages(
      [&](const char* stage, auto& options) { ApplyOverrides(stage, overrides, options); });
}

// {stage: {option: value}}
template <class Group>
nlohmann::json StageOptionsToJson(const Group& group) {
  nlohmann::json j = nlohmann::json::object();
  const_cast<Group&>(group).VisitStages(
      [&](const char* stage, auto& options) { j[stage] = OptionsToJson(options); });
  return j;
}

// One option as documented. Doc strings read "unit: meaning; in <range>", the unit and the
// range optional: "px at reference width: minimum distance between primitives; in [1, 100]".
// A range is an interval "[lo, hi]", "(lo, hi]", ... whose bounds are numbers, "inf", or the
// name of another option of the same stage; tests check every documented range against the
// stage's Check().
struct OptionInfo {
  std::string stage, name;
  std::string type;  // "bool", "int" or "number"
  std::string unit, meaning, range;
  nlohmann::json value;  // as set
};

// Splits a doc string into unit, meaning and range.
void ParseOptionDoc(const std::string& doc, OptionInfo& info);

// Every option of every stage of the group, in declaration order.
template <class Group>
std::vector<OptionInfo> DescribeOptions(const Group& group) {
  std::vector<OptionInfo> out;
  const_cast<Group&>(group).VisitStages([&](const char* stage, auto& options) {
    options.Visit([&](const char* name, auto& field, const char* doc) {
      using T = std::decay_t<decltype(field)>;
      OptionInfo info;
      info.stage = stage;
      info.name = name;
      info.type = std::is_same_v<T, bool> ? "bool" : std::is_integral_v<T> ? "int" : "number";
      info.value = field;
      ParseOptionDoc(doc, info);
      out.push_back(std::move(info));
    });
  });
  return out;
}

// Every stage's Check(), in order; each throws InputError naming "stage.field".
template <class Group>
void CheckStages(const Group& group) {
  const_cast<Group&>(group).VisitStages(
      [](const char* /*stage*/, auto& options) { options.Check(); });
}

}  // namespace ecvgrasp
