// SPDX-License-Identifier: MIT
#include "core/grasp/ega.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/common/errors.h"
#include "core/grasp/predicates.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

// A grasp before inverse kinematics: type, contacts, approach, sources and quality.
struct Candidate {
  EgaType type;
  std::vector<GraspContact> contacts;
  Vector3d approach;
  GraspSource source;
  GraspQuality quality;
};

double MaxDistance(const std::vector<GraspContact>& c) {
  double d = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    for (size_t j = i + 1; j < c.size(); ++j) d = std::max(d, (c[i].point - c[j].point).norm());
  }
  return d;
}

Vector3d Centre(const std::vector<GraspContact>& c) {
  Vector3d s = Vector3d::Zero();
  for (const GraspContact& x : c) s += x.point;
  return s / static_cast<double>(c.size());
}

GraspContact Contact(const Vector3d& p, const Vector3d& n) {
  GraspContact c;
  c.point = p;
  c.normal = n.normalized();
  return c;
}

// Unit in-plane vector perpendicular to `direction`, pointing from `from` towards `to`.
Vector3d InPlaneTowards(const Vector3d& plane_normal, const Vector3d& direction,
                        const Vector3d& from, const Vector3d& to) {
  Vector3d v = plane_normal.cross(direction);
  if (v.norm() < 1e-9) return Vector3d::Zero();
  v.normalize();
  return v.dot(to - from) < 0 ? Vector3d(-v) : v;
}

// ---- Edge EGAs ----

void EdgeCandidates(const GraspInput& in, const GraspOptions& o,
                    std::map<EgaType, EgaCounts>& counts, std::vector<Candidate>& out) {
  const std::vector<Contour>& contours = *in.contours;
  const std::vector<ContourPair>& pairs = *in.contour_pairs;
  // Pinches are one per contour: from its best (most coplanar) non-table pair.
  std::map<int, int> best_pair_of;  // contour -> pair index
  for (size_t k = 0; k < pairs.size(); ++k) {
    const ContourPair& p = pairs[k];
    if (p.on_table) {
      for (EgaType t : {EgaType::kE2Ega1, EgaType::kE2Ega2, EgaType::kE2Ega3}) ++counts[t].table;
      continue;
    }
    for (ContourId c : {p.a, p.b}) {
      auto it = best_pair_of.find(c.value);
      if (it == best_pair_of.end() || p.coplanarity_angle < pairs[it->second].coplanarity_angle) {
        best_pair_of[c.value] = static_cast<int>(k);
      }
    }
  }
  for (size_t k = 0; k < pairs.size(); ++k) {
    const ContourPair& p = pairs[k];
    if (p.on_table) continue;
    const Contour& a = contours[p.a.value];
    const Contour& b = contours[p.b.value];
    const Vector3d n = p.normal.normalized();
    const Vector3d va = InPlaneTowards(n, a.direction, a.centre, b.centre);
    const Vector3d vb = InPlaneTowards(n, b.direction, b.centre, a.centre);
    const Vector3d mid = (a.centre + b.centre) / 2;
    // e2EGA1: encompassing, fingers closing across the common surface from the two contours.
    EgaCounts& e1 = counts[EgaType::kE2Ega1];
    ++e1.candidates;
    const double span = (a.centre - b.centre).norm();
    if (span < o.min_span || span > o.max_span || va.isZero() || vb.isZero()) {
      ++e1.span;
    } else {
      Candidate c{EgaType::kE2Ega1, {Contact(a.centre, va), Contact(b.centre, vb)}, -n, {}, {}};
      c.source.contours = {p.a, p.b};
      c.source.contour_pair = static_cast<int>(k);
      c.quality.feature_size = (a.length + b.length) / 2;
      c.quality.confidence = (a.confidence + b.confidence) / 2;
      c.quality.span = span;
      c.quality.centroid_distance = 0;
      c.quality.normal_agreement = (1 - va.dot(vb)) / 2;
      out.push_back(c);
    }
    // e2EGA2 (pinch straddling the edge, approach as e2EGA1) and e2EGA3 (side pinch, approach
    // along the in-surface normal of the edge, one finger above and one below the surface).
    for (int side = 0; side < 2; ++side) {
      const Contour& e = side == 0 ? a : b;
      const ContourId id = side == 0 ? p.a : p.b;
      if (best_pair_of.at(id.value) != static_cast<int>(k)) continue;
      const Vector3d v = side == 0 ? va : vb;  // into the surface, towards the other contour
      const double w = o.pinch_half_width;
      for (EgaType t : {EgaType::kE2Ega2, EgaType::kE2Ega3}) {
        EgaCounts& cnt = counts[t];
        ++cnt.candidates;
        if (v.isZero()) {
          ++cnt.span;
          continue;
        }
        Candidate c{t, {}, -n, {}, {}};
        if (t == EgaType::kE2Ega2) {
          c.contacts = {Contact(e.centre - w * v, v), Contact(e.centre + w * v, -v)};
        } else {
          c.approach = v;
          c.contacts = {Contact(e.centre + w * n, -n), Contact(e.centre - w * n, n)};
        }
        c.source.contours = {id, side == 0 ? p.b : p.a};
        c.source.contour_pair = static_cast<int>(k);
        c.quality.feature_size = e.length;
        c.quality.confidence = e.confidence;
        c.quality.span = 2 * w;
        c.quality.centroid_distance = (e.centre - mid).norm();
        c.quality.normal_agreement = 1;
        out.push_back(c);
      }
    }
  }
}

