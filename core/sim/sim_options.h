// SPDX-License-Identifier: MIT
// Options of the grasp trials (stage name "sim" for --set): the physics (fixed step, fixed
// solver settings, materials) and the protocol (DESIGN section 8: opening, closing, lifting,
// recording, failure limits). One flat list so `--set sim.<field>=value` reaches every one.
#pragma once

#include "core/common/options.h"

namespace ecvgrasp {

struct SimOptions {
  // --- Physics. Fixed step and fixed solver settings: the same inputs give the same
  // trajectory bit for bit (no random solver order, no sleeping, no wall clock).
  double time_step = 0.001;         // s: one Bullet step
  int solver_iterations = 40;       // sequential-impulse iterations per step
  double gravity = 9.81;            // m/s^2, along -z of the world
  double contact_erp = 0.2;         // [0,1]: fraction of a penetration corrected per step
  double margin = 0.0005;           // m: collision margin of every shape (Bullet's 4 cm default
                                    // would round a 6 cm box into a pebble)
  double rolling_friction = 1e-4;   // m: rolling resistance lever arm (lets spinning apply)
  double spinning_friction = 1e-3;  // m: torsional friction lever arm of a contact patch
  // Materials: the scene gives each object's Coulomb coefficient against the rubber-like
  // fingertips; the hand's plastic parts scale it by core/hand's plastic/rubber ratio
  // (0.4 / 0.7, RobWork's table). Pairs without the hand use the geometric mean.
  int round_segments = 32;  // polygon sides of revolution solids' convex pieces

  // --- Protocol.
  // deg: start with the proximal joints this much more open than the pre-shape (the distal
  // ones compensate, keeping the pads' orientation). core/hand's grasp pre-shapes are already
  // opened beyond the contacts (the paper's "opened a bit further"), hence 0.
  double open_extra_deg = 0.0;
  double close_speed_fraction = 1.0;  // of each joint's maximum speed while closing
  // Joint servos (see core/sim/hand_body.h): a finger's reference leads its joint by at most
  // this angle, so the stiffness is grip torque / lead and a blocked finger pushes with its
  // grip torque; damping = stiffness x servo_damping_time.
  double grip_lead_deg = 3.0;         // deg
  double servo_damping_time = 0.002;  // s
  // In the two-finger mode fingers 1 and 3 together form the jaw opposite the thumb, so each
  // gets this fraction of its maximum torque and the two jaws push equally (with the full
  // torque each, the pair would shove the object and the thumb back to its joint limit).
  double two_finger_torque_share = 0.5;
  // The distal joints close too (curling fingers) instead of keeping each distal link
  // parallel to the approach (SDHLibrary's parallel grip: the pads meet the surface squarely).
  bool curl_distal = false;
  double stall_speed_deg = 3.0;    // deg/s: a closing joint below this speed is stalled
  double stall_time = 0.06;        // s: all closing joints stalled this long = stable (if contact)
  double close_timeout = 2.5;      // s: closing longer than this without a stable grasp = miss
  double start_clearance = 0.0;    // m: a hand part nearer than this to the table or an object
                                   // at the start pose is a `collision` (0: touching counts)
  double lift_height = 0.12;       // m: palm displacement along +z during the lift
  double lift_time = 0.8;          // s: duration of the lift (smooth, zero speed at both ends)
  double hold_time = 0.3;          // s: hold after the lift (recorded; drift is reported)
  double frame_rate = 30.0;        // Hz: recorded body poses for animations
  double max_linear_speed = 20.0;  // m/s: any body faster = sim_failure (runaway)
  double max_angular_speed = 300.0;  // rad/s: any body spinning faster = sim_failure
  double step_budget_factor = 1.5;   // steps allowed = factor x the protocol's nominal steps

  template <class V>
  void Visit(V&& v) {
    v("time_step", time_step, "s: fixed physics step");
    v("solver_iterations", solver_iterations, "sequential-impulse iterations per step");
    v("gravity", gravity, "m/s^2 along -z");
    v("contact_erp", contact_erp, "[0,1]: penetration fraction corrected per step");
    v("margin", margin, "m: collision margin of every shape");
    v("rolling_friction", rolling_friction, "m: rolling resistance lever arm");
    v("spinning_friction", spinning_friction, "m: torsional friction lever arm");
    v("round_segments", round_segments, "sides of revolution solids' convex pieces");
    v("open_extra_deg", open_extra_deg, "deg: extra opening of the start pose");
    v("close_speed_fraction", close_speed_fraction, "of max joint speed while closing");
    v("grip_lead_deg", grip_lead_deg, "deg: servo reference lead (stiffness = torque / lead)");
    v("servo_damping_time", servo_damping_time, "s: servo damping / stiffness");
    v("two_finger_torque_share", two_finger_torque_share,
      "fraction of max torque for fingers 1 and 3 in two-finger grasps");
    v("curl_distal", curl_distal, "distal joints close too (else they keep the pads square)");
    v("stall_speed_deg", stall_speed_deg, "deg/s: stalled joint speed");
    v("stall_time", stall_time, "s: stalled this long = stable");
    v("close_timeout", close_timeout, "s: no stable grasp by then = miss");
    v("start_clearance", start_clearance, "m: start-pose distance counted as collision");
    v("lift_height", lift_height, "m: lift distance");
    v("lift_time", lift_time, "s: lift duration");
    v("hold_time", hold_time, "s: hold after lifting");
    v("frame_rate", frame_rate, "Hz: recorded frames");
    v("max_linear_speed", max_linear_speed, "m/s: runaway limit");
    v("max_angular_speed", max_angular_speed, "rad/s: runaway limit");
    v("step_budget_factor", step_budget_factor, "steps allowed / nominal steps");
  }
  void Check() const;  // throws InputError("--set", "sim.<field>", ...)
};

}  // namespace ecvgrasp
