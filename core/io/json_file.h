// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace ecvgrasp {

// Files above this size are refused before parsing (a parsed number array takes about 16x its
// text in memory). Readers of small formats (scenes, models) pass a lower limit.
inline constexpr size_t kMaxJsonFileBytes = size_t{256} << 20;

// Reads and parses a JSON file; throws InputError naming the file (and the parse position) on
// a missing/unreadable/too large file or malformed JSON.
nlohmann::json ReadJsonFile(const std::filesystem::path& file,
                            size_t max_bytes = kMaxJsonFileBytes);

// kIndented: 1-space indentation, for the small files people read (options, grasps, summaries);
// kCompact: no whitespace at all, for the megabytes of records (hierarchy.json, links.json).
enum class JsonLayout { kIndented, kCompact };

// Writes JSON in `layout` with a trailing newline; numbers are written by nlohmann's shortest
// round-trip form, so equal inputs give byte-identical files.
void WriteJsonFile(const std::filesystem::path& file, const nlohmann::json& j,
                   JsonLayout layout = JsonLayout::kIndented);

// A float quantity for a JSON file: the double nearest its shortest decimal form, so the file
// says 0.5233927 instead of the float's binary expansion 0.5233926773071289 (nlohmann writes
// doubles) and a reader gets the same float back.
double JsonFloat(float v);

// Shortest text of v rounded to 0.01: "0.5", "12.34", "-3", "0" (never "-0"), "nan" for a
// non-finite v. The link records' distances and angles.
std::string HundredthsText(double v);

// Writes text; throws WorkError on failure.
void WriteTextFile(const std::filesystem::path& file, const std::string& text);

}  // namespace ecvgrasp
