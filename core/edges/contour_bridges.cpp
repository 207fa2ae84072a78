// SPDX-License-Identifier: MIT
#include "core/edges/contour_bridges.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "core/common/units.h"
#include "core/edges/primitives.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

// Colours across a line through `p` with unit tangent `t`: at -offset n, on it, at +offset n,
// n = (-t.y, t.x) (EdgePrimitive2D's sides).
struct Profile {
  Eigen::Vector3f left, middle, right;  // linear RGB
  Eigen::Vector3f lab_left, lab_right;
  double near_step = 0;  // Delta E between the colours 1 px either side of the line
};
Profile Across(const cv::Mat& bgr, const float* lut, const Eigen::Vector2d& p,
               const Eigen::Vector2d& t, double offset) {
  const Eigen::Vector2d n(-t.y(), t.x());
  Profile f;
  f.left = SampleColour(bgr, lut, p - offset * n, t);
  f.middle = SampleColour(bgr, lut, p, t);
  f.right = SampleColour(bgr, lut, p + offset * n, t);
  f.lab_left = LinearRgbToLab(f.left);
  f.lab_right = LinearRgbToLab(f.right);
  // The step is on the line itself, not a few pixels beside it: the same colours 1 px either
  // side.
  f.near_step = (LinearRgbToLab(SampleColour(bgr, lut, p - n, t)) -
                 LinearRgbToLab(SampleColour(bgr, lut, p + n, t)))
                    .norm();
  return f;
}

// px: two positions on one line whose disparities differ more are at different depths.
constexpr double kSameDisparity = 1.0;
// px: bridge positions of two gaps closer than this in the left image (and parallel, at one
// disparity) are one sample of one edge.
constexpr double kSamePosition = 1.0;

// px: a segment this close to a bridged line (across it) is one of its samples.
constexpr double kOnLine = 2.0;

// A bridged line fitted to its samples: across offset and disparity, each affine in the
// distance along the line from its first end (px).
struct LineFit {
  bool ok = false;
  double across0 = 0, across1 = 0;        // px, px/px
  double disparity0 = 0, disparity1 = 0;  // px, px/px
  double Across(double along) const { return across0 + across1 * along; }
  double Disparity(double along) const { return disparity0 + disparity1 * along; }
};

// The segments within kOnLine of the line through `origin` along `u` and parallel to it, from
// `length` before the origin to `length` beyond the line's other end (at `length`); the
// disparity line that the most of them agree with (within kSameDisparity, from each pair of
// samples on opposite sides of the gap), refitted by least squares to those that do, and the
// across offset fitted to the same. Fails without agreeing samples on both sides of the gap.
template <class Grid>
LineFit FitLine(const std::vector<LineSegment3D>& segments, const Grid& grid,
                const Eigen::Vector2d& origin, const Eigen::Vector2d& u, double length, double step,
                double cos_parallel) {
  struct Sample {
    double along, across, disparity;
  };
  std::vector<Sample> samples;
  const Eigen::Vector2d end = origin + length * u;
  const Eigen::Vector2d lo = origin.cwiseMin(end) - Eigen::Vector2d::Constant(length + kOnLine);
  const Eigen::Vector2d hi = origin.cwiseMax(end) + Eigen::Vector2d::Constant(length + kOnLine);
  grid.ForBox(lo, hi, [&](int k) {
    const LineSegment3D& s = segments[k];
    const Eigen::Vector2d q = s.position_left - origin;
    const double along = q.dot(u);
    const double across = u.x() * q.y() - u.y() * q.x();
    if (along < -length || along > 2 * length || std::abs(across) > kOnLine) return;
    if (along > 0.5 * step && along < length - 0.5 * step) return;  // in the gap
    const Eigen::Vector2d ts(std::cos(s.orientation_left), std::sin(s.orientation_left));
    if (std::abs(ts.dot(u)) < cos_parallel) return;
    samples.push_back(Sample{along, across, s.disparity});
  });
  LineFit fit;
  const auto before = [&](const Sample& x) { return x.along <= 0.5 * step; };
  // The pair of samples across the gap whose disparity line has the most samples within
  // kSameDisparity (ties: the smaller sum of absolute residuals); deterministic, as the grid
  // visits cells and indices in order.
  int best_count = 0;
  double best_sum = 0, best_d0 = 0, best_d1 = 0;
  for (const Sample& x : samples) {
    if (!before(x)) continue;
    for (const Sample& y : samples) {
      if (before(y)) continue;
      const double d1 = (y.disparity - x.disparity) / (y.along - x.along);
      const double d0 = x.disparity - d1 * x.along;
      int count = 0;
      double sum = 0;
      for (const Sample& z : samples) {
        const double r = std::abs(z.disparity - (d0 + d1 * z.along));
        if (r <= kSameDisparity) {
          ++count;
          sum += r;
        }
      }
      if (count > best_count || (count == best_count && sum < best_sum)) {
        best_count = count;
        best_sum = sum;
        best_d0 = d0;
        best_d1 = d1;
      }
    }
  }
  if (best_count < 2) return fit;
  // Least squares on the agreeing samples, for the disparity and the across offset.
  double sw = 0, sa = 0, saa = 0, sd = 0, sad = 0, sc = 0, sac = 0;
  for (const Sample& z : samples) {
    if (std::abs(z.disparity - (best_d0 + best_d1 * z.along)) > kSameDisparity) continue;
    sw += 1;
    sa += z.along;
    saa += z.along * z.along;
    sd += z.disparity;
    sad += z.along * z.disparity;
    sc += z.across;
    sac += z.along * z.across;
  }
  const double det = sw * saa - sa * sa;
  if (!(det > 1e-9)) return fit;
  fit.disparity1 = (sw * sad - sa * sd) / det;
  fit.disparity0 = (sd - fit.disparity1 * sa) / sw;
  fit.across1 = (sw * sac - sa * sc) / det;
  fit.across0 = (sc - fit.across1 * sa) / sw;
  fit.ok = true;
  return fit;
}

