// SPDX-License-Identifier: MIT
#include "core/edges/matching.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>
#include <unordered_map>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

// What matching needs of a primitive, with its colours in CIELAB once.
struct Feature {
  const EdgePrimitive2D* p = nullptr;
  int index = -1;
  double sin_o = 0, cos_o = 1;  // of the orientation, once
  Eigen::Vector3f lab_left, lab_middle, lab_right;
};

std::vector<Feature> Features(const std::vector<EdgePrimitive2D>& primitives) {
  std::vector<Feature> out;
  for (size_t i = 0; i < primitives.size(); ++i) {
    const EdgePrimitive2D& p = primitives[i];
    if (p.kind != IntrinsicDimension::kI1D) continue;
    out.push_back(Feature{&p, static_cast<int>(i), std::sin(p.orientation), std::cos(p.orientation),
                          LinearRgbToLab(p.colour_left), LinearRgbToLab(p.colour_middle),
                          LinearRgbToLab(p.colour_right)});
  }
  std::sort(out.begin(), out.end(), [](const Feature& a, const Feature& b) {
    return a.p->position.y() < b.p->position.y();
  });
  return out;
}

double AngleDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * kPi);
  return d > kPi ? 2 * kPi - d : d;
}

// x where the line of primitive q crosses row y; false when q is (nearly) horizontal or its
// segment does not reach the row within the tolerance.
bool CrossRow(const Feature& f, double y, double row_tolerance, double min_sin, double* x) {
  const EdgePrimitive2D& q = *f.p;
  const double s = f.sin_o, c = f.cos_o;
  if (std::abs(s) < min_sin) return false;
  const double half_extent = 0.5 * q.length * std::abs(s);
  if (std::abs(y - q.position.y()) > half_extent + row_tolerance) return false;
  *x = q.position.x() + (y - q.position.y()) / s * c;
  return true;
}

struct Score {
  double cost = std::numeric_limits<double>::infinity();
  bool flipped = false;  // the second primitive's tangent points against the first's
};

// Similarity of a left and a right primitive; infinite cost when a gate fails.
Score Compare(const Feature& a, const Feature& b, const MatchingOptions& o) {
  Score s;
  const double raw = std::abs(a.p->orientation - b.p->orientation);
  s.flipped = raw > kPi / 2;
  const double d_orient = OrientationDifference(a.p->orientation, b.p->orientation);
  if (d_orient > o.max_orientation_difference * kDegToRad) return s;
  const Eigen::Vector3f& bl = s.flipped ? b.lab_right : b.lab_left;
  const Eigen::Vector3f& br = s.flipped ? b.lab_left : b.lab_right;
  const double e_left = (a.lab_left - bl).norm();
  const double e_right = (a.lab_right - br).norm();
  const double e_mid = (a.lab_middle - b.lab_middle).norm();
  const double e_best = std::min(e_left, e_right), e_worst = std::max(e_left, e_right);
  if (e_best > o.max_colour_distance) return s;
  // At an occluding edge one side shows different background in the two views: the worse
  // side counts only half, and the phase (the contrast polarity, which depends on both sides)
  // is only compared when both sides agree.
  const bool occluding = e_worst > 0.5 * o.max_colour_distance;
  double d_phase = 0;
  if (!occluding) {
    // With the tangent flipped, the normal flips: the phase changes sign.
    const double phase_b = s.flipped ? -b.p->phase : b.p->phase;
    d_phase = AngleDifference(a.p->phase, phase_b);
    if (d_phase > o.max_phase_difference) return s;
  }
  const double e_colour = (e_mid + e_best + 0.5 * e_worst) / 2.5;
  s.cost = o.orientation_weight * d_orient / (10 * kDegToRad) + o.phase_weight * d_phase / 0.5 +
           o.colour_weight * e_colour / 10.0;
  return s;
}

struct Best {
  int feature = -1;  // index into the other side's features
  double cost = std::numeric_limits<double>::infinity();
  double disparity = 0;
  double x_other = 0;  // the other primitive's line at this primitive's row
  bool flipped = false;
  double second_cost = std::numeric_limits<double>::infinity();
};

