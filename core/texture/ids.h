// SPDX-License-Identifier: MIT
// Typed ids of the texture hierarchy: an index into the result's vector of that feature, or -1.
#pragma once

#include <ostream>

namespace ecvgrasp {

template <class Tag>
struct TypedId {
  int value = -1;  // index into the owning vector; -1 = none

  constexpr TypedId() = default;
  constexpr explicit TypedId(int v) : value(v) {}
  constexpr bool valid() const { return value >= 0; }
  constexpr bool operator==(const TypedId& o) const { return value == o.value; }
  constexpr bool operator!=(const TypedId& o) const { return value != o.value; }
  constexpr bool operator<(const TypedId& o) const { return value < o.value; }
};

template <class Tag>
std::ostream& operator<<(std::ostream& os, const TypedId<Tag>& id) {
  return os << id.value;
}

using TexletId = TypedId<struct TexletTag>;
using SurflingId = TypedId<struct SurflingTag>;
using SurfaceId = TypedId<struct SurfaceTag>;

}  // namespace ecvgrasp