double PixelLength(const LineSegment3D& s, const PinholeCamera& cam) {
  return s.length * cam.fx / std::max(1e-9, s.position.z());
}

// Uniform grid over left-image positions.
class Grid2D {
 public:
  Grid2D(const std::vector<LineSegment3D>& s, double cell) : cell_(cell) {
    for (size_t i = 0; i < s.size(); ++i) {
      cells_[Key(Cell(s[i].position_left.x()), Cell(s[i].position_left.y()))].push_back(
          static_cast<int>(i));
    }
  }
  // Every index in the cells that the box [lo, hi] touches, in cell order.
  template <class F>
  void ForBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, F&& f) const {
    for (long long cy = Cell(lo.y()); cy <= Cell(hi.y()); ++cy) {
      for (long long cx = Cell(lo.x()); cx <= Cell(hi.x()); ++cx) {
        const auto it = cells_.find(Key(cx, cy));
        if (it == cells_.end()) continue;
        for (int j : it->second) f(j);
      }
    }
  }

 private:
  long long Cell(double v) const { return static_cast<long long>(std::floor(v / cell_)); }
  static long long Key(long long cx, long long cy) { return (cx << 32) ^ (cy + (1LL << 31)); }
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

}  // namespace

std::vector<LineSegment3D> BridgeContourGaps(const StereoFrame& frame,
                                             const std::vector<LineSegment3D>& segments,
                                             const ContourOptions& options,
                                             double colour_offset_px) {
  std::vector<LineSegment3D> bridges;
  if (options.bridge_max_distance <= 0 || segments.size() < 2) return bridges;
  // Every confirmed gap, then the straightest first (a segment whose orientation print has
  // pulled off the outline has a worse angle than its neighbour on the line).
  struct Gap {
    double angle;  // rad: the larger of the two tangents' angles to the connecting vector
    int i, j;
    std::vector<LineSegment3D> found;
  };
  std::vector<Gap> gaps;
  const PinholeCamera& cam = frame.rig.camera;
  const float* lut = SrgbByteToLinearTable();
  const double max_angle = options.bridge_max_angle * kDegToRad;
  const double cos_parallel = std::cos(10 * kDegToRad);
  double max_px = 0;
  for (const LineSegment3D& s : segments) max_px = std::max(max_px, PixelLength(s, cam));
  // The reach in the image: bridge_max_distance lengths of the longest 2D segment.
  const double reach_px = options.bridge_max_distance * max_px;
  const Grid2D grid(segments, std::max(8.0, reach_px));
  const Grid2D near_grid(segments, std::max(4.0, 2 * max_px));
  const int n = static_cast<int>(segments.size());
  for (int i = 0; i < n; ++i) {
    const LineSegment3D& a = segments[i];
    const Eigen::Vector2d ta(std::cos(a.orientation_left), std::sin(a.orientation_left));
    const double len_a = PixelLength(a, cam);
    std::vector<int> partners;
    grid.ForBox(a.position_left - Eigen::Vector2d::Constant(reach_px),
                a.position_left + Eigen::Vector2d::Constant(reach_px), [&](int j) {
                  if (j > i) partners.push_back(j);
                });
    std::sort(partners.begin(), partners.end());
    for (int j : partners) {
      const LineSegment3D& b = segments[j];
      const double step = std::min(len_a, PixelLength(b, cam));  // px between bridge positions
      const Eigen::Vector2d v2 = b.position_left - a.position_left;
      const double d2 = v2.norm();
      // A gap of at least two steps (one bridge position), within reach in 3D.
      if (!(d2 >= 2 * step)) continue;
      const double longer = std::max(a.length, b.length);
      if ((b.position - a.position).norm() > options.bridge_max_distance * longer) continue;
      const Eigen::Vector2d u = v2 / d2;
      const Eigen::Vector2d tb(std::cos(b.orientation_left), std::sin(b.orientation_left));
      const double angle = std::max(std::acos(std::clamp(std::abs(ta.dot(u)), 0.0, 1.0)),
                                    std::acos(std::clamp(std::abs(tb.dot(u)), 0.0, 1.0)));
      if (angle > max_angle) continue;
      // A gap: no segment parallel to the line lies on it between the two.
      bool between = false;
      near_grid.ForBox(
          a.position_left.cwiseMin(b.position_left) - Eigen::Vector2d::Constant(2),
          a.position_left.cwiseMax(b.position_left) + Eigen::Vector2d::Constant(2), [&](int k) {
            if (between || k == i || k == j) return;
            const LineSegment3D& s = segments[k];
            const Eigen::Vector2d q = s.position_left - a.position_left;
            const double along = q.dot(u);
            if (along <= 0.5 * step || along >= d2 - 0.5 * step) return;
            if (std::abs(q.x() * u.y() - q.y() * u.x()) > 2.0) return;
            // At the line's depth: a segment whose disparity is off the line's
            // (a mismatch along a near-horizontal outline) does not close the gap.
            const double expected = a.disparity + along / d2 * (b.disparity - a.disparity);
            if (std::abs(s.disparity - expected) > kSameDisparity) return;
            const Eigen::Vector2d ts(std::cos(s.orientation_left), std::sin(s.orientation_left));
            if (std::abs(ts.dot(u)) >= cos_parallel) between = true;
          });
      if (between) continue;
      // The line's own samples: the segments on it (within kOnLine px across, parallel) from the
      // gap's length beyond each end, a and b included. Its image position and disparity along
      // it are fitted to them, so one end's depth error (a near-horizontal outline's disparity
      // is off by 1-2 px where print shifts one view's primitive) is not copied into the gap.
      const LineFit fit = FitLine(segments, grid, a.position_left, u, d2, step, cos_parallel);
      if (!fit.ok) continue;
      const Eigen::Vector2d n2(-u.y(), u.x());
      auto on_line = [&](double along) {
        return Eigen::Vector2d(a.position_left + along * u + fit.Across(along) * n2);
      };
      const Eigen::Vector2d p0 = on_line(0), p1 = on_line(d2);
      const Eigen::Vector2d v_fit = p1 - p0;
      const Eigen::Vector2d u_fit = v_fit.normalized();
      // The line in the right image, through the fitted ends' right positions.
      const Eigen::Vector3d e0 = frame.rig.Triangulate(p0.x(), p0.y(), fit.Disparity(0));
      const Eigen::Vector3d e1 = frame.rig.Triangulate(p1.x(), p1.y(), fit.Disparity(d2));
      const Eigen::Vector2d ra = frame.rig.ProjectRight(e0);
      const Eigen::Vector2d rb = frame.rig.ProjectRight(e1);
      if ((rb - ra).norm() < 1e-6) continue;
      const Eigen::Vector2d ur = (rb - ra).normalized();
      // Tangent of the bridge segments: the line's direction, as an orientation in [0, pi).
      double o = std::atan2(u_fit.y(), u_fit.x());
      if (o < 0) o += kPi;
      if (o >= kPi) o -= kPi;
      const Eigen::Vector2d t(std::cos(o), std::sin(o));
      const Eigen::Vector2d tr = ur.dot(u_fit) * t.dot(u_fit) >= 0 ? ur : Eigen::Vector2d(-ur);
      const Eigen::Vector3d direction = (e1 - e0).normalized();
      const int m = static_cast<int>(std::lround(d2 / step)) - 1;
      std::vector<LineSegment3D> found;
      for (int k = 1; k <= m; ++k) {
        const double f = static_cast<double>(k) / (m + 1);
        const Eigen::Vector2d p = on_line(f * d2);
        const double disparity = fit.Disparity(f * d2);
        const Eigen::Vector3d position = frame.rig.Triangulate(p.x(), p.y(), disparity);
        const Eigen::Vector2d pr = frame.rig.ProjectRight(position);
        const Profile l = Across(frame.left, lut, p, t, colour_offset_px);
        const Profile r = Across(frame.right, lut, pr, tr, colour_offset_px);
        // A step across the line in both images, and the views agree on a side.
        if ((l.lab_left - l.lab_right).norm() < options.bridge_min_step) continue;
        if ((r.lab_left - r.lab_right).norm() < options.bridge_min_step) continue;
        if (l.near_step < options.bridge_min_step || r.near_step < options.bridge_min_step)
          continue;
        const double agree =
            std::min((l.lab_left - r.lab_left).norm(), (l.lab_right - r.lab_right).norm());
        if (agree > options.max_colour_distance) continue;
        LineSegment3D s;
        s.position = position;
        s.direction = s.direction_stereo = direction;
        s.position_left = p;
        s.orientation_left = o;
        s.length = step * position.z() / cam.fx;
        s.disparity = disparity;
        s.confidence = std::min(a.confidence, b.confidence);
        // The ends' depth noise at this depth (sigma_Z grows as Z^2).
        s.depth_sigma = std::max(a.depth_sigma / (a.position.z() * a.position.z()),
                                 b.depth_sigma / (b.position.z() * b.position.z())) *
                        position.z() * position.z();
        s.colour_left = 0.5f * (l.left + r.left);
        s.colour_middle = 0.5f * (l.middle + r.middle);
        s.colour_right = 0.5f * (l.right + r.right);
        s.phase = t.dot(ta) >= 0 ? a.phase : -a.phase;
        found.push_back(s);
      }
      if (m <= 0 || found.empty() || found.size() < options.bridge_min_evidence * m) continue;
      for (LineSegment3D& s : found) {
        // The direction's sense follows the 2D tangent (LineSegment3D::direction).
        const Eigen::Vector3d ahead = s.position + 0.01 * s.position.z() * s.direction;
        if ((cam.Project(ahead) - s.position_left).dot(t) < 0) {
          s.direction = s.direction_stereo = -s.direction;
        }
      }
      gaps.push_back(Gap{angle, i, j, std::move(found)});
    }
  }
  std::sort(gaps.begin(), gaps.end(), [](const Gap& x, const Gap& y) {
    return std::tie(x.angle, x.i, x.j) < std::tie(y.angle, y.i, y.j);
  });
  // Two gaps can cover one stretch of an outline (from a segment and from its neighbour just
  // off the line): a bridge position within kSamePosition of a kept one, parallel and at its
  // disparity, is the same sample of the same edge.
  std::unordered_map<long long, std::vector<int>> kept;
  const double cell = std::max(1.0, max_px);
  auto key = [&](long long cx, long long cy) { return (cx << 32) ^ (cy + (1LL << 31)); };
  for (const Gap& g : gaps) {
    for (const LineSegment3D& s : g.found) {
      const long long cx = static_cast<long long>(std::floor(s.position_left.x() / cell));
      const long long cy = static_cast<long long>(std::floor(s.position_left.y() / cell));
      const Eigen::Vector2d ts(std::cos(s.orientation_left), std::sin(s.orientation_left));
      bool duplicate = false;
      for (long long dy = -1; dy <= 1 && !duplicate; ++dy) {
        for (long long dx = -1; dx <= 1 && !duplicate; ++dx) {
          const auto it = kept.find(key(cx + dx, cy + dy));
          if (it == kept.end()) continue;
          for (int k : it->second) {
            const LineSegment3D& q = bridges[k];
            const Eigen::Vector2d tq(std::cos(q.orientation_left), std::sin(q.orientation_left));
            if ((q.position_left - s.position_left).norm() < kSamePosition &&
                std::abs(q.disparity - s.disparity) <= kSameDisparity &&
                std::abs(tq.dot(ts)) >= cos_parallel) {
              duplicate = true;
              break;
            }
          }
        }
      }
      if (duplicate) continue;
      kept[key(cx, cy)].push_back(static_cast<int>(bridges.size()));
      bridges.push_back(s);
    }
  }
  return bridges;
}

}  // namespace ecvgrasp
