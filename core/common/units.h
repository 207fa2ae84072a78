// SPDX-License-Identifier: MIT
// Angle constants, in one place. Options take degrees where a person types them (`_deg`
// fields and documented "deg" units); the code works in radians.
#pragma once

namespace ecvgrasp {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;  // radians per degree
constexpr double kRadToDeg = 180.0 / kPi;  // degrees per radian

}  // namespace ecvgrasp