// ---- Surface EGAs ----

GraspContact FromSurface(const SurfaceContact& s) {
  GraspContact c;
  c.point = s.point;
  c.normal = s.normal;
  c.region_axis = s.axis;
  c.region_half_length = s.half_length;
  return c;
}

ContactRegion Region(const SurfaceContact& s) { return {s.point, s.normal, s.axis, s.half_length}; }

void SurfaceCandidates(const GraspInput& in, const GraspOptions& o, double beta,
                       std::map<EgaType, EgaCounts>& counts, std::vector<Candidate>& out) {
  for (const Surface& surface : *in.surfaces) {
    if (surface.is_table || surface.on_table) {
      for (EgaType t : {EgaType::kS2Ega1, EgaType::kS3Ega1, EgaType::kS2Ega3}) ++counts[t].table;
      continue;
    }
    const SurfaceContacts sc = ExtractSurfaceContacts(surface, *in.surflings, o.contacts);
    const std::vector<SurfaceContact>& c = sc.contacts;
    const Vector3d& n = sc.plane_normal;
    const double size = std::sqrt(sc.area);
    auto fill = [&](Candidate& k, std::initializer_list<int> idx) {
      k.source.surface = surface.id;
      double conf = 0;
      for (int i : idx) {
        k.contacts.push_back(FromSurface(c[i]));
        k.source.surflings.push_back(c[i].surfling);
        conf += c[i].confidence;
      }
      k.quality.feature_size = size;
      k.quality.confidence = conf / static_cast<double>(idx.size());
      k.quality.span = MaxDistance(k.contacts);
      k.quality.centroid_distance = (Centre(k.contacts) - surface.centroid).norm();
    };
    auto within_span = [&](const SurfaceContact& x, const SurfaceContact& y) {
      const double d = (x.point - y.point).norm();
      return d >= o.min_span && d <= o.max_span;
    };
    // s2EGA1: pairs, constraints in increasing cost: span, friction, region overlap.
    EgaCounts& s2 = counts[EgaType::kS2Ega1];
    for (size_t i = 0; i < c.size(); ++i) {
      for (size_t j = i + 1; j < c.size(); ++j) {
        ++s2.candidates;
        if (!within_span(c[i], c[j])) {
          ++s2.span;
        } else if (!PairNormalsOppose(c[i].point, c[i].normal, c[j].point, c[j].normal, beta)) {
          ++s2.friction;
        } else if (!RegionsOverlap(Region(c[i]), Region(c[j]))) {
          ++s2.region;
        } else {
          Candidate k{EgaType::kS2Ega1, {}, -n, {}, {}};
          fill(k, {static_cast<int>(i), static_cast<int>(j)});
          k.quality.normal_agreement = (1 - c[i].normal.dot(c[j].normal)) / 2;
          out.push_back(k);
        }
      }
    }
    // s3EGA1: triplets: span, positive spanning, common friction-cone intersection.
    EgaCounts& s3 = counts[EgaType::kS3Ega1];
    for (size_t i = 0; i < c.size(); ++i) {
      for (size_t j = i + 1; j < c.size(); ++j) {
        const bool ij = within_span(c[i], c[j]);
        for (size_t k = j + 1; k < c.size(); ++k) {
          ++s3.candidates;
          if (!ij || !within_span(c[i], c[k]) || !within_span(c[j], c[k])) {
            ++s3.span;
          } else if (!PositivelySpanPlane({c[i].normal, c[j].normal, c[k].normal}, n)) {
            ++s3.spanning;
          } else if (!FrictionConesIntersect({c[i].point, c[j].point, c[k].point},
                                             {c[i].normal, c[j].normal, c[k].normal}, n, beta)) {
            ++s3.cones;
          } else {
            Candidate t{EgaType::kS3Ega1, {}, -n, {}, {}};
            fill(t, {static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)});
            t.quality.normal_agreement = 1 - (c[i].normal + c[j].normal + c[k].normal).norm() / 3;
            out.push_back(t);
          }
        }
      }
    }
    // s2EGA3: side pinch on every boundary contact, no further selection.
    EgaCounts& p3 = counts[EgaType::kS2Ega3];
    const double w = o.pinch_half_width;
    for (size_t i = 0; i < c.size(); ++i) {
      ++p3.candidates;
      Candidate k{EgaType::kS2Ega3, {}, c[i].normal, {}, {}};
      fill(k, {static_cast<int>(i)});
      GraspContact above = k.contacts[0], below = k.contacts[0];
      above.point += w * n;
      above.normal = -n;
      below.point -= w * n;
      below.normal = n;
      k.contacts = {above, below};
      k.source.surflings = {c[i].surfling, c[i].surfling};
      k.quality.span = 2 * w;
      k.quality.normal_agreement = 1;
      out.push_back(k);
    }
  }
}

}  // namespace

