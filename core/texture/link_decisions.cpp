// SPDX-License-Identifier: MIT
#include "core/texture/link_decisions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/geometry/colour.h"
#include "core/io/json_file.h"

namespace ecvgrasp {

const char* ToString(LinkFate f) {
  switch (f) {
    case LinkFate::kKept:
      return "kept";
    case LinkFate::kDistance:
      return "distance";
    case LinkFate::kNormalAngle:
      return "normal angle";
    case LinkFate::kStep:
      return "step";
    case LinkFate::kSeam:
      return "seam";
    case LinkFate::kColour:
      return "colour";
    case LinkFate::kPlaneDistance:
      return "plane distance";
  }
  return "?";
}

namespace {

template <class List>
std::array<long, kLinkFates> Count(const List& links) {
  std::array<long, kLinkFates> n{};
  for (const auto& l : links) ++n[static_cast<int>(l.fate)];
  return n;
}

// Shortest text of v rounded to 0.01 ("0.5", "12.34").
std::string Num(double v) { return HundredthsText(v); }

nlohmann::json Threshold(const char* option, double value, const char* unit) {
  return {{"option", option}, {"value", value}, {"unit", unit}};
}

}  // namespace

std::array<long, kLinkFates> LinkDecisions::TexletCounts() const { return Count(texlet_links); }
std::array<long, kLinkFates> LinkDecisions::SurflingCounts() const { return Count(surfling_links); }

LinkDecisions RecordLinkDecisions(const std::vector<Texlet>& texlets,
                                  const std::vector<Surfling>& surflings, const HexGrid& grid,
                                  const StereoRig& rig, const TexletOptions& texlet_options,
                                  const SurflingOptions& surfling_options,
                                  const SurfaceOptions& surface_options) {
  LinkDecisions d;
  d.recorded = true;
  d.texlet_options = texlet_options;
  d.surfling_options = surfling_options;
  d.surface_options = surface_options;
  std::vector<Eigen::Vector3f> lab(texlets.size());
  for (size_t i = 0; i < texlets.size(); ++i) lab[i] = LinearRgbToLab(texlets[i].colour);
  for (const Texlet& t : texlets) {
    std::array<int, kHexDirections> others{};
    int n = 0;
    for (TexletId j : t.grid_neighbours) {
      if (j.valid() && t.id < j) others[n++] = j.value;
    }
    std::sort(others.begin(), others.begin() + n);
    for (int k = 0; k < n; ++k) {
      const Texlet& o = texlets[others[k]];
      TexletLinkDecision l;
      l.a = t.id;
      l.b = o.id;
      l.delta_e = (lab[t.id.value] - lab[o.id.value]).norm();
      const TexletLinkTest test = TestTexletLink(t, o, grid, rig, texlet_options, &l.measure);
      const bool linked = std::binary_search(t.neighbours.begin(), t.neighbours.end(), o.id);
      if (test == TexletLinkTest::kDistance) {
        l.fate = LinkFate::kDistance;
      } else if (test == TexletLinkTest::kNormalAngle) {
        l.fate = LinkFate::kNormalAngle;
      } else if (test == TexletLinkTest::kStep) {
        l.fate = LinkFate::kStep;
      } else if (!linked) {
        l.fate = LinkFate::kSeam;  // the only cut after the 3D tests (CutLinksAcrossSeams)
      } else if (l.delta_e > surfling_options.colour_delta_e) {
        l.fate = LinkFate::kColour;
      }
      d.texlet_links.push_back(l);
    }
  }
  for (const auto& [a, b] : NeighbouringSurflings(texlets)) {
    SurflingLinkDecision l;
    l.a = a;
    l.b = b;
    const SurflingLinkTest test = TestSurflingLink(surflings[a.value], surflings[b.value], grid,
                                                   rig, surface_options, &l.measure);
    if (test == SurflingLinkTest::kNormalAngle) l.fate = LinkFate::kNormalAngle;
    if (test == SurflingLinkTest::kPlaneDistance) l.fate = LinkFate::kPlaneDistance;
    if (test == SurflingLinkTest::kStep) l.fate = LinkFate::kStep;
    d.surfling_links.push_back(l);
  }
  return d;
}

nlohmann::json LinkDecisionsToJson(const LinkDecisions& d) {
  const TexletOptions& to = d.texlet_options;
  const SurflingOptions& so = d.surfling_options;
  const SurfaceOptions& fo = d.surface_options;
  nlohmann::json fates = nlohmann::json::array();
  for (int f = 0; f < kLinkFates; ++f) fates.push_back(ToString(static_cast<LinkFate>(f)));
  nlohmann::json texlet_thresholds = {
      {"distance", Threshold("texlets.link_max_spacings", to.link_max_spacings, "grid spacings")},
      {"normal angle", Threshold("texlets.link_max_angle_deg", to.link_max_angle_deg, "deg")},
      {"step",
       Threshold("texlets.link_max_step_spacings", to.link_max_step_spacings, "grid spacings")},
      {"colour", Threshold("surflings.colour_delta_e", so.colour_delta_e, "CIELAB Delta E")}};
  nlohmann::json surfling_thresholds = {
      {"normal angle", Threshold("surfaces.max_normal_angle_deg", fo.max_normal_angle_deg, "deg")},
      {"plane distance", Threshold("surfaces.max_plane_distance_spacings",
                                   fo.max_plane_distance_spacings, "grid spacings")},
      {"step", Threshold("surfaces.max_step_spacings", fo.max_step_spacings, "grid spacings")}};
  auto counts = [](const std::array<long, kLinkFates>& n, long total) {
    nlohmann::json c = nlohmann::json::object();
    for (int f = 0; f < kLinkFates; ++f) {
      if (n[f] > 0) c[ToString(static_cast<LinkFate>(f))] = n[f];
    }
    c["considered"] = total;
    return c;
  };
  nlohmann::json texlet_rows = nlohmann::json::array();
  for (const TexletLinkDecision& l : d.texlet_links) {
    texlet_rows.push_back(fmt::format("{} {} {} {} {} {} {}", l.a.value, l.b.value,
                                      static_cast<int>(l.fate), Num(l.measure.distance_spacings),
                                      Num(l.measure.angle_deg), Num(l.measure.step_spacings),
                                      Num(l.delta_e)));
  }
  nlohmann::json surfling_rows = nlohmann::json::array();
  for (const SurflingLinkDecision& l : d.surfling_links) {
    surfling_rows.push_back(fmt::format("{} {} {} {} {} {}", l.a.value, l.b.value,
                                        static_cast<int>(l.fate), Num(l.measure.angle_deg),
                                        Num(l.measure.plane_distance_spacings),
                                        Num(l.measure.step_spacings)));
  }
  return {
      {"format", "ecvgrasp-links/1"},
      {"fates", fates},
      {"texlet_links",
       {{"about", "every pair of grid-neighbouring texlets; texlet ids index hierarchy.json"},
        {"thresholds", texlet_thresholds},
        {"counts", counts(d.TexletCounts(), static_cast<long>(d.texlet_links.size()))},
        {"columns",
         {"a", "b", "fate", "distance_spacings", "angle_deg", "step_spacings", "delta_e"}},
        {"rows", std::move(texlet_rows)}}},
      {"surfling_links",
       {{"about", "every pair of neighbouring surflings; surfling ids index hierarchy.json"},
        {"thresholds", surfling_thresholds},
        {"counts", counts(d.SurflingCounts(), static_cast<long>(d.surfling_links.size()))},
        {"columns", {"a", "b", "fate", "angle_deg", "plane_distance_spacings", "step_spacings"}},
        {"rows", std::move(surfling_rows)}}}};
}

}  // namespace ecvgrasp
