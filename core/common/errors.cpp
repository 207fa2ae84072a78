// SPDX-License-Identifier: MIT
#include "core/common/errors.h"

#include <utility>

namespace ecvgrasp {
namespace {
std::string Compose(const std::string& where, const std::string& field, const std::string& what) {
  std::string out;
  if (!where.empty()) out += where + ": ";
  if (!field.empty()) out += field + ": ";
  return out + what;
}
}  // namespace

InputError::InputError(std::string where, std::string field, const std::string& what)
    : std::runtime_error(Compose(where, field, what)),
      where_(std::move(where)),
      field_(std::move(field)) {}

}  // namespace ecvgrasp
