// SPDX-License-Identifier: MIT
#include "core/io/json_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "core/common/errors.h"
#include "core/io/read_file.h"

namespace ecvgrasp {

nlohmann::json ReadJsonFile(const std::filesystem::path& file, size_t max_bytes) {
  const std::string text = ReadFileBytes(file, max_bytes);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the offending character; give the line and column an
    // editor shows, and nlohmann's "unexpected ...; expected ..." detail.
    const size_t upto = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(upto), '\n');
    const size_t line_start = upto == 0 ? 0 : text.rfind('\n', upto - 1);
    const long column =
        static_cast<long>(upto -
                          (line_start == std::string::npos || upto == 0 ? 0 : line_start + 1)) +
        1;
    std::string detail = e.what();
    const auto colon = detail.find(": ", detail.find("parse error"));
    detail = colon == std::string::npos ? "" : ": " + detail.substr(colon + 2);
    throw InputError(file.string(), "",
                     fmt::format("malformed JSON at line {}, column {}{}", line, column, detail));
  }
}

double JsonFloat(float v) {
  if (!std::isfinite(v)) return v;
  char text[32];
  const auto written = std::to_chars(text, text + sizeof text, v);
  double d = v;
  const auto read = std::from_chars(text, written.ptr, d);
  // A decimal on the float's rounding boundary could come back as the neighbour: keep v then.
  return read.ec == std::errc() && static_cast<float>(d) == v ? d : v;
}

std::string HundredthsText(double v) {
  if (!std::isfinite(v)) return "nan";
  const double k = std::round(v * 100);  // v in hundredths
  if (!(std::abs(k) < 1e15)) {
    // Far beyond any distance or angle: fmt's fixed form of k / 100, trimmed.
    std::string s = fmt::format("{:.2f}", k / 100);
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    if (s == "-0") s = "0";
    return s;
  }
  // k / 100 as a double lies within 1e-13 of the decimal k / 100, so its fixed two-decimal
  // form (what the fmt branch above writes) is k's digits with a point before the last two:
  // written from the integer directly, a tenth of the time of formatting a double.
  const long long n = static_cast<long long>(k);
  if (n == 0) return "0";
  const unsigned long long a = n < 0 ? 0ULL - static_cast<unsigned long long>(n) : n;
  std::string s = n < 0 ? "-" : "";
  s += std::to_string(a / 100);
  const unsigned hundredths = static_cast<unsigned>(a % 100);
  if (hundredths != 0) {
    s += '.';
    s += static_cast<char>('0' + hundredths / 10);
    if (hundredths % 10 != 0) s += static_cast<char>('0' + hundredths % 10);
  }
  return s;
}

void WriteTextFile(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw WorkError(fmt::format("{}: cannot write file", file.string()));
}

void WriteJsonFile(const std::filesystem::path& file, const nlohmann::json& j, JsonLayout layout) {
  if (layout != JsonLayout::kCompact || !j.is_object() || j.size() < 2) {
    std::string text = j.dump(layout == JsonLayout::kCompact ? -1 : 1);
    text.push_back('\n');
    WriteTextFile(file, text);
    return;
  }
  // A compact object's members dumped side by side (hierarchy.json: the branches' lists):
  // {"key":value,...} in key order is exactly what dump(-1) writes.
  std::vector<nlohmann::json::const_iterator> members;
  for (auto it = j.cbegin(); it != j.cend(); ++it) members.push_back(it);
  std::vector<std::string> parts(members.size());
  std::atomic<size_t> next{0};
  std::exception_ptr failed;
  std::mutex failed_mutex;
  const auto work = [&] {
    for (size_t i; (i = next++) < members.size();) {
      try {
        parts[i] = nlohmann::json(members[i].key()).dump() + ":" + members[i].value().dump();
      } catch (...) {
        std::lock_guard<std::mutex> lock(failed_mutex);
        if (!failed) failed = std::current_exception();
      }
    }
  };
  const size_t helpers =
      std::min<size_t>(members.size(), std::max(1u, std::thread::hardware_concurrency())) - 1;
  std::vector<std::thread> threads;
  for (size_t t = 0; t < helpers; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (failed) std::rethrow_exception(failed);
  std::ofstream out(file, std::ios::binary);
  for (size_t i = 0; i < parts.size(); ++i) out << (i == 0 ? '{' : ',') << parts[i];
  out << "}\n";
  out.close();
  if (!out) throw WorkError(fmt::format("{}: cannot write file", file.string()));
}

}  // namespace ecvgrasp
