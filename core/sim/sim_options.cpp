// SPDX-License-Identifier: MIT
#include "core/sim/sim_options.h"

#include <fmt/format.h>

#include "core/common/errors.h"

namespace ecvgrasp {

namespace {

void Fail(const char* field, const std::string& what) {
  throw InputError("--set", std::string("sim.") + field, what);
}

// lo/hi closed or open as the doc strings of SimOptions::Visit say.
void Range(const char* field, double v, double lo, bool lo_open, double hi, const char* unit) {
  const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    Fail(field,
         fmt::format("must be in {}{}, {}] {}, got {}", lo_open ? "(" : "[", lo, hi, unit, v));
  }
}

}  // namespace

void SimOptions::Check() const {
  Range("time_step", time_step, 1e-5, false, 0.01, "s");
  Range("solver_iterations", solver_iterations, 1, false, 1000, "");
  Range("gravity", gravity, 0, false, 100, "m/s^2");
  Range("contact_erp", contact_erp, 0, false, 1, "");
  Range("margin", margin, 0, false, 0.01, "m");
  Range("rolling_friction", rolling_friction, 0, false, 0.1, "m");
  Range("spinning_friction", spinning_friction, 0, false, 0.1, "m");
  Range("round_segments", round_segments, 8, false, 256, "");
  Range("open_extra_deg", open_extra_deg, 0, false, 90, "deg");
  Range("close_speed_fraction", close_speed_fraction, 0, true, 1, "");
  Range("grip_lead_deg", grip_lead_deg, 0, true, 45, "deg");
  Range("servo_damping_time", servo_damping_time, 0, false, 0.1, "s");
  Range("two_finger_torque_share", two_finger_torque_share, 0, true, 1, "");
  Range("stall_speed_deg", stall_speed_deg, 0, true, 90, "deg/s");
  Range("stall_time", stall_time, 0, true, 10, "s");
  Range("close_timeout", close_timeout, 0, true, 60, "s");
  Range("start_clearance", start_clearance, 0, false, 0.05, "m");
  Range("lift_height", lift_height, 0, true, 1, "m");
  Range("lift_time", lift_time, 0, true, 60, "s");
  Range("hold_time", hold_time, 0, false, 60, "s");
  Range("frame_rate", frame_rate, 0, true, 1000, "Hz");
  Range("max_linear_speed", max_linear_speed, 0, true, 1e6, "m/s");
  Range("max_angular_speed", max_angular_speed, 0, true, 1e6, "rad/s");
  Range("step_budget_factor", step_budget_factor, 1, false, 1000, "");
}

void SceneTrialOptions::Check() const {
  if (max_per_scene < 0 || max_per_scene > 100000) {
    throw InputError("--set", "trials.max_per_scene",
                     fmt::format("must be in [0, 100000] trials, got {}", max_per_scene));
  }
}

}  // namespace ecvgrasp
