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

  // Doc strings read "unit: meaning; in [lo, hi]", the range Check() enforces.
  template <class V>
  void Visit(V&& v) {
    v("time_step", time_step, "s: fixed physics step; in [1e-5, 0.01]");
    v("solver_iterations", solver_iterations,
      "iterations: sequential-impulse iterations per step; in [1, 1000]");
    v("gravity", gravity, "m/s^2: gravity along -z; in [0, 100]");
    v("contact_erp", contact_erp, "1: fraction of a penetration corrected per step; in [0, 1]");
    v("margin", margin, "m: collision margin of every shape; in [0, 0.01]");
    v("rolling_friction", rolling_friction, "m: rolling resistance lever arm; in [0, 0.1]");
    v("spinning_friction", spinning_friction, "m: torsional friction lever arm; in [0, 0.1]");
    v("round_segments", round_segments,
      "sides: polygon of revolution solids' convex pieces; in [8, 256]");
    v("open_extra_deg", open_extra_deg,
      "deg: proximal joints opened beyond the pre-shape at the start; in [0, 90]");
    v("close_speed_fraction", close_speed_fraction,
      "1: closing speed as a fraction of each joint's maximum; in (0, 1]");
    v("grip_lead_deg", grip_lead_deg,
      "deg: servo reference lead (stiffness = grip torque / lead); in (0, 45]");
    v("servo_damping_time", servo_damping_time, "s: servo damping / stiffness; in [0, 0.1]");
    v("two_finger_torque_share", two_finger_torque_share,
      "1: fraction of max torque for fingers 1 and 3 in two-finger grasps; in (0, 1]");
    v("curl_distal", curl_distal,
      "distal joints close too (else they keep the pads parallel to the approach)");
    v("stall_speed_deg", stall_speed_deg, "deg/s: a joint slower than this is stalled; in (0, 90]");
    v("stall_time", stall_time, "s: all stalled this long = stable; in (0, 10]");
    v("close_timeout", close_timeout, "s: no stable grasp by then = miss; in (0, 60]");
    v("start_clearance", start_clearance,
      "m: start-pose distance counted as collision; in [0, 0.05]");
    v("lift_height", lift_height, "m: lift distance; in (0, 1]");
    v("lift_time", lift_time, "s: lift duration; in (0, 60]");
    v("hold_time", hold_time, "s: hold after lifting; in [0, 60]");
    v("frame_rate", frame_rate, "Hz: recorded frames; in (0, 1000]");
    v("max_linear_speed", max_linear_speed, "m/s: any body faster = sim_failure; in (0, 1e6]");
    v("max_angular_speed", max_angular_speed,
      "rad/s: any body spinning faster = sim_failure; in (0, 1e6]");
    v("step_budget_factor", step_budget_factor,
      "1: steps allowed / the protocol's nominal steps; in [1, 1000]");
  }
  void Check() const;  // throws InputError("--set", "sim.<field>", ...)
};

// Which of a scene's own grasps `report` simulates (`--set trials.*`).
struct SceneTrialOptions {
  // Trials cost about a second of CPU each; a scene with more grasps than this has them taken
  // round-robin over its grasp types (SelectTrialGrasps, core/sim/trial_grasps.h).
  int max_per_scene = 60;

  template <class V>
  void Visit(V&& v) {
    v("max_per_scene", max_per_scene,
      "trials: most grasps simulated per scene, taken round-robin over the types when a scene "
      "has more (0 = no trials); in [0, 100000]");
  }
  void Check() const;  // throws InputError("--set", "trials.<field>", ...)
};

}  // namespace ecvgrasp
