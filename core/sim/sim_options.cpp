// SPDX-License-Identifier: MIT
#include "core/sim/sim_options.h"

#include <fmt/format.h>

#include "core/common/errors.h"

namespace ecvgrasp {

namespace {

void Fail(const char* field, const std::string& what) {
  throw InputError("--set", std::string("sim.") + field, what);
}

void Positive(const char* field, double v, const char* unit) {
  if (!(v > 0)) Fail(field, fmt::format("must be > 0 {}, got {}", unit, v));
}

void NonNegative(const char* field, double v, const char* unit) {
  if (!(v >= 0)) Fail(field, fmt::format("must be >= 0 {}, got {}", unit, v));
}

}  // namespace

void SimOptions::Check() const {
  if (!(time_step >= 1e-5 && time_step <= 0.01)) {
    Fail("time_step", fmt::format("must be in [1e-5, 0.01] s, got {}", time_step));
  }
  if (!(solver_iterations >= 1 && solver_iterations <= 1000)) {
    Fail("solver_iterations", fmt::format("must be in [1, 1000], got {}", solver_iterations));
  }
  NonNegative("gravity", gravity, "m/s^2");
  if (!(contact_erp >= 0 && contact_erp <= 1)) Fail("contact_erp", "must be in [0, 1]");
  if (!(margin >= 0 && margin <= 0.01)) Fail("margin", "must be in [0, 0.01] m");
  NonNegative("rolling_friction", rolling_friction, "m");
  NonNegative("spinning_friction", spinning_friction, "m");
  if (!(round_segments >= 8 && round_segments <= 256)) {
    Fail("round_segments", fmt::format("must be in [8, 256], got {}", round_segments));
  }
  if (!(open_extra_deg >= 0 && open_extra_deg <= 90)) Fail("open_extra_deg", "must be in [0, 90]");
  if (!(close_speed_fraction > 0 && close_speed_fraction <= 1)) {
    Fail("close_speed_fraction", "must be in (0, 1]");
  }
  if (!(grip_lead_deg > 0 && grip_lead_deg <= 45)) Fail("grip_lead_deg", "must be in (0, 45]");
  NonNegative("servo_damping_time", servo_damping_time, "s");
  if (!(two_finger_torque_share > 0 && two_finger_torque_share <= 1)) {
    Fail("two_finger_torque_share", "must be in (0, 1]");
  }
  Positive("stall_speed_deg", stall_speed_deg, "deg/s");
  Positive("stall_time", stall_time, "s");
  Positive("close_timeout", close_timeout, "s");
  if (!(start_clearance >= 0 && start_clearance <= 0.05)) {
    Fail("start_clearance", "must be in [0, 0.05] m");
  }
  Positive("lift_height", lift_height, "m");
  Positive("lift_time", lift_time, "s");
  NonNegative("hold_time", hold_time, "s");
  if (!(frame_rate > 0 && frame_rate <= 1000)) Fail("frame_rate", "must be in (0, 1000] Hz");
  Positive("max_linear_speed", max_linear_speed, "m/s");
  Positive("max_angular_speed", max_angular_speed, "rad/s");
  if (!(step_budget_factor >= 1)) Fail("step_budget_factor", "must be >= 1");
}

}  // namespace ecvgrasp
