// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>

namespace ecvgrasp {

// Bad input never leaves a half-written output: commands write into a fresh temporary
// sibling folder and Commit() renames it onto the final path. An existing final folder is
// replaced only when it is empty or was written by ecvgrasp (it holds the marker file
// kOutputMarker); anything else is refused up front, so a mistyped --out never deletes a user's
// folder. If the object dies uncommitted, the temporary folder is removed. Commit() swaps a
// previous output for the new one in one rename (RENAME_EXCHANGE), so an interrupted command,
// even one killed outright, leaves the previous output intact; the staging folder a killed
// process leaves behind is removed by the next command writing to the same path.
inline constexpr const char* kOutputMarker = ".ecvgrasp-output";

// Bytes of every regular file under `dir` (the weight of a report page and what it loads).
std::uintmax_t FolderBytes(const std::filesystem::path& dir);

class StagedOutputDir {
 public:
  explicit StagedOutputDir(std::filesystem::path final_dir);
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }
  void Commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

}  // namespace ecvgrasp
