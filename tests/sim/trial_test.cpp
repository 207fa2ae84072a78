// SPDX-License-Identifier: MIT
// The trial protocol on small scene files (tests/data/sim): grasps that should hold do, with
// no slip; grasps in empty air miss; a palm in the table is a collision; a corner grasp slips
// or fails; friction is Coulomb's; trials are deterministic; absurd physics is a
// sim_failure, not a crash.
#include "core/sim/trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/common/units.h"
#include "core/scene/scene_loader.h"
#include "core/sim/trial_internal.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

const HandModel& Hand() {
  static const HandModel hand = MakeSdh2();
  return hand;
}

SimSceneModel Model(const std::string& file, const SimOptions& options = {}) {
  SceneLoadOptions load;
  load.texels_per_metre = 50;  // no part in physics
  return MakeSimSceneModel(LoadScene(testing::SourceDir() / "tests/data/sim" / file, load),
                           options);
}

// Top grasps: the hand's +z (approach) points down the world's -z, its +x (thumb towards
// fingers 1 and 3) along world +x.
Eigen::Isometry3d TopDown() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}

// Two-finger grasp across a box standing at the origin: contacts on its +-x faces at the top
// edge, centred at (x, y); the trial's IK places the hand (tips 2 cm past the contacts).
TrialGrasp AcrossBox(double half_width, double top, double x = 0, double y = 0) {
  TrialGrasp g;
  g.id = 1;
  g.type = "test2";
  g.fingers = 2;
  g.world_from_hand = TopDown();
  g.contacts = {{{x - half_width, y, top}, {1, 0, 0}}, {{x + half_width, y, top}, {-1, 0, 0}}};
  return g;
}

// Three-finger grasp around a standing can: contacts 120 deg apart at height z.
TrialGrasp AroundCan(double radius, double z, double x = 0, double y = 0) {
  TrialGrasp g;
  g.id = 2;
  g.type = "test3";
  g.fingers = 3;
  g.world_from_hand = TopDown();
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * kPi * k / 3 + kPi;
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
    g.contacts.push_back({radius * n + Eigen::Vector3d(x, y, z), -n});
  }
  return g;
}

TEST(Trial, CentredTwoFingerGraspAcrossA6cmBoxLiftsItWithNoSlip) {
  const TrialRun run = RunTrial(Model("box6.json"), Hand(), AcrossBox(0.03, 0.12), {});
  const TrialResult& r = run.result;
  EXPECT_EQ(r.outcome, TrialOutcome::kNoSlip) << r;
  EXPECT_GE(r.q_lift, 0.95) << r;
  EXPECT_EQ(r.object, 0);
  EXPECT_GE(r.fingers_in_contact, 2);
  // The object rose with the palm: 12 cm within 5 mm.
  EXPECT_NEAR(r.palm_displacement.z(), 0.12, 1e-6) << r;
  EXPECT_NEAR(r.object_displacement.z(), 0.12, 0.005) << r;
  EXPECT_TRUE(r.success());
}

TEST(Trial, ThreeFingerGraspAroundACanSucceeds) {
  const TrialRun run = RunTrial(Model("can.json"), Hand(), AroundCan(0.033, 0.09), {});
  EXPECT_TRUE(run.result.success()) << run.result;
  EXPECT_EQ(run.result.fingers_in_contact, 3) << run.result;
  EXPECT_NEAR(run.result.object_displacement.z(), 0.12, 0.01) << run.result;
}

TEST(Trial, TheSameGraspsMoved20cmAwayFromEveryObjectMiss) {
  for (const auto& [scene, grasp] : {std::pair{"box6.json", AcrossBox(0.03, 0.12, 0.2, 0)},
                                     std::pair{"can.json", AroundCan(0.033, 0.09, 0, -0.2)}}) {
    const TrialRun run = RunTrial(Model(scene), Hand(), grasp, {});
    EXPECT_EQ(run.result.outcome, TrialOutcome::kMiss) << scene << ": " << run.result;
    EXPECT_EQ(run.result.q_lift, 0);
    EXPECT_FALSE(run.result.success());
  }
}

TEST(Trial, APalmThroughTheTableIsACollision) {
  TrialGrasp g;
  g.fingers = 2;
  g.world_from_hand = TopDown();
  g.world_from_hand.translation() = Eigen::Vector3d(0.3, 0.2, 0.02);  // palm housing 74 mm tall
  g.preshape = JointVector::Zero();
  const TrialRun run = RunTrial(Model("box6.json"), Hand(), g, {});
  EXPECT_EQ(run.result.outcome, TrialOutcome::kCollision) << run.result;
  EXPECT_NE(run.result.detail.find("table"), std::string::npos) << run.result.detail;
  EXPECT_EQ(run.result.sim_seconds, 0);
  EXPECT_EQ(run.frames.frames.size(), 1u);  // the start pose, for the report
}

