// SPDX-License-Identifier: MIT
// Which files a scene may read. A relative path resolves against the file that names it and
// may not leave the scene root by `..`; a symlink inside the root is followed wherever it
// points (the user put it there). Absolute paths, and relative ones that leave the root, must
// lie inside one of the read-only folders the user allowed (`--scene-root DIR`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ecvgrasp {

struct ScenePaths {
  std::filesystem::path root;                    // absolute; empty: no restriction
  std::vector<std::filesystem::path> read_only;  // absolute; --scene-root folders

  // `full`: absolute and lexically normal (not symlink-resolved).
  bool Allows(const std::filesystem::path& full) const;
  // "leaves the scene root '<root>' (allow a folder with --scene-root DIR)" and the like.
  std::string Refusal(const std::string& what) const;
};

// Absolute and lexically normal, without resolving symlinks.
std::filesystem::path AbsoluteNormal(const std::filesystem::path& p);

}  // namespace ecvgrasp
