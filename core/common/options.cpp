// SPDX-License-Identifier: MIT
#include "core/common/options.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace ecvgrasp {

OptionOverride ParseOverride(const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
      dot + 1 == eq || eq + 1 == text.size()) {
    throw InputError("--set", text, "expected stage.option=value");
  }
  OptionOverride o;
  o.stage = text.substr(0, dot);
  o.name = text.substr(dot + 1, eq - dot - 1);
  o.value = text.substr(eq + 1);
  return o;
}

void ParseOptionValue(const std::string& qualified, const std::string& text, bool& out) {
  if (text == "true" || text == "1" || text == "on") {
    out = true;
  } else if (text == "false" || text == "0" || text == "off") {
    out = false;
  } else {
    throw InputError("--set", qualified, fmt::format("expected true/false, got '{}'", text));
  }
}

void ParseOptionValue(const std::string& qualified, const std::string& text, int& out) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || v < -2147483647L || v > 2147483647L) {
    throw InputError("--set", qualified, fmt::format("expected an integer, got '{}'", text));
  }
  out = static_cast<int>(v);
}

void ParseOptionValue(const std::string& qualified, const std::string& text, double& out) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    throw InputError("--set", qualified, fmt::format("expected a finite number, got '{}'", text));
  }
  out = v;
}

void ParseOptionValue(const std::string& qualified, const std::string& text, float& out) {
  double v = 0;
  ParseOptionValue(qualified, text, v);
  out = static_cast<float>(v);
}

void ParseOptionDoc(const std::string& doc, OptionInfo& info) {
  std::string text = doc;
  const auto in = text.rfind("; in ");
  if (in != std::string::npos) {
    info.range = text.substr(in + 5);
    text = text.substr(0, in);
  }
  // A unit is a short prefix before ": " (never the whole sentence).
  const auto colon = text.find(": ");
  if (colon != std::string::npos && colon <= 32) {
    info.unit = text.substr(0, colon);
    text = text.substr(colon + 2);
  }
  info.meaning = text;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

void CheckAllOverridesUsed(const std::vector<OptionOverride>& overrides,
                           const std::vector<std::string>& known_stages) {
  for (const OptionOverride& o : overrides) {
    if (o.used) continue;
    if (std::find(known_stages.begin(), known_stages.end(), o.stage) == known_stages.end()) {
      throw InputError(
          "--set", o.stage + "." + o.name,
          fmt::format("unknown stage '{}' (stages: {})", o.stage, JoinNames(known_stages)));
    }
  }
}

}  // namespace ecvgrasp