TEST(Trial, AGraspOnTheVeryCornerOfABoxSlipsOrFails) {
  // Contacts at the box's top corner (x = +-3 cm, y = +4.5 cm): one finger of the pair and half
  // of the thumb's pad overlap the box, 4.5 cm off its centre of mass.
  const TrialRun run = RunTrial(Model("box6.json"), Hand(), AcrossBox(0.03, 0.12, 0, 0.045), {});
  EXPECT_TRUE(run.result.q_lift < 0.9 || run.result.outcome == TrialOutcome::kMiss ||
              run.result.outcome == TrialOutcome::kCollision)
      << run.result;
  std::cout << "corner grasp: " << run.result << "\n";
}

TEST(Trial, ContactsOutOfReachAreUnreachable) {
  const TrialRun run = RunTrial(Model("box6.json"), Hand(), AcrossBox(0.25, 0.12), {});
  EXPECT_EQ(run.result.outcome, TrialOutcome::kUnreachable) << run.result;
  TrialGrasp g = AcrossBox(0.03, 0.12);
  g.preshape = JointVector::Constant(2.0);  // beyond every joint limit
  EXPECT_EQ(RunTrial(Model("box6.json"), Hand(), g, {}).result.outcome, TrialOutcome::kUnreachable);
}

TEST(Trial, AHeldObjectDriftsLessThan5mmRelativeToThePalmDuringA2sHold) {
  SimOptions options;
  options.hold_time = 2.0;
  for (const auto& [scene, grasp] : {std::pair{"box6.json", AcrossBox(0.03, 0.12)},
                                     std::pair{"can.json", AroundCan(0.033, 0.09)}}) {
    const TrialRun run = RunTrial(Model(scene, options), Hand(), grasp, options);
    ASSERT_TRUE(run.result.success()) << scene << ": " << run.result;
    EXPECT_LT(run.result.hold_drift, 0.005) << scene << ": " << run.result;
    std::cout << scene << " drift over a 2 s hold: " << run.result.hold_drift * 1000 << " mm\n";
  }
}

TEST(Trial, FrictionIsCoulombs) {
  // Two-finger grasp across the 6 cm box, lifted, then the box's mass raised in 50 g steps
  // every 0.3 s until it slides: it must start to slide within 30% of the mass Coulomb
  // friction holds, 2 mu F / g with F the normal force per side (the hand's total normal
  // force on the box is 2F) measured just before.
  SimOptions options;
  options.step_budget_factor = 20;  // this test holds far longer than a trial
  const SimSceneModel model = Model("box6.json", options);
  const double mu = model.objects[0].friction;
  const TrialGrasp grasp = AcrossBox(0.03, 0.12);
  const GraspHandPose pose = SolveGraspPose(Hand(), FingerMode::kTwoFinger, grasp.contacts,
                                            -Eigen::Vector3d::UnitZ(), GraspIkOptions{});
  ASSERT_TRUE(pose.reachable);
  internal::Trial trial(model, Hand(), options, pose.world_from_hand, pose.preshape,
                        FingerMode::kTwoFinger);
  TrialResult r;
  trial.CheckStartCollision();
  const int object = trial.Close(r);
  trial.Lift(object, r);
  ASSERT_GE(r.q_lift, 0.9) << r;

  btRigidBody* body = trial.bodies().objects[object];
  const btVector3 unit_inertia(1 / body->getInvInertiaDiagLocal().x(),
                               1 / body->getInvInertiaDiagLocal().y(),
                               1 / body->getInvInertiaDiagLocal().z());
  const double unit = body->getInvMass();
  double predicted = 0, slipped_at = 0;
  for (double mass = model.objects[0].mass; mass < 5.0; mass += 0.05) {
    body->setMassProps(mass, unit_inertia * unit * mass);
    auto palm_from_object = [&] {
      return trial.hand().WorldFromHand().inverse() *
             trial.bodies().WorldFromObject(object).translation();
    };
    const Eigen::Vector3d before = palm_from_object();
    double normal = 0;
    int plastic = 0;
    const int steps = 300;
    for (int s = 0; s < steps; ++s) {
      trial.UpdateServos(false);
      trial.Step(TrialPhase::kHold, trial.lifted_pose(), Eigen::Vector3d::Zero());
      const internal::ObjectContacts c =
          internal::HandObjectContacts(trial.world(), trial.hand(), trial.bodies());
      normal += c.normal_force.count(object) ? c.normal_force.at(object) : 0;
      plastic += c.plastic_points.count(object) ? c.plastic_points.at(object) : 0;
    }
    if ((palm_from_object() - before).norm() > 0.002) {
      slipped_at = mass;
      break;
    }
    EXPECT_EQ(plastic, 0) << "the box should touch the rubber pads only, mu = " << mu;
    const double per_side = normal / steps / 2;
    predicted = 2 * mu * per_side / options.gravity;
  }
  std::cout << "Coulomb: slides at " << slipped_at << " kg; 2 mu F / g = " << predicted
            << " kg (mu " << mu << ", F " << predicted * options.gravity / (2 * mu)
            << " N per side)\n";
  ::testing::Test::RecordProperty("slip_mass_kg", std::to_string(slipped_at));
  ::testing::Test::RecordProperty("coulomb_mass_kg", std::to_string(predicted));
  ASSERT_GT(slipped_at, 0) << "never slid";
  EXPECT_NEAR(slipped_at, predicted, 0.3 * predicted);
}

