// SPDX-License-Identifier: MIT
// Why contours join or break (issue 14 item 6): every segment pair the contour grouping
// considered, with its fate (kept, or the test that cut it) and the measured values, and every
// contour pair the relations considered, with its coplanarity angle and colour distance against
// their thresholds. Recorded from the same test functions the branch decides by
// (TestContourLink, EvaluatePair) and the links BuildContours chose, so a record cannot disagree
// with the hierarchy.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/edges/contours.h"
#include "core/edges/relations.h"
#include "core/geometry/camera.h"

namespace ecvgrasp {

struct EdgeLinkRecordOptions {
  // Records every contour link and contour pair decision (edge_links.json beside
  // hierarchy.json and the contour link layer of the scene page).
  bool record = true;

  template <class V>
  void Visit(V&& v) {
    v("record", record, "record every contour link and contour pair decision (edge_links.json)");
  }
  void Check() const {}
};

// A segment link's fate, in the order of the tests (TestContourLink), then the chaining: kept
// (consecutive in a contour), short chain (chosen, but its chain had fewer than
// contours.min_segments segments, or a closed chain was opened there), end taken (passed every
// test, but an end was already linked by a better-scoring link).
enum class ContourLinkFate : std::uint8_t {
  kKept = 0,
  kShortChain,
  kEndTaken,
  kCoincident,
  kDistance,  // beyond max_link_distance and not straight enough for a gap link
  kAngle,
  kDirectionChange,
  kColour,
};
constexpr int kContourLinkFates = 8;
const char* ToString(ContourLinkFate f);

// A contour pair's fate, in the order FindContourPairs tests: centres too close or too far,
// (nearly) collinear, not coplanar, not co-coloured (EvaluatePair), then, off the table, seen
// through (ContourViews::TestBetween: points of other contours between them off their common
// plane); kept: a contour pair.
enum class ContourPairFate : std::uint8_t {
  kKept = 0,
  kDistance,
  kCollinear,
  kCoplanarity,
  kColour,
  kOffPlaneBetween,
};
constexpr int kContourPairFates = 6;
const char* ToString(ContourPairFate f);

struct ContourLinkDecision {
  int a = 0, b = 0;  // segment indices (hierarchy.json's segments3d), a < b
  ContourLinkFate fate = ContourLinkFate::kKept;
  ContourLinkMeasure measure;
};

struct ContourPairDecision {
  ContourId a, b;  // a < b
  ContourPairFate fate = ContourPairFate::kKept;
  ContourRelation relation;
};

struct EdgeLinkDecisions {
  bool recorded = false;
  std::vector<ContourLinkDecision> contour_links;  // every segment pair within reach, (a, b)
  std::vector<ContourPairDecision> contour_pairs;  // every pair of contours, (a, b)
  ContourOptions contour_options;
  RelationOptions relation_options;
  std::array<long, kContourLinkFates> LinkCounts() const;
  std::array<long, kContourPairFates> PairCounts() const;
};

// `chain_links`: BuildContours' chosen links (its `chain_links` output) for these segments and
// contours, built with `contour_options`; relations with `relation_options` on `rig`.
EdgeLinkDecisions RecordEdgeLinkDecisions(const std::vector<LineSegment3D>& segments,
                                          const std::vector<Contour>& contours,
                                          const std::vector<std::array<int, 2>>& chain_links,
                                          const StereoRig& rig,
                                          const ContourOptions& contour_options,
                                          const RelationOptions& relation_options);

// edge_links.json: {"format": "ecvgrasp-edge-links/1", "contour_links": {...}, "contour_pairs":
// {...}}, each with "fates" (names by code), "thresholds" {fate: {option, value, unit}},
// "counts" per fate plus "considered", "columns" and "rows" (one space-separated string per
// decision, values rounded to 0.01; a contour pair cut by distance or collinearity has only the
// columns measured before its cut, and only a pair tested for what lies between it (not on the
// table, coplanar and co-coloured) has points_between and off_plane_between).
nlohmann::json EdgeLinkDecisionsToJson(const EdgeLinkDecisions& d);

}  // namespace ecvgrasp
