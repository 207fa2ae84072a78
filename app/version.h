// SPDX-License-Identifier: MIT
#pragma once

namespace ecvgrasp {
inline constexpr const char* kVersion = "0.1.0";
}  // namespace ecvgrasp