TEST(Trial, TheSameTrialTwiceGivesIdenticalResultsAndFrames) {
  const SimSceneModel model = Model("can.json");
  const TrialRun a = RunTrial(model, Hand(), AroundCan(0.033, 0.09), {});
  const TrialRun b = RunTrial(model, Hand(), AroundCan(0.033, 0.09), {});
  EXPECT_EQ(a.result, b.result);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_GT(a.frames.frames.size(), 10u);
}

// The scene loader refuses such masses (scenes/README.md, Bounds: [0.001, 1000] kg); a scene
// built in code can still carry them, and the simulation must end in sim_failure, not crash.
TEST(Trial, AbsurdMassesAreASimFailureNotACrash) {
  for (const double mass : {1e308, 1e-310}) {
    SceneLoadOptions load;
    load.texels_per_metre = 50;
    Scene scene = LoadScene(testing::SourceDir() / "tests/data/sim/box6.json", load);
    scene.objects.at(0).mass = mass;
    const TrialRun run = RunTrial(MakeSimSceneModel(scene, {}), Hand(), AcrossBox(0.03, 0.12), {});
    EXPECT_EQ(run.result.outcome, TrialOutcome::kSimFailure) << mass << " kg: " << run.result;
    EXPECT_FALSE(run.result.detail.empty());
    EXPECT_STREQ(VisGraBName(run.result.outcome, run.result.detail), "SimulationFailure");
  }
  // A sound scene after them runs as usual.
  EXPECT_TRUE(RunTrial(Model("box6.json"), Hand(), AcrossBox(0.03, 0.12), {}).result.success());
}

TEST(Trial, OutcomeClassesAndVisGraBNames) {
  EXPECT_EQ(OutcomeOfLift(1.0), TrialOutcome::kNoSlip);
  EXPECT_EQ(OutcomeOfLift(0.9), TrialOutcome::kNoSlip);
  EXPECT_EQ(OutcomeOfLift(0.8999), TrialOutcome::kLowSlip);
  EXPECT_EQ(OutcomeOfLift(0.5), TrialOutcome::kLowSlip);
  EXPECT_EQ(OutcomeOfLift(0.4999), TrialOutcome::kHighSlip);
  EXPECT_EQ(OutcomeOfLift(0.2), TrialOutcome::kHighSlip);
  EXPECT_EQ(OutcomeOfLift(0.1999), TrialOutcome::kDrop);
  EXPECT_TRUE(IsSuccess(TrialOutcome::kLowSlip));
  EXPECT_FALSE(IsSuccess(TrialOutcome::kHighSlip));
  EXPECT_STREQ(VisGraBName(TrialOutcome::kHighSlip, ""), "ObjectSlipped");
  EXPECT_STREQ(VisGraBName(TrialOutcome::kSimFailure, "step budget of 10 steps exceeded"),
               "TimeOut");
  EXPECT_STREQ(VisGraBName(TrialOutcome::kUnreachable, ""), "InvKinFailure");
}

TEST(Trial, AStepBeyondTheBudgetEndsTheTrialAsATimeOut) {
  SimOptions options;
  options.step_budget_factor = 1.0;  // budget = (close_timeout + lift_time + hold_time) / dt
  const SimSceneModel model = Model("box6.json", options);
  internal::Trial trial(model, Hand(), options, TopDown() * Eigen::Translation3d(0, 0, -0.5),
                        JointVector::Zero(), FingerMode::kTwoFinger);
  const long budget = std::lround((options.close_timeout + options.lift_time + options.hold_time) /
                                  options.time_step);
  long steps = 0;
  try {
    for (; steps < 2 * budget; ++steps) {
      trial.Step(TrialPhase::kHold, TopDown() * Eigen::Translation3d(0, 0, -0.5),
                 Eigen::Vector3d::Zero());
    }
    ADD_FAILURE() << "no time-out after " << steps << " steps";
  } catch (const internal::TrialStop& stop) {
    EXPECT_EQ(stop.outcome, TrialOutcome::kSimFailure);
    EXPECT_STREQ(VisGraBName(stop.outcome, stop.detail), "TimeOut") << stop.detail;
    EXPECT_NEAR(steps, budget, 2);
  }
}

}  // namespace
}  // namespace ecvgrasp
