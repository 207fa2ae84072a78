// SPDX-License-Identifier: MIT
#include "core/scene/scene_paths.h"

#include <fmt/format.h>

namespace ecvgrasp {
namespace fs = std::filesystem;

namespace {

bool LexicallyInside(const fs::path& file, const fs::path& dir) {
  const fs::path rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != ".." && !rel.is_absolute();
}

fs::path CanonicalOrNormal(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? AbsoluteNormal(p) : c;
}

}  // namespace

fs::path AbsoluteNormal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

bool ScenePaths::Allows(const fs::path& full) const {
  if (root.empty()) return true;
  if (LexicallyInside(full, root)) return true;
  // The same file through resolved symlinks (a root that is itself reached by a symlink).
  const fs::path real = CanonicalOrNormal(full);
  if (LexicallyInside(real, CanonicalOrNormal(root))) return true;
  for (const fs::path& dir : read_only) {
    if (LexicallyInside(full, dir) || LexicallyInside(real, CanonicalOrNormal(dir))) return true;
  }
  return false;
}

std::string ScenePaths::Refusal(const std::string& what) const {
  std::string allowed;
  for (const fs::path& dir : read_only) allowed += fmt::format(", '{}'", dir.string());
  return fmt::format(
      "{} leaves the scene root '{}'{}; to read files from another folder, allow it with "
      "--scene-root DIR",
      what, root.string(), allowed.empty() ? "" : " and the allowed folders" + allowed);
}

}  // namespace ecvgrasp
