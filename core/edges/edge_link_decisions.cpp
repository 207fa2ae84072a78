// SPDX-License-Identifier: MIT
#include "core/edges/edge_link_decisions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>

#include "core/common/units.h"
#include "core/geometry/colour.h"
#include "core/io/json_file.h"

namespace ecvgrasp {

const char* ToString(ContourLinkFate f) {
  switch (f) {
    case ContourLinkFate::kKept:
      return "kept";
    case ContourLinkFate::kShortChain:
      return "short chain";
    case ContourLinkFate::kEndTaken:
      return "end taken";
    case ContourLinkFate::kCoincident:
      return "coincident";
    case ContourLinkFate::kDistance:
      return "distance";
    case ContourLinkFate::kAngle:
      return "angle";
    case ContourLinkFate::kDirectionChange:
      return "direction change";
    case ContourLinkFate::kColour:
      return "colour";
  }
  return "?";
}

const char* ToString(ContourPairFate f) {
  switch (f) {
    case ContourPairFate::kKept:
      return "kept";
    case ContourPairFate::kDistance:
      return "distance";
    case ContourPairFate::kCollinear:
      return "collinear";
    case ContourPairFate::kCoplanarity:
      return "coplanarity angle";
    case ContourPairFate::kColour:
      return "colour";
    case ContourPairFate::kOffPlaneBetween:
      return "off-plane between";
  }
  return "?";
}

namespace {

template <int N, class List>
std::array<long, N> Count(const List& list) {
  std::array<long, N> n{};
  for (const auto& l : list) ++n[static_cast<int>(l.fate)];
  return n;
}

// Shortest text of v rounded to 0.01 ("0.5", "12.34").
std::string Num(double v) { return HundredthsText(v); }

nlohmann::json Threshold(const char* option, double value, const char* unit) {
  return {{"option", option}, {"value", value}, {"unit", unit}};
}

template <int N, class Fate>
nlohmann::json Counts(const std::array<long, N>& n, long total) {
  nlohmann::json c = nlohmann::json::object();
  for (int f = 0; f < N; ++f) {
    if (n[f] > 0) c[ToString(static_cast<Fate>(f))] = n[f];
  }
  c["considered"] = total;
  return c;
}

template <int N, class Fate>
nlohmann::json Fates() {
  nlohmann::json f = nlohmann::json::array();
  for (int i = 0; i < N; ++i) f.push_back(ToString(static_cast<Fate>(i)));
  return f;
}

}  // namespace

std::array<long, kContourLinkFates> EdgeLinkDecisions::LinkCounts() const {
  return Count<kContourLinkFates>(contour_links);
}
std::array<long, kContourPairFates> EdgeLinkDecisions::PairCounts() const {
  return Count<kContourPairFates>(contour_pairs);
}

EdgeLinkDecisions RecordEdgeLinkDecisions(const std::vector<LineSegment3D>& segments,
                                          const std::vector<Contour>& contours,
                                          const std::vector<std::array<int, 2>>& chain_links,
                                          const StereoRig& rig,
                                          const ContourOptions& contour_options,
                                          const RelationOptions& relation_options) {
  EdgeLinkDecisions d;
  d.recorded = true;
  d.contour_options = contour_options;
  d.relation_options = relation_options;
  const int n = static_cast<int>(segments.size());
  std::set<std::pair<int, int>> consecutive;
  for (const Contour& c : contours) {
    for (size_t k = 1; k < c.segments.size(); ++k) {
      consecutive.insert(std::minmax(c.segments[k - 1], c.segments[k]));
    }
  }
  auto linked = [&](int i, int j) {
    return static_cast<size_t>(i) < chain_links.size() &&
           (chain_links[i][0] == j || chain_links[i][1] == j);
  };
  std::vector<Eigen::Vector3f> lab_l(n), lab_r(n);
  for (int i = 0; i < n; ++i) {
    lab_l[i] = LinearRgbToLab(segments[i].colour_left);
    lab_r[i] = LinearRgbToLab(segments[i].colour_right);
  }
  // Every pair within reach: sorted by x, a pair farther apart in x than the largest reach is
  // beyond it.
  const double reach = ContourLinkReach(segments, contour_options);
  std::vector<int> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(),
            [&](int p, int q) { return segments[p].position.x() < segments[q].position.x(); });
  for (int s = 0; s < n; ++s) {
    const int p = by_x[s];
    for (int t = s + 1; t < n; ++t) {
      const int q = by_x[t];
      if (segments[q].position.x() - segments[p].position.x() > reach) break;
      const int i = std::min(p, q), j = std::max(p, q);
      ContourLinkDecision l;
      l.a = i;
      l.b = j;
      const ContourLinkTest test = TestContourLink(segments[i], segments[j], lab_l[i], lab_r[i],
                                                   lab_l[j], lab_r[j], contour_options, &l.measure);
      switch (test) {
        case ContourLinkTest::kFar:
          continue;
        case ContourLinkTest::kCoincident:
          l.fate = ContourLinkFate::kCoincident;
          break;
        case ContourLinkTest::kAngle:
        case ContourLinkTest::kTurn:
          // Beyond max_link_distance only a straight gap link may join: the distance cut it.
          l.fate = l.measure.gap                     ? ContourLinkFate::kDistance
                   : test == ContourLinkTest::kAngle ? ContourLinkFate::kAngle
                                                     : ContourLinkFate::kDirectionChange;
          break;
        case ContourLinkTest::kColour:
          l.fate = ContourLinkFate::kColour;
          break;
        case ContourLinkTest::kPass:
          l.fate = consecutive.count({i, j}) ? ContourLinkFate::kKept
                   : linked(i, j)            ? ContourLinkFate::kShortChain
                                             : ContourLinkFate::kEndTaken;
          break;
      }
      d.contour_links.push_back(l);
    }
  }
  std::sort(d.contour_links.begin(), d.contour_links.end(),
            [](const ContourLinkDecision& x, const ContourLinkDecision& y) {
              return x.a != y.a ? x.a < y.a : x.b < y.b;
            });
  const std::vector<bool> on_table = ContoursOnTable(contours, rig, relation_options);
  const ContourViews views(contours, segments);
  for (size_t i = 0; i < contours.size(); ++i) {
    for (size_t j = i + 1; j < contours.size(); ++j) {
      ContourPairDecision p;
      p.a = std::min(contours[i].id, contours[j].id);
      p.b = std::max(contours[i].id, contours[j].id);
      p.relation = EvaluatePair(contours[i], contours[j], rig, relation_options);
      ContourRelation& r = p.relation;
      if (r.degenerate) {
        const bool in_range = r.distance >= relation_options.min_distance &&
                              r.distance <= relation_options.max_distance && r.distance >= 1e-9;
        // In range and still degenerate: (nearly) collinear.
        p.fate = in_range ? ContourPairFate::kCollinear : ContourPairFate::kDistance;
      } else if (!r.coplanar) {
        p.fate = ContourPairFate::kCoplanarity;
      } else if (!r.cocoloured) {
        p.fate = ContourPairFate::kColour;
      } else if (!(on_table[i] || on_table[j])) {
        views.TestBetween(i, j, relation_options, r);
        if (r.seen_through) p.fate = ContourPairFate::kOffPlaneBetween;
      }
      d.contour_pairs.push_back(p);
    }
  }
  std::sort(d.contour_pairs.begin(), d.contour_pairs.end(),
            [](const ContourPairDecision& x, const ContourPairDecision& y) {
              return x.a != y.a ? x.a < y.a : x.b < y.b;
            });
  return d;
}