// Best candidate on the other side for feature `f` (left when `f_is_left`).
Best FindBest(const Feature& f, bool f_is_left, const std::vector<Feature>& others,
              double max_half_extent, double d_min, double d_max, const MatchingOptions& o,
              double min_sin) {
  Best best;
  const double y = f.p->position.y();
  auto lo = std::lower_bound(others.begin(), others.end(), y - max_half_extent,
                             [](const Feature& a, double v) { return a.p->position.y() < v; });
  struct Cand {
    int idx;
    double cost, disparity, x;
    bool flipped;
  };
  thread_local std::vector<Cand> cands;
  cands.clear();
  // The row crossing lies within half a segment plus the row tolerance (stretched by at most
  // 1 / min_sin) of a candidate's position: a cheap first filter on the disparity range.
  const double slack = max_half_extent + o.row_tolerance / min_sin;
  for (auto it = lo; it != others.end() && it->p->position.y() <= y + max_half_extent; ++it) {
    const double d_approx = f_is_left ? f.p->position.x() - it->p->position.x()
                                      : it->p->position.x() - f.p->position.x();
    if (d_approx < d_min - slack || d_approx > d_max + slack) continue;
    double x = 0;
    if (!CrossRow(*it, y, o.row_tolerance, min_sin, &x)) continue;
    const double d = f_is_left ? f.p->position.x() - x : x - f.p->position.x();
    if (d < d_min || d > d_max) continue;
    const Score s = f_is_left ? Compare(f, *it, o) : Compare(*it, f, o);
    if (!std::isfinite(s.cost)) continue;
    // Prefer the candidate whose own position is nearest the row: the intersection with the
    // row extrapolates its orientation error less.
    const double row_offset = std::abs(it->p->position.y() - y) / max_half_extent;
    cands.push_back(
        Cand{static_cast<int>(it - others.begin()), s.cost + 0.5 * row_offset, d, x, s.flipped});
  }
  for (const Cand& c : cands) {
    if (c.cost < best.cost) {
      best.feature = c.idx;
      best.cost = c.cost;
      best.disparity = c.disparity;
      best.x_other = c.x;
      best.flipped = c.flipped;
    }
  }
  if (best.feature < 0) return best;
  for (const Cand& c : cands) {
    if (std::abs(c.disparity - best.disparity) > o.distinct_disparity) {
      best.second_cost = std::min(best.second_cost, c.cost);
    }
  }
  return best;
}

// |sin| of a segment's left-image angle to the epipolar lines.
double SinToEpipolar(const LineSegment3D& s) { return std::abs(std::sin(s.orientation_left)); }

// The support tolerance widens by 1 / sin of the angle to the epipolar lines, up to this factor
// (1 / sin 17 deg): vertical-ish edges, like most wood grain, keep the tight tolerance.
constexpr double kMaxStretch = 3.4;

// Neighbourhood support: a correct match on a surface or along an edge has neighbours (in the
// left image) whose disparities agree up to the disparity gradient of a slanted surface (which
// falls with depth: support_slope * baseline / depth px per px); a
// wrong match on repetitive texture (wood grain, stripes) has a disparity its neighbours do not
// share. Keeps the segments with at least `min_support` such neighbours.
std::vector<LineSegment3D> KeepSupported(std::vector<LineSegment3D> segments,
                                         const MatchingOptions& o, double spacing, double min_sin,
                                         double baseline) {
  const double radius = o.support_radius * spacing;
  const double cell = std::max(1.0, radius);
  std::unordered_map<long long, std::vector<int>> grid;
  auto key = [&](double x, double y) {
    return (static_cast<long long>(std::floor(x / cell)) << 32) ^
           static_cast<long long>(std::floor(y / cell) + (1LL << 31));
  };
  for (size_t i = 0; i < segments.size(); ++i) {
    grid[key(segments[i].position_left.x(), segments[i].position_left.y())].push_back(
        static_cast<int>(i));
  }
  std::vector<LineSegment3D> out;
  for (const LineSegment3D& s : segments) {
    int support = 0;
    const Eigen::Vector2d& p = s.position_left;
    // px per px of image distance: the disparity gradient of the steepest allowed plane here.
    const double gradient = o.support_slope * baseline / std::max(s.position.z(), 1e-6);
    for (int dy = -1; dy <= 1 && support < o.min_support; ++dy) {
      for (int dx = -1; dx <= 1 && support < o.min_support; ++dx) {
        const auto it = grid.find(key(p.x() + dx * cell, p.y() + dy * cell));
        if (it == grid.end()) continue;
        for (int j : it->second) {
          const LineSegment3D& t = segments[j];
          const double dist = (t.position_left - p).norm();
          if (dist > radius || dist < 1e-9) continue;
          // A position error dp across an edge at angle a to the epipolar lines moves its
          // disparity by dp / sin a: near-horizontal edges (box tops seen from above) agree
          // with their neighbours only within that wider band.
          const double stretch =
              1 / std::max(min_sin, std::min(SinToEpipolar(s), SinToEpipolar(t)));
          if (std::abs(t.disparity - s.disparity) <=
              (o.lr_tolerance + gradient * dist) * std::min(stretch, kMaxStretch)) {
            ++support;
          }
        }
      }
    }
    if (support >= o.min_support) out.push_back(s);
  }
  return out;
}

}  // namespace

