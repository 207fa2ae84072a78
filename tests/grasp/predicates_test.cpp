// SPDX-License-Identifier: MIT
// The EGA selection predicates on hand-built cases, each with its expected answer and why.
#include "core/grasp/predicates.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/units.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

const double kBeta = std::atan(0.5);  // mu = 0.5: beta = 26.565 deg
const Vector3d kZ(0, 0, 1);

Vector3d Dir(double deg) { return {std::cos(deg * kDegToRad), std::sin(deg * kDegToRad), 0}; }

TEST(PairNormalsOppose, AcceptsWithinPiPlusMinusBetaAndRejectsBeyond) {
  const Vector3d a(0, 0, 0), b(0.05, 0, 0);
  // Exactly antiparallel, facing each other: yes.
  EXPECT_TRUE(PairNormalsOppose(a, Dir(0), b, Dir(180), kBeta));
  // The angle between the normals 160 deg (pi - 20 deg, inside the 26.6 deg cone): yes.
  EXPECT_TRUE(PairNormalsOppose(a, Dir(0), b, Dir(200), kBeta));
  EXPECT_TRUE(PairNormalsOppose(a, Dir(0), b, Dir(160), kBeta));
  // 150 deg (30 deg off): no.
  EXPECT_FALSE(PairNormalsOppose(a, Dir(0), b, Dir(210), kBeta));
  // Just inside and just outside the cone's edge.
  const double beta_deg = kBeta * kRadToDeg;
  EXPECT_TRUE(PairNormalsOppose(a, Dir(0), b, Dir(180 + beta_deg - 1e-4), kBeta));
  EXPECT_FALSE(PairNormalsOppose(a, Dir(0), b, Dir(180 + beta_deg + 1e-4), kBeta));
  // The tilt can be shared between both contacts: 13 + 13 deg = 26 deg < 26.6: yes.
  EXPECT_TRUE(PairNormalsOppose(a, Dir(13), b, Dir(180 - 13), kBeta));
  // Antiparallel but pointing away from each other: no.
  EXPECT_FALSE(PairNormalsOppose(a, Dir(180), b, Dir(0), kBeta));
  // Parallel (both push the same way): no.
  EXPECT_FALSE(PairNormalsOppose(a, Dir(0), b, Dir(0), kBeta));
  // mu = 0: only exact antiparallel normals pass.
  EXPECT_TRUE(PairNormalsOppose(a, Dir(0), b, Dir(180), 0.0));
  EXPECT_FALSE(PairNormalsOppose(a, Dir(0), b, Dir(181), 0.0));
}

TEST(PairNormalsOppose, DegenerateInputsNeverPass) {
  const Vector3d a(0, 0, 0), b(0.05, 0, 0);
  EXPECT_FALSE(PairNormalsOppose(a, Vector3d::Zero(), b, Dir(180), kBeta));  // zero normal
  EXPECT_FALSE(PairNormalsOppose(a, Dir(0), b, Vector3d::Zero(), kBeta));
  EXPECT_FALSE(PairNormalsOppose(a, Dir(0), a, Dir(180), kBeta));  // coincident contacts
  // Normals perpendicular to the joining line (both "sideways"): not pointing at each other.
  EXPECT_FALSE(PairNormalsOppose(a, Dir(90), b, Dir(-90), kBeta));
}

ContactRegion Region(Vector3d p, Vector3d n, Vector3d axis, double half) {
  return {p, n, axis, half};
}

TEST(RegionsOverlap, FacingEdgesOverlapWhenTheLateralOffsetIsWithinTheHalfLengths) {
  const Vector3d y(0, 1, 0);
  const ContactRegion a = Region({0, 0, 0}, Dir(0), y, 0.01);
  // Opposite edge 5 cm away, shifted 15 mm along the boundary: 15 <= 10 + 10 mm: yes.
  EXPECT_TRUE(RegionsOverlap(a, Region({0.05, 0.015, 0}, Dir(180), y, 0.01)));
  // Shifted 25 mm: 25 > 20 mm: no.
  EXPECT_FALSE(RegionsOverlap(a, Region({0.05, 0.025, 0}, Dir(180), y, 0.01)));
  // Shifted exactly 20 mm: the ends touch, inclusive: yes.
  EXPECT_TRUE(RegionsOverlap(a, Region({0.05, 0.02, 0}, Dir(180), y, 0.01)));
  // A 2 mm region against a 30 mm one, 25 mm apart laterally: 25 <= 2 + 30: yes.
  EXPECT_TRUE(RegionsOverlap(Region({0, 0, 0}, Dir(0), y, 0.002),
                             Region({0.05, 0.025, 0}, Dir(180), y, 0.03)));
}