nlohmann::json EdgeLinkDecisionsToJson(const EdgeLinkDecisions& d) {
  const ContourOptions& co = d.contour_options;
  const RelationOptions& ro = d.relation_options;
  nlohmann::json link_thresholds = {
      {"distance",
       Threshold("contours.max_link_distance", co.max_link_distance, "segment lengths")},
      {"depth noise", Threshold("contours.noise_sigmas", co.noise_sigmas, "depth sigmas")},
      {"angle", Threshold("contours.max_link_angle", co.max_link_angle, "deg")},
      {"direction change",
       Threshold("contours.max_direction_change", co.max_direction_change, "deg")},
      {"colour", Threshold("contours.max_colour_distance", co.max_colour_distance, "Delta E")},
      {"short chain", Threshold("contours.min_segments", co.min_segments, "segments")},
      {"gap",
       {{"distance",
         Threshold("contours.max_gap_distance", co.max_gap_distance, "segment lengths")},
        {"angle", Threshold("contours.max_gap_angle", co.max_gap_angle, "deg")}}}};
  nlohmann::json link_rows = nlohmann::json::array();
  for (const ContourLinkDecision& l : d.contour_links) {
    const ContourLinkMeasure& m = l.measure;
    link_rows.push_back(fmt::format("{} {} {} {} {} {} {} {}", l.a, l.b, static_cast<int>(l.fate),
                                    m.gap ? 1 : 0, Num(m.distance),
                                    Num(std::max(m.angle_a, m.angle_b) * kRadToDeg),
                                    Num(m.turn * kRadToDeg), Num(m.colour)));
  }
  nlohmann::json pair_thresholds = {
      {"distance",
       {{"option", "relations.min_distance, relations.max_distance"},
        {"value", fmt::format("[{}, {}]", ro.min_distance * 1000, ro.max_distance * 1000)},
        {"unit", "mm"}}},
      {"collinear", Threshold("relations.min_joining_angle", ro.min_joining_angle, "deg")},
      {"coplanarity angle",
       Threshold("relations.max_coplanarity_angle", ro.max_coplanarity_angle, "deg")},
      {"colour", Threshold("relations.max_colour_distance", ro.max_colour_distance, "Delta E")},
      {"off-plane between",
       {{"option", "relations.between_min_points"},
        {"value", ro.between_min_points},
        {"unit", "points"},
        {"off_plane",
         Threshold("relations.between_max_off_plane", ro.between_max_off_plane * 1000, "mm")},
        {"noise",
         Threshold("relations.between_noise_sigmas", ro.between_noise_sigmas, "depth sigmas")}}}};
  nlohmann::json pair_rows = nlohmann::json::array();
  for (const ContourPairDecision& p : d.contour_pairs) {
    const ContourRelation& r = p.relation;
    std::string row = fmt::format("{} {} {} {}", p.a.value, p.b.value, static_cast<int>(p.fate),
                                  Num(r.distance * 1000));
    if (p.fate != ContourPairFate::kDistance) row += " " + Num(r.joining_angle * kRadToDeg);
    if (!r.degenerate) {
      row += " " + Num(r.coplanarity_angle * kRadToDeg) + " " + Num(r.colour_distance);
    }
    if (r.between_tested) row += fmt::format(" {} {}", r.points_between, r.off_plane_between);
    pair_rows.push_back(std::move(row));
  }
  return {{"format", "ecvgrasp-edge-links/1"},
          {"contour_links",
           {{"about",
             "every pair of 3D line segments within max(contours.max_link_distance, "
             "max_gap_distance) segment lengths, widened in quadrature by contours.noise_sigmas of "
             "the pair's depth_sigma; indices into hierarchy.json's segments3d; gap 1: beyond the "
             "link radius, where only a straight link (max_gap_angle) may join"},
            {"fates", Fates<kContourLinkFates, ContourLinkFate>()},
            {"thresholds", link_thresholds},
            {"counts", Counts<kContourLinkFates, ContourLinkFate>(
                           d.LinkCounts(), static_cast<long>(d.contour_links.size()))},
            {"columns", {"a", "b", "fate", "gap", "distance", "angle_deg", "turn_deg", "colour"}},
            {"rows", std::move(link_rows)}}},
          {"contour_pairs",
           {{"about",
             "every pair of contours; ids index hierarchy.json's contours; a pair cut by distance "
             "has no further columns, one cut as collinear no coplanarity or colour; only a "
             "coplanar, co-coloured pair off the table has points_between (points of other "
             "contours inside the left-image quadrilateral of its ends) and off_plane_between (of "
             "them, off its common plane by more than relations.between_max_off_plane, widened by "
             "between_noise_sigmas of their depth noise)"},
            {"fates", Fates<kContourPairFates, ContourPairFate>()},
            {"thresholds", pair_thresholds},
            {"counts", Counts<kContourPairFates, ContourPairFate>(
                           d.PairCounts(), static_cast<long>(d.contour_pairs.size()))},
            {"columns",
             {"a", "b", "fate", "distance_mm", "joining_angle_deg", "coplanarity_angle_deg",
              "colour", "points_between", "off_plane_between"}},
            {"rows", std::move(pair_rows)}}}};
}

}  // namespace ecvgrasp