double OrientationDifference(double a, double b) {
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

bool LineSegment3D::operator==(const LineSegment3D& o) const {
  return position == o.position && direction == o.direction &&
         direction_stereo == o.direction_stereo && position_left == o.position_left &&
         orientation_left == o.orientation_left && length == o.length && disparity == o.disparity &&
         confidence == o.confidence && left_index == o.left_index && right_index == o.right_index &&
         colour_left == o.colour_left && colour_middle == o.colour_middle &&
         colour_right == o.colour_right && phase == o.phase && depth_sigma == o.depth_sigma;
}

std::ostream& operator<<(std::ostream& os, const LineSegment3D& s) {
  return os << fmt::format(
             "LineSegment3D{{at ({:.4f}, {:.4f}, {:.4f}) m, direction ({:.3f}, {:.3f}, {:.3f}), "
             "disparity {:.2f} px, confidence {:.2f}, left {} right {}}}",
             s.position.x(), s.position.y(), s.position.z(), s.direction.x(), s.direction.y(),
             s.direction.z(), s.disparity, s.confidence, s.left_index, s.right_index);
}

void MatchingOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("matching.") + field, what);
  };
  if (!(z_min > 0)) fail("z_min", "must be > 0 m");
  if (!(z_max > z_min)) fail("z_max", "must be > z_min");
  if (!(row_tolerance >= 0 && row_tolerance <= 10)) fail("row_tolerance", "must be in [0, 10] px");
  if (!(min_epipolar_angle >= 0 && min_epipolar_angle < 80)) {
    fail("min_epipolar_angle", "must be in [0, 80) deg");
  }
  if (!(max_orientation_difference > 0 && max_orientation_difference <= 90)) {
    fail("max_orientation_difference", "must be in (0, 90] deg");
  }
  if (!(max_phase_difference > 0 && max_phase_difference <= kPi)) {
    fail("max_phase_difference", "must be in (0, pi] rad");
  }
  if (!(max_colour_distance > 0)) fail("max_colour_distance", "must be > 0");
  if (!(orientation_weight >= 0)) fail("orientation_weight", "must be >= 0");
  if (!(phase_weight >= 0)) fail("phase_weight", "must be >= 0");
  if (!(colour_weight >= 0)) fail("colour_weight", "must be >= 0");
  if (!(ratio > 0 && ratio <= 1)) fail("ratio", "must be in (0, 1]");
  if (!(distinct_disparity >= 0)) fail("distinct_disparity", "must be >= 0 px");
  if (!(lr_tolerance >= 0)) fail("lr_tolerance", "must be >= 0 px");
  if (!(min_confidence >= 0 && min_confidence <= 1)) fail("min_confidence", "must be in [0, 1]");
  if (min_support < 0 || min_support > 50) fail("min_support", "must be in [0, 50]");
  if (!(support_radius > 0 && support_radius <= 50)) fail("support_radius", "must be in (0, 50]");
  if (!(support_slope >= 0 && support_slope <= 10)) {
    fail("support_slope", "must be in [0, 10] (tangent of a slant)");
  }
  if (!(disparity_sigma >= 0 && disparity_sigma <= 5)) {
    fail("disparity_sigma", "must be in [0, 5] px");
  }
}

