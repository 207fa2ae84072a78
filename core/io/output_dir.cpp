// SPDX-License-Identifier: MIT
#include "core/io/output_dir.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>

#include "core/common/errors.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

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
  for (int attempt = 0;; ++attempt) {
    staging_ =
        parent / fmt::format(".{}.partial-{}-{}", final_.filename().string(), getpid(), attempt);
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
  if (fs::exists(final_, ec)) fs::remove_all(final_, ec);
  fs::rename(staging_, final_, ec);
  if (ec)
    throw WorkError(fmt::format("cannot move output into '{}': {}", final_.string(), ec.message()));
  committed_ = true;
}

}  // namespace ecvgrasp
