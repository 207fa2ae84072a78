// SPDX-License-Identifier: MIT
// Bounded reading of input files: one place that refuses what is not a regular file (a FIFO
// would block, /dev/zero never ends) and what is larger than its reader can sensibly hold.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace ecvgrasp {

// The whole content of `file`, at most `max_bytes` long. Throws InputError(where, field, what)
// naming the file when it is missing, not a regular file, unreadable or too large; `where`
// empty means the file's own path (the file is quoted in the message unless `where` or `field`
// is its path).
std::string ReadFileBytes(const std::filesystem::path& file, size_t max_bytes,
                          const std::string& where = "", const std::string& field = "");

// "12.5 MB", "3 KB", "17 bytes": sizes in messages.
std::string ByteSize(size_t bytes);

}  // namespace ecvgrasp
