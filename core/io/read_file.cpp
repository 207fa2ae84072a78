// SPDX-License-Identifier: MIT
#include "core/io/read_file.h"

#include <fmt/format.h>

#include <fstream>

#include "core/common/errors.h"

namespace ecvgrasp {

std::string ByteSize(size_t bytes) {
  if (bytes >= (size_t{1} << 20)) return fmt::format("{:.1f} MB", bytes / 1048576.0);
  if (bytes >= (size_t{1} << 10)) return fmt::format("{:.1f} KB", bytes / 1024.0);
  return fmt::format("{} bytes", bytes);
}

std::string ReadFileBytes(const std::filesystem::path& file, size_t max_bytes,
                          const std::string& where, const std::string& field) {
  const std::string w = where.empty() ? file.string() : where;
  // The file is named once: as `where`, as `field`, or else in the message.
  const bool said = where.empty() || field == file.string();
  const std::string named = said ? "" : "'" + file.string() + "' ";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(w, field, named + "file not found or not a regular file");
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(w, field, named + "cannot read the file size");
  if (size > max_bytes) {
    throw InputError(w, field,
                     fmt::format("{}file is {}, more than the {} this reader accepts", named,
                                 ByteSize(size), ByteSize(max_bytes)));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(w, field, named + "cannot open for reading");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<size_t>(in.gcount()));
  // A file that grew since file_size() is read up to what it was then.
  return bytes;
}

}  // namespace ecvgrasp