TEST(RegionsOverlap, OblongAndOneSidedCases) {
  const ContactRegion a = Region({0, 0, 0}, Dir(0), Vector3d(0, 1, 0), 0.005);
  const Vector3d slanted(0.6, 0.8, 0);
  // b's 20 mm half length along (0.6, 0.8) covers 16 mm of a's axis: offset 20 <= 5 + 16: a
  // projects onto b.
  const ContactRegion b_long = Region({0.05, 0.02, 0}, Dir(180), slanted, 0.02);
  EXPECT_TRUE(RegionProjectsOnto(a, b_long));
  // With a 10 mm half length it covers 8 mm: 20 > 5 + 8, and b projected onto a misses it too
  // (a lies 46 mm along b's axis, beyond 10 + 0.8 * 5 mm): no overlap.
  const ContactRegion b_short = Region({0.05, 0.02, 0}, Dir(180), slanted, 0.01);
  EXPECT_FALSE(RegionProjectsOnto(a, b_short));
  EXPECT_FALSE(RegionProjectsOnto(b_short, a));
  EXPECT_FALSE(RegionsOverlap(a, b_short));
  // Regions project forward only: b behind a (pushing towards a) is reached by b's projection
  // but not by a's.
  const ContactRegion behind = Region({-0.05, 0, 0}, Dir(0), Vector3d(0, 1, 0), 0.005);
  EXPECT_FALSE(RegionProjectsOnto(a, behind));
  EXPECT_TRUE(RegionProjectsOnto(behind, a));
}

TEST(RegionsOverlap, DegenerateInputs) {
  const Vector3d y(0, 1, 0);
  // Zero-length axis or normal: no region, no overlap.
  EXPECT_FALSE(RegionsOverlap(Region({0, 0, 0}, Dir(0), Vector3d::Zero(), 0.01),
                              Region({0.05, 0, 0}, Dir(180), Vector3d::Zero(), 0.01)));
  EXPECT_FALSE(RegionsOverlap(Region({0, 0, 0}, Vector3d::Zero(), y, 0.01),
                              Region({0.05, 0, 0}, Vector3d::Zero(), y, 0.01)));
  // Point regions (zero half length) exactly facing each other: yes; 1 mm aside: no.
  EXPECT_TRUE(
      RegionsOverlap(Region({0, 0, 0}, Dir(0), y, 0), Region({0.05, 0, 0}, Dir(180), y, 0)));
  EXPECT_FALSE(
      RegionsOverlap(Region({0, 0, 0}, Dir(0), y, 0), Region({0.05, 0.001, 0}, Dir(180), y, 0)));
  // Coincident regions: neither lies forward of the other: no.
  EXPECT_FALSE(
      RegionsOverlap(Region({0, 0, 0}, Dir(0), y, 0.01), Region({0, 0, 0}, Dir(180), y, 0.01)));
}

TEST(PositivelySpanPlane, HandBuiltTriplets) {
  // 120 deg apart: yes, in either order.
  EXPECT_TRUE(PositivelySpanPlane({Dir(0), Dir(120), Dir(240)}, kZ));
  EXPECT_TRUE(PositivelySpanPlane({Dir(240), Dir(120), Dir(0)}, kZ));
  // Gaps 179, 91, 90 deg: all below 180: yes.
  EXPECT_TRUE(PositivelySpanPlane({Dir(0), Dir(179), Dir(270)}, kZ));
  // 0, 90, 174 deg all within a half plane (gap 186 deg): no.
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(90), Dir(174)}, kZ));
  // Two opposite and one perpendicular: they span only a half plane (-y unreachable): no.
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(180), Dir(90)}, kZ));
  // Out-of-plane components are projected away: tilted 120 deg star: yes.
  EXPECT_TRUE(PositivelySpanPlane(
      {Vector3d(1, 0, 0.5), Vector3d(-0.5, 0.866, -0.7), Vector3d(-0.5, -0.866, 0.2)}, kZ));
}

TEST(PositivelySpanPlane, DegenerateInputsNeverPass) {
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(0), Dir(180)}, kZ));            // collinear
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(0), Dir(0)}, kZ));              // coincident
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Vector3d::Zero(), Dir(240)}, kZ));  // zero normal
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(120), kZ}, kZ));  // one along the plane normal
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(120), Dir(240)}, Vector3d::Zero()));
}

