// SPDX-License-Identifier: MIT
#include "core/io/output_dir.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <string>

#include "core/common/errors.h"

namespace ecvgrasp {

std::uintmax_t FolderBytes(const std::filesystem::path& dir) {
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec)) bytes += it->file_size(ec);
  }
  return bytes;
}

namespace fs = std::filesystem;

namespace {

// ".<name>.partial-<pid>-<n>": the staging folder of process <pid>.
std::string PartialPrefix(const fs::path& final_dir) {
  return "." + final_dir.filename().string() + ".partial-";
}

// Staging folders of `final_dir` left by processes that died before committing (killed, or
// interrupted with Ctrl-C): only folders carrying the marker (or empty), only of processes that
// are gone.
void RemoveStalePartials(const fs::path& final_dir) {
  const std::string prefix = PartialPrefix(final_dir);
  std::error_code ec;
  for (fs::directory_iterator it(final_dir.parent_path(), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0) continue;
    char* end_pid = nullptr;
    const long pid = std::strtol(rest.c_str(), &end_pid, 10);
    if (end_pid != rest.c_str() + dash || pid <= 0) continue;
    const bool alive = kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH;
    std::error_code e2;
    // Empty: killed between creating the folder and writing its marker.
    if (!alive && (fs::exists(it->path() / kOutputMarker, e2) || fs::is_empty(it->path(), e2))) {
      fs::remove_all(it->path(), e2);
    }
  }
}

}  // namespace

StagedOutputDir::StagedOutputDir(fs::path final_dir) : final_(fs::absolute(final_dir)) {
  final_ = final_.lexically_normal();
  if (final_.has_filename() == false) final_ = final_.parent_path();
  const fs::path parent = final_.parent_path();
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!fs::is_directory(final_, ec)) {
      throw InputError("--out", final_.string(), "exists and is not a folder");
    }
    if (!fs::is_empty(final_, ec) && !fs::exists(final_ / kOutputMarker, ec)) {
      throw InputError("--out", final_.string(),
                       "folder exists, is not empty and was not written by ecvgrasp; refusing to "
                       "replace it");
    }
  }
  fs::create_directories(parent, ec);
  if (ec)
    throw InputError("--out", "",
                     fmt::format("cannot create '{}': {}", parent.string(), ec.message()));
  RemoveStalePartials(final_);
  for (int attempt = 0;; ++attempt) {
    staging_ = parent / fmt::format("{}{}-{}", PartialPrefix(final_), getpid(), attempt);
    if (fs::create_directory(staging_, ec)) {
      std::ofstream(staging_ / kOutputMarker) << "written by ecvgrasp; safe to replace\n";
      break;
    }
    if (attempt > 100 || (ec && ec != std::errc::file_exists)) {
      throw InputError("--out", "",
                       fmt::format("cannot create a folder beside '{}'", final_.string()));
    }
  }
}

StagedOutputDir::~StagedOutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedOutputDir::Commit() {
  std::error_code ec;
  if (!fs::exists(final_, ec)) {
    fs::rename(staging_, final_, ec);
    if (ec) {
      throw WorkError(
          fmt::format("cannot move output into '{}': {}", final_.string(), ec.message()));
    }
    committed_ = true;
    return;
  }
  // Replacing a previous output: swap the two folders in one step (Linux renameat2), so there
  // is always a complete output at the final path, then delete the previous one, which now has
  // the staging name (a crash during the delete leaves it to RemoveStalePartials).
  if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    fs::remove_all(staging_, ec);
    return;
  }
  // A filesystem without the exchange: move the previous output aside, then the new one in.
  const fs::path previous =
      final_.parent_path() / fmt::format("{}{}-old", PartialPrefix(final_), getpid());
  fs::rename(final_, previous, ec);
  if (ec) {
    throw WorkError(fmt::format("cannot move the previous output '{}' aside: {}", final_.string(),
                                ec.message()));
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    std::error_code back;
    fs::rename(previous, final_, back);
    throw WorkError(fmt::format("cannot move output into '{}': {}", final_.string(), ec.message()));
  }
  committed_ = true;
  fs::remove_all(previous, ec);
}

}  // namespace ecvgrasp
