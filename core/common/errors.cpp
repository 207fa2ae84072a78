// SPDX-License-Identifier: MIT
#include "core/common/errors.h"

#include <utility>

namespace ecvgrasp {
namespace {
std::string Compose(const std::string& where, const std::string& field, const std::string& what) {
  std::string out;
  if (!where.empty()) out += where + ": ";
  if (!field.empty()) out += field + ": ";
  return OneLine(out + what);
}
}  // namespace

std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

InputError::InputError(std::string where, std::string field, const std::string& what)
    : std::runtime_error(Compose(where, field, what)),
      where_(std::move(where)),
      field_(std::move(field)) {}

}  // namespace ecvgrasp