// Contacts on a circle of radius 4 cm at the given angles, pushing towards the centre.
std::array<Vector3d, 3> OnCircle(double a0, double a1, double a2) {
  return {0.04 * Dir(a0), 0.04 * Dir(a1), 0.04 * Dir(a2)};
}

TEST(FrictionConesIntersect, HandBuiltTriplets) {
  const auto p = OnCircle(0, 120, 240);
  const std::array<Vector3d, 3> inward = {-Dir(0), -Dir(120), -Dir(240)};
  // Normals through the centre: the rays meet there even without friction: yes.
  EXPECT_TRUE(FrictionConesIntersect(p, inward, kZ, 0.0));
  EXPECT_TRUE(FrictionConesIntersect(p, inward, kZ, kBeta));
  // Pushing outwards: the cones run apart: no.
  const std::array<Vector3d, 3> outward = {Dir(0), Dir(120), Dir(240)};
  EXPECT_FALSE(FrictionConesIntersect(p, outward, kZ, kBeta));
  // Two contacts 10 cm apart on the x axis pushing up (+y), one at (5, 5) cm pushing down.
  // With beta = 0.2 rad the upward cones only meet above y = 0.05 / tan(0.2) = 24.7 cm, out of
  // reach of the downward cone (y <= 5 cm): no. With beta = 0.8 rad they meet from
  // y = 4.85 cm, where the downward cone still is: yes.
  const std::array<Vector3d, 3> q = {Vector3d(0, 0, 0), Vector3d(0.1, 0, 0),
                                     Vector3d(0.05, 0.05, 0)};
  const std::array<Vector3d, 3> n = {Dir(90), Dir(90), Dir(-90)};
  EXPECT_FALSE(FrictionConesIntersect(q, n, kZ, 0.2));
  EXPECT_TRUE(FrictionConesIntersect(q, n, kZ, 0.8));
  // Three parallel upward cones on a line meet far above: yes (this test alone does not ask
  // for opposing normals; positive spanning does).
  const std::array<Vector3d, 3> row = {Vector3d(0, 0, 0), Vector3d(0.05, 0, 0),
                                       Vector3d(0.1, 0, 0)};
  EXPECT_TRUE(FrictionConesIntersect(row, {Dir(90), Dir(90), Dir(90)}, kZ, 0.3));
  EXPECT_FALSE(PositivelySpanPlane({Dir(90), Dir(90), Dir(90)}, kZ));
  // Rays without friction that miss each other's crossing: (0,0) along +x, (0.1,0) along +y,
  // (0, 0.1) along -y: the first two cross at (0.1, 0)... which is the apex of the second and
  // not on the third (x = 0): no.
  EXPECT_FALSE(FrictionConesIntersect({Vector3d(0, 0, 0), Vector3d(0.1, 0, 0), Vector3d(0, 0.1, 0)},
                                      {Dir(0), Dir(90), Dir(-90)}, kZ, 0.0));
}

TEST(FrictionConesIntersect, DegenerateInputsNeverPass) {
  const auto p = OnCircle(0, 120, 240);
  const std::array<Vector3d, 3> inward = {-Dir(0), -Dir(120), -Dir(240)};
  EXPECT_FALSE(FrictionConesIntersect({p[0], p[0], p[2]}, inward, kZ, kBeta));  // coincident
  EXPECT_FALSE(FrictionConesIntersect(p, {inward[0], Vector3d::Zero(), inward[2]}, kZ, kBeta));
  EXPECT_FALSE(FrictionConesIntersect(p, {inward[0], kZ, inward[2]}, kZ, kBeta));  // off-plane
  EXPECT_FALSE(FrictionConesIntersect(p, inward, Vector3d::Zero(), kBeta));
  EXPECT_FALSE(FrictionConesIntersect(p, inward, kZ, kPi / 2));  // no pointed cone
  // Collinear contacts: the outer two push along the line towards each other, the middle one
  // sideways. The middle contact lies on both outer cones' axes, so the three cones share that
  // point: yes (positive spanning is what rejects this triplet).
  EXPECT_TRUE(FrictionConesIntersect({Vector3d(0, 0, 0), Vector3d(0.05, 0, 0), Vector3d(0.1, 0, 0)},
                                     {Dir(0), Dir(90), Dir(180)}, kZ, 0.1));
  EXPECT_FALSE(PositivelySpanPlane({Dir(0), Dir(90), Dir(180)}, kZ));
}

}  // namespace
}  // namespace ecvgrasp
