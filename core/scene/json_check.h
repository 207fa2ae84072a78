// SPDX-License-Identifier: MIT
// Schema-like reading of JSON files: every accessor checks presence, type and range and throws
// InputError(file, "json.path[2].like_this", what) so a user can find the offending value.
// Used by the scene and object model loaders; not meant for other folders.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/io/json_file.h"

namespace ecvgrasp::internal {

// Reads a JSON file like ReadJsonFile (at most max_bytes), and also turns number overflow
// (1e999, which JSON parsers cannot represent) into an InputError naming the JSON path and the
// line; syntax errors (a NaN literal) name the JSON path where parsing stopped as well.
nlohmann::json ReadCheckedJsonFile(const std::filesystem::path& file,
                                   size_t max_bytes = kMaxJsonFileBytes);

// A JSON value together with the file it came from and its path inside that file.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string file, std::string path)
      : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  // Throws InputError(file, path, what).
  [[noreturn]] void Fail(const std::string& what) const;

  // Object access. RequireObject + AllowOnly reject wrong types and unknown keys (typos).
  void RequireObject() const;
  void AllowOnly(std::initializer_list<const char*> keys) const;
  bool Has(const char* key) const;
  JsonNode At(const char* key) const;  // required member
  std::optional<JsonNode> Find(const char* key) const;

  // Arrays: the elements, with the size checked against [min_size, max_size].
  std::vector<JsonNode> Items(size_t min_size, size_t max_size = SIZE_MAX) const;

  // Scalars. Numbers must be finite; ranges are inclusive unless `open` says otherwise.
  double Number() const;
  double Positive() const;     // > 0
  double NonNegative() const;  // >= 0
  // [lo, hi]; `unit` (e.g. "m") is named in the message.
  double InRange(double lo, double hi, const char* unit = "") const;
  int Integer(long long lo, long long hi) const;
  bool Bool() const;
  std::string String() const;
  // Fixed-size numeric arrays.
  Eigen::Vector2d Vector2() const;
  Eigen::Vector3d Vector3() const;
  // Each component in [lo, hi]; a bad one is named by its index (position[2]).
  Eigen::Vector3d Vector3InRange(double lo, double hi, const char* unit = "") const;
  // sRGB colour as "#rrggbb", returned as linear RGB in [0,1].
  Eigen::Vector3f Colour() const;

 private:
  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace ecvgrasp::internal
