// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace ecvgrasp {

// Reads and parses a JSON file; throws InputError naming the file (and the parse position) on
// a missing/unreadable file or malformed JSON.
nlohmann::json ReadJsonFile(const std::filesystem::path& file);

// Writes JSON with 1-space indentation and a trailing newline; numbers are written by
// nlohmann's shortest round-trip form, so equal inputs give byte-identical files.
void WriteJsonFile(const std::filesystem::path& file, const nlohmann::json& j);

// Writes text; throws WorkError on failure.
void WriteTextFile(const std::filesystem::path& file, const std::string& text);

}  // namespace ecvgrasp