std::vector<LineSegment3D> MatchPrimitives(const std::vector<EdgePrimitive2D>& left,
                                           const std::vector<EdgePrimitive2D>& right,
                                           const StereoRig& rig, const MatchingOptions& options) {
  options.Check();
  const std::vector<Feature> fl = Features(left), fr = Features(right);
  const double d_min = rig.DisparityFromDepth(options.z_max);
  const double d_max = rig.DisparityFromDepth(options.z_min);
  const double min_sin = std::sin(options.min_epipolar_angle * kDegToRad);
  // Primitives on the other side may be slightly more horizontal than the gate on this side.
  const double other_min_sin = std::sin(0.5 * options.min_epipolar_angle * kDegToRad);
  double max_length = 0;
  for (const auto& p : left) max_length = std::max(max_length, p.length);
  // The primitives' segment length is about their spacing: the unit of the support radius.
  const double spacing_hint = std::max(1.0, max_length);
  for (const auto& p : right) max_length = std::max(max_length, p.length);
  const double half_extent = 0.5 * max_length + options.row_tolerance;
  const PinholeCamera& cam = rig.camera;
  const PinholeCamera right_cam = rig.RightCamera();

  // Each left feature's match depends on the features alone: the features in parallel, each
  // into its own slot, kept in the features' order (the result does not depend on threads).
  auto match = [&](const Feature& f, LineSegment3D& s) {
    const EdgePrimitive2D& p = *f.p;
    const double sin_o = std::abs(std::sin(p.orientation));
    if (sin_o < min_sin) return false;  // nearly parallel to the epipolar lines: ambiguous
    const Best fwd = FindBest(f, true, fr, half_extent, d_min, d_max, options, other_min_sin);
    if (fwd.feature < 0) return false;
    if (std::isfinite(fwd.second_cost) && !(fwd.cost < options.ratio * fwd.second_cost))
      return false;
    // Left-right consistency: the right primitive's best left match gives the same disparity.
    const Feature& g = fr[fwd.feature];
    const Best back = FindBest(g, false, fl, half_extent, d_min, d_max, options, other_min_sin);
    if (back.feature < 0 || std::abs(back.disparity - fwd.disparity) > options.lr_tolerance) {
      return false;
    }
    const EdgePrimitive2D& q = *g.p;

    s.disparity = fwd.disparity;
    s.position = rig.Triangulate(p.position.x(), p.position.y(), fwd.disparity);
    // Z = f B / (d + doffs): dZ / dd = Z^2 / (f B).
    s.depth_sigma =
        s.position.z() * s.position.z() * options.disparity_sigma / (cam.fx * rig.baseline);
    // Direction: intersection of the planes through each camera centre and its 2D line. Both
    // rectified cameras share their orientation, so plane normals are ray cross products (the
    // right camera's rays through its own principal point).
    const Eigen::Vector2d tl = p.Tangent();
    Eigen::Vector2d tr = q.Tangent();
    if (fwd.flipped) tr = -tr;
    const Eigen::Vector2d ql(fwd.x_other, p.position.y());
    const Eigen::Vector3d nl =
        cam.RayZ1(p.position.x() - tl.x(), p.position.y() - tl.y())
            .cross(cam.RayZ1(p.position.x() + tl.x(), p.position.y() + tl.y()));
    const Eigen::Vector3d nr = right_cam.RayZ1(ql.x() - tr.x(), ql.y() - tr.y())
                                   .cross(right_cam.RayZ1(ql.x() + tr.x(), ql.y() + tr.y()));
    Eigen::Vector3d dir = nl.cross(nr);
    if (dir.norm() < 1e-12) return false;
    dir.normalize();
    const Eigen::Vector3d ahead = s.position + 0.01 * s.position.z() * dir;
    if (ahead.z() > 0 && (cam.Project(ahead) - p.position).dot(tl) < 0) dir = -dir;
    s.direction = dir;
    s.direction_stereo = dir;
    s.position_left = p.position;
    s.orientation_left = p.orientation;
    s.length = p.length * s.position.z() / cam.fx;
    s.left_index = f.index;
    s.right_index = g.index;
    s.phase = p.phase;
    const Eigen::Vector3f& rl = fwd.flipped ? q.colour_right : q.colour_left;
    const Eigen::Vector3f& rr = fwd.flipped ? q.colour_left : q.colour_right;
    s.colour_left = 0.5f * (p.colour_left + rl);
    s.colour_middle = 0.5f * (p.colour_middle + q.colour_middle);
    s.colour_right = 0.5f * (p.colour_right + rr);
    // Confidence: the weaker primitive, the match quality, the uniqueness margin and the
    // angle to the epipolar lines (disparity error grows as 1 / sin of it).
    const double quality = std::exp(-0.5 * fwd.cost);
    const double margin =
        std::isfinite(fwd.second_cost) ? std::clamp(1 - fwd.cost / fwd.second_cost, 0.0, 1.0) : 1;
    const double epipolar = std::clamp((sin_o - min_sin) / (1 - min_sin) * 2 + 0.3, 0.0, 1.0);
    s.confidence = std::min(p.confidence, q.confidence) * quality * (0.5 + 0.5 * margin) * epipolar;
    return !(s.confidence < options.min_confidence);
  };
  std::vector<LineSegment3D> found(fl.size());
  std::vector<char> matched(fl.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(fl.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) matched[k] = match(fl[k], found[k]) ? 1 : 0;
  });
  std::vector<LineSegment3D> out;
  for (size_t k = 0; k < fl.size(); ++k) {
    if (matched[k]) out.push_back(std::move(found[k]));
  }
  return options.min_support > 0
             ? KeepSupported(std::move(out), options, spacing_hint, min_sin, rig.baseline)
             : out;
}

}  // namespace ecvgrasp
