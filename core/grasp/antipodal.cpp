// SPDX-License-Identifier: MIT
#include "core/grasp/antipodal.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/grasp/predicates.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

// The cloud's points in a uniform grid (CSR by cell), for the search along a line.
class PointGrid {
 public:
  explicit PointGrid(const std::vector<CloudPoint>& points) {
    if (points.empty()) return;
    Vector3d lo = points[0].position, hi = lo;
    for (const CloudPoint& p : points) {
      lo = lo.cwiseMin(p.position);
      hi = hi.cwiseMax(p.position);
    }
    origin_ = lo;
    cell_ = std::max(0.01, (hi - lo).maxCoeff() / 200.0);  // 1 cm, at most 200 per axis
    for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>((hi[a] - lo[a]) / cell_) + 1;
    const long cells = static_cast<long>(dims_.x()) * dims_.y() * dims_.z();
    start_.assign(cells + 1, 0);
    for (const CloudPoint& p : points) ++start_[Index(CellOf(p.position)) + 1];
    for (long i = 0; i < cells; ++i) start_[i + 1] += start_[i];
    members_.resize(points.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < points.size(); ++i)
      members_[fill[Index(CellOf(points[i].position))]++] = static_cast<int>(i);
  }
  double cell() const { return cell_; }
  long cells() const { return static_cast<long>(start_.size()) - 1; }
  Vector3i CellOf(const Vector3d& p) const {
    return ((p - origin_) / cell_).array().floor().cast<int>();
  }
  bool Inside(const Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  long Index(const Vector3i& c) const {
    return (static_cast<long>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  }
  template <class F>
  void ForEachIn(long cell, F&& f) const {
    for (int k = start_[cell]; k < start_[cell + 1]; ++k) f(members_[k]);
  }

 private:
  Vector3d origin_ = Vector3d::Zero();
  double cell_ = 0.01;
  Vector3i dims_ = Vector3i::Zero();
  std::vector<int> start_;
  std::vector<int> members_;
};

// A unit vector perpendicular to unit `axis`, the part of `preferred` off it (else of
// `fallback`, else any).
Vector3d Perpendicular(const Vector3d& axis, const Vector3d& preferred, const Vector3d& fallback) {
  for (const Vector3d& v : {preferred, fallback}) {
    const Vector3d p = v - v.dot(axis) * axis;
    if (p.norm() > 1e-3) return p.normalized();
  }
  return axis.unitOrthogonal();
}

}  // namespace

void AntipodalOptions::Check() const {
  if (!(candidates >= 1 && candidates <= 10000))
    throw InputError("--set", "antipodal.candidates", "must be in [1, 10000]");
  if (!(max_draws >= 1 && max_draws <= 1000000))
    throw InputError("--set", "antipodal.max_draws", "must be in [1, 1000000]");
  if (!(approach_spread_deg >= 0 && approach_spread_deg <= 180))
    throw InputError("--set", "antipodal.approach_spread_deg", "must be in [0, 180] deg");
  if (seed < 0) throw InputError("--set", "antipodal.seed", "must be >= 0");
}

BaselineGrasps SampleAntipodalGrasps(const ObjectCloud& cloud, const BaselineHand& hand,
                                     const AntipodalOptions& o) {
  o.Check();
  hand.grasps->Check();
  BaselineGrasps out;
  out.label = kAntipodalLabel;
  const std::vector<CloudPoint>& pts = cloud.points;
  if (pts.size() < 2) {
    out.notes.push_back("no object points: no antipodal grasps");
    return out;
  }
  const GraspOptions& g = *hand.grasps;
  const double cos_beta = std::cos(FrictionHalfAngle(g.mu));
  const double spread = o.approach_spread_deg * kDegToRad;
  const PointGrid grid(pts);
  const Vector3d down = cloud.has_table ? Vector3d(-cloud.table_plane.head<3>()) : Vector3d::Zero();
  std::mt19937 rng(static_cast<uint32_t>(o.seed));
  std::uniform_int_distribution<size_t> pick_point(0, pts.size() - 1);
  std::uniform_real_distribution<double> pick_angle(-spread, spread);
  std::vector<int> stamp(grid.cells(), -1);  // the draw that last visited a cell
  std::vector<int> partners;
  for (int draw = 0; draw < o.max_draws && out.counts.generated < o.candidates; ++draw) {
    ++out.counts.draws;
    const size_t i = pick_point(rng);
    const CloudPoint& a = pts[i];
    // Partners: points near the line from a against its normal, within the span, whose
    // connecting line lies in both friction cones.
    partners.clear();
    for (double t = g.min_span; t <= g.max_span + grid.cell(); t += grid.cell()) {
      const Vector3i c = grid.CellOf(a.position - t * a.normal);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Vector3i n = c + Vector3i(dx, dy, dz);
            if (!grid.Inside(n)) continue;
            const long cell = grid.Index(n);
            if (stamp[cell] == draw) continue;
            stamp[cell] = draw;
            grid.ForEachIn(cell, [&](int j) {
              const Vector3d d = pts[j].position - a.position;
              const double len = d.norm();
              if (len < g.min_span || len > g.max_span) return;
              if (-a.normal.dot(d) < len * cos_beta) return;      // outside a's cone
              if (pts[j].normal.dot(d) < len * cos_beta) return;  // outside b's cone
              partners.push_back(j);
            });
          }
    }
    if (partners.empty()) {
      ++out.counts.rejected;
      continue;
    }
    std::sort(partners.begin(), partners.end());
    const int j = partners[std::uniform_int_distribution<size_t>(0, partners.size() - 1)(rng)];
    const CloudPoint& b = pts[j];
    const Vector3d d = b.position - a.position;
    const double len = d.norm();
    const Vector3d axis = d / len;
    const Vector3d mid = (a.position + b.position) / 2;
    const Vector3d ray = mid.normalized();  // the camera looks along it
    const Vector3d approach0 = Perpendicular(axis, cloud.has_table ? down : ray, ray);
    const Vector3d approach = Eigen::AngleAxisd(pick_angle(rng), axis) * approach0;
    BaselineCandidate cand;
    cand.contacts = {{a.position, -a.normal}, {b.position, -b.normal}};
    cand.approach = approach;
    const double cone_a = std::acos(std::clamp(-a.normal.dot(axis), -1.0, 1.0));
    const double cone_b = std::acos(std::clamp(b.normal.dot(axis), -1.0, 1.0));
    cand.quality = {{"span", len},
                    {"cone_angle_deg", std::max(cone_a, cone_b) * kRadToDeg},
                    {"normal_agreement", (1 - a.normal.dot(b.normal)) / 2}};
    cand.source = {{"points", {static_cast<long>(i), j}}};
    FinishBaselineGrasp(cand, hand, out);
  }
  if (out.counts.generated == 0)
    out.notes.push_back("no antipodal pair found in " + std::to_string(out.counts.draws) +
                        " draws");
  return out;
}

}  // namespace ecvgrasp