void GraspOptions::Check() const {
  if (!(mu >= 0 && mu <= 5)) throw InputError("--set", "grasps.mu", "must be in [0, 5]");
  if (!(max_span > 0 && max_span <= 0.5)) {
    throw InputError("--set", "grasps.max_span", "must be in (0, 0.5] m");
  }
  if (!(min_span >= 0 && min_span < max_span)) {
    throw InputError("--set", "grasps.min_span", "must be in [0, max_span)");
  }
  if (!(pinch_half_width >= 0 && pinch_half_width < 0.05)) {
    throw InputError("--set", "grasps.pinch_half_width", "must be in [0, 0.05) m");
  }
  ik.Check("grasps");
  collision.Check("grasps");
  contacts.Check("grasps");
}

GraspSet GenerateGrasps(const GraspInput& in, const HandModel& hand, const GraspOptions& o) {
  o.Check();
  GraspSet set;
  set.frame = "camera";
  for (EgaType t : kAllEgaTypes) set.counts[t] = EgaCounts{};
  std::vector<Candidate> candidates;
  if (o.edge_grasps) {
    if (!in.contours || !in.contour_pairs || in.contour_pairs->empty()) {
      set.notes.push_back("no contour pairs: no edge grasps");
      set.skipped_no_contour_pairs = 1;
    } else {
      EdgeCandidates(in, o, set.counts, candidates);
    }
  }
  if (o.surface_grasps) {
    if (!in.surfaces || !in.surflings || in.surfaces->empty()) {
      set.notes.push_back("no surfaces: no surface grasps");
      set.skipped_no_surfaces = 1;
    } else {
      SurfaceCandidates(in, o, FrictionHalfAngle(o.mu), set.counts, candidates);
    }
  }
  static const std::vector<Texlet> kNoTexlets;
  static const std::vector<LineSegment3D> kNoSegments;
  const VisualScene scene(in.texlets ? *in.texlets : kNoTexlets,
                          in.segments ? *in.segments : kNoSegments, in.table, o.collision);
  for (Candidate& c : candidates) {
    EgaCounts& cnt = set.counts[c.type];
    ++cnt.generated;
    Grasp g;
    g.type = c.type;
    g.fingers = FingerCount(c.type);
    g.approach = c.approach.normalized();
    g.source = c.source;
    g.quality = c.quality;
    std::vector<GraspContactPoint> ik_contacts;
    for (const GraspContact& x : c.contacts) ik_contacts.push_back({x.point, x.normal});
    const GraspHandPose pose =
        SolveGraspPose(hand, g.fingers == 3 ? FingerMode::kThreeFinger : FingerMode::kTwoFinger,
                       ik_contacts, g.approach, o.ik);
    g.contacts = c.contacts;
    for (size_t i = 0; i < g.contacts.size(); ++i) g.contacts[i].finger = pose.finger_of_contact[i];
    g.frame_from_hand = pose.world_from_hand;
    g.preshape = pose.preshape;
    g.contact_q = pose.contact_q;
    g.reachable = pose.reachable;
    if (!g.reachable) {
      ++cnt.unreachable;  // kept and marked: never silently dropped
    } else if (o.check_collisions) {
      if (const auto reason = scene.Check(hand, g.frame_from_hand, g.preshape)) {
        ++(*reason == DiscardReason::kTableCollision ? cnt.collision_table : cnt.collision_visual);
        set.discarded.emplace_back(g, *reason);
        continue;
      }
    }
    ++cnt.kept;
    g.id = static_cast<int>(set.grasps.size());
    set.grasps.push_back(g);
  }
  return set;
}

}  // namespace ecvgrasp
