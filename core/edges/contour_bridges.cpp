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
  // px along: the first and last of the line's own samples, and its corners (FindCorner) at
  // either end; a missing corner is at the sample itself.
  double first = 0, last = 0, corner_first = 0, corner_last = 0;
  // Weight of the samples that agree with the fit (one per segment of the line's own, corners
  // by their conditioning).
  double support = 0;
};

// A disparity sample of a bridged line, in the line's frame (px along and across it). `weight`
// is its inverse disparity variance in units of one of the line's own segments'; a corner
// (FindCorner) carries no across offset of its own (`own` false).
struct Sample {
  double along, across, disparity;
  double weight = 1;
  bool own = true;
};

// The disparity line that the largest weight of `samples` agrees with (within kSameDisparity),
// tried from every pair of samples on opposite sides of `split` (ties: the smaller weighted sum
// of absolute residuals), refitted by weighted least squares to those that agree; the across
// offset is fitted to the same samples of the line's own. Deterministic for a given sample
// order. Fails without samples on both sides.
LineFit FitSamples(const std::vector<Sample>& samples, double split) {
  LineFit fit;
  double best_weight = 0, best_sum = 0, best_d0 = 0, best_d1 = 0;
  for (const Sample& x : samples) {
    if (x.along > split) continue;
    for (const Sample& y : samples) {
      if (y.along <= split) continue;
      const double d1 = (y.disparity - x.disparity) / (y.along - x.along);
      const double d0 = x.disparity - d1 * x.along;
      double weight = 0, sum = 0;
      for (const Sample& z : samples) {
        const double r = std::abs(z.disparity - (d0 + d1 * z.along));
        if (r <= kSameDisparity) {
          weight += z.weight;
          sum += z.weight * r;
        }
      }
      if (weight > best_weight || (weight == best_weight && sum < best_sum)) {
        best_weight = weight;
        best_sum = sum;
        best_d0 = d0;
        best_d1 = d1;
      }
    }
  }
  if (best_weight <= 0) return fit;
  // Weighted least squares on the agreeing samples for the disparity; the across offset from
  // the line's own samples among them.
  double sw = 0, sa = 0, saa = 0, sd = 0, sad = 0;
  double cn = 0, ca = 0, caa = 0, sc = 0, sac = 0;
  for (const Sample& z : samples) {
    if (std::abs(z.disparity - (best_d0 + best_d1 * z.along)) > kSameDisparity) continue;
    sw += z.weight;
    sa += z.weight * z.along;
    saa += z.weight * z.along * z.along;
    sd += z.weight * z.disparity;
    sad += z.weight * z.along * z.disparity;
    if (!z.own) continue;
    cn += 1;
    ca += z.along;
    caa += z.along * z.along;
    sc += z.across;
    sac += z.along * z.across;
  }
  const double det = sw * saa - sa * sa;
  const double cdet = cn * caa - ca * ca;
  if (!(det > 1e-9) || !(cdet > 1e-9)) return fit;
  fit.disparity1 = (sw * sad - sa * sd) / det;
  fit.disparity0 = (sd - fit.disparity1 * sa) / sw;
  fit.across1 = (cn * sac - ca * sc) / cdet;
  fit.across0 = (sc - fit.across1 * ca) / cn;
  fit.support = best_weight;
  fit.ok = true;
  return fit;
}

// Where the image lines p + s a and q + t b meet: (s, t); false when (nearly) parallel.
bool Intersect(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& q,
               const Eigen::Vector2d& b, double& s, double& t) {
  const double det = a.x() * (-b.y()) - a.y() * (-b.x());
  if (std::abs(det) < 1e-9) return false;
  const Eigen::Vector2d r = q - p;
  s = (r.x() * (-b.y()) - r.y() * (-b.x())) / det;
  t = (a.x() * r.y() - a.y() * r.x()) / det;
  return true;
}

// The corner of a bridged line at one end of its samples (`end`, px along it; `side` -1 the
// first end, +1 the other): where another line meets it in the left image and both lines end
// there (an L-junction: at a T-junction one line passes on behind the other, at another depth).
// The two lines share the corner's 3D point, so its disparity, fitted along the other line,
// is a sample of this one. It is worth having when the other line is better conditioned: a
// segment's disparity error is its position error across its edge over the sine of the edge's
// angle to the epipolar lines (rows), so one of the other line's segments weighs (sin a_other /
// sin a)^2 of one of this line's, and the other line's extrapolation to the corner divides
// that by (1/n + (b - mean b)^2 / S_bb) (least squares over its n segments at b px along it).
// The other line: at least `min_segments` segments within kOnLine of one straight line at
// 20 deg or more to this one (twice the parallel tolerance, so the two lines share no
// segment), parallel to it, all within `reach` px of the corner on one side; its disparity
// fitted to those within kSameDisparity of a first fit. The corner lies within `reach` px
// beyond the end (or a step before it). Of several candidates, the heaviest.
template <class Grid>
bool FindCorner(const std::vector<LineSegment3D>& segments, const Grid& grid,
                const Eigen::Vector2d& origin, const Eigen::Vector2d& u, const LineFit& line,
                double end, int side, double reach, double step, double cos_parallel,
                int min_segments, Sample& corner) {
  const Eigen::Vector2d n(-u.y(), u.x());
  const Eigen::Vector2d p_end = origin + end * u + line.Across(end) * n;
  const Eigen::Vector2d u_line = (u + line.across1 * n).normalized();
  const double sin_line = std::abs(u_line.y());
  const double cos_crossing = std::cos(std::acos(cos_parallel) * 2);
  bool found = false;
  const Eigen::Vector2d box = Eigen::Vector2d::Constant(2 * reach + kOnLine);
  grid.ForBox(p_end - box, p_end + box, [&](int k) {
    const LineSegment3D& seed = segments[k];
    Eigen::Vector2d t(std::cos(seed.orientation_left), std::sin(seed.orientation_left));
    if (std::abs(t.dot(u_line)) >= cos_crossing) return;
    if (std::abs(t.y()) <= sin_line) return;  // no better conditioned than the line
    double lambda = 0, mu = 0;
    if (!Intersect(p_end, u_line, seed.position_left, t, lambda, mu)) return;
    if (side * lambda < -step || side * lambda > reach || std::abs(mu) > reach) return;
    if (mu > 0) t = -t;  // from the corner towards the seed (x = seed + mu t)
    mu = std::abs(mu);
    const Eigen::Vector2d x = p_end + lambda * u_line;
    const Eigen::Vector2d nt(-t.y(), t.x());
    // The other line's segments, and whether either line goes on past the corner.
    std::vector<Sample> other;
    bool through = false;
    grid.ForBox(x - Eigen::Vector2d::Constant(reach + kOnLine),
                x + Eigen::Vector2d::Constant(reach + kOnLine), [&](int j) {
                  if (through) return;
                  const LineSegment3D& s = segments[j];
                  const Eigen::Vector2d ts(std::cos(s.orientation_left),
                                           std::sin(s.orientation_left));
                  const Eigen::Vector2d q = s.position_left - x;
                  if (std::abs(ts.dot(t)) >= cos_parallel && std::abs(q.dot(nt)) <= kOnLine) {
                    const double b = q.dot(t);
                    if (b < -step) through = true;
                    if (b >= -step && b <= reach)
                      other.push_back(Sample{b, q.dot(nt), s.disparity});
                  }
                  if (std::abs(ts.dot(u_line)) >= cos_parallel &&
                      std::abs(q.dot(Eigen::Vector2d(-u_line.y(), u_line.x()))) <= kOnLine) {
                    const double a = side * q.dot(u_line);
                    if (a > step && a <= reach) through = true;
                  }
                });
    if (through || static_cast<int>(other.size()) < min_segments) return;
    // Least squares along the other line, then again on the samples within kSameDisparity.
    double c0 = 0, c1 = 0, e0 = 0, e1 = 0, mean = 0, sbb = 0;
    int count = 0;
    for (int pass = 0; pass < 2; ++pass) {
      double sw = 0, sb = 0, sbb2 = 0, sc = 0, sbc = 0, se = 0, sbe = 0;
      for (const Sample& z : other) {
        if (pass == 1 && std::abs(z.disparity - (e0 + e1 * z.along)) > kSameDisparity) continue;
        sw += 1;
        sb += z.along;
        sbb2 += z.along * z.along;
        sc += z.across;
        sbc += z.along * z.across;
        se += z.disparity;
        sbe += z.along * z.disparity;
      }
      const double det = sw * sbb2 - sb * sb;
      if (sw < min_segments || !(det > 1e-9)) return;
      c1 = (sw * sbc - sb * sc) / det;
      c0 = (sc - c1 * sb) / sw;
      e1 = (sw * sbe - sb * se) / det;
      e0 = (se - e1 * sb) / sw;
      count = static_cast<int>(sw);
      mean = sb / sw;
      sbb = sbb2 - sb * mean;
    }
    // The corner on the fitted other line.
    const Eigen::Vector2d v = (t + c1 * nt).normalized();
    double lambda2 = 0, b = 0;
    if (!Intersect(p_end, u_line, x + c0 * nt, v, lambda2, b)) return;
    if (side * lambda2 < -step || side * lambda2 > reach) return;
    const double weight =
        (v.y() * v.y()) / (sin_line * sin_line) / (1.0 / count + (b - mean) * (b - mean) / sbb);
    if (found && weight <= corner.weight) return;
    const double along = (p_end + lambda2 * u_line - origin).dot(u);
    corner = Sample{along, line.Across(along), e0 + e1 * b, weight, false};
    found = true;
  });
  return found;
}

// The segments within kOnLine of the line through `origin` along `u` and parallel to it, from
// `length` before the origin to `length` beyond the line's other end (at `length`), and the
// line fitted to them (FitSamples, split at the gap). Then the corners at the ends of these
// samples (FindCorner): a corner within 2 kSameDisparity of that fit joins the samples and the
// line is fitted again. On a near-horizontal outline the corners, on the better conditioned
// outlines that meet it, outweigh a lone segment beyond the gap that print has shifted.
template <class Grid>
LineFit FitLine(const std::vector<LineSegment3D>& segments, const Grid& grid,
                const Eigen::Vector2d& origin, const Eigen::Vector2d& u, double length, double step,
                double cos_parallel, int min_segments) {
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
  LineFit own = FitSamples(samples, 0.5 * step);
  if (!own.ok) return own;
  double first = samples.front().along, last = first;
  for (const Sample& s : samples) {
    first = std::min(first, s.along);
    last = std::max(last, s.along);
  }
  own.first = own.corner_first = first;
  own.last = own.corner_last = last;
  if (min_segments <= 0) return own;
  int corners = 0;
  double corner_at[2] = {first, last};
  for (const auto& [at, side] : {std::pair<double, int>{first, -1}, {last, 1}}) {
    Sample corner{0, 0, 0};
    if (!FindCorner(segments, grid, origin, u, own, at, side, length, step, cos_parallel,
                    min_segments, corner)) {
      continue;
    }
    if (std::abs(corner.disparity - own.Disparity(corner.along)) > 2 * kSameDisparity) continue;
    samples.push_back(corner);
    corner_at[side > 0] = corner.along;
    ++corners;
  }
  if (corners == 0) return own;
  // The corners correct the disparity only: the image line stays the one of the line's own
  // samples.
  LineFit fit = FitSamples(samples, 0.5 * step);
  if (!fit.ok) return own;
  fit.across0 = own.across0;
  fit.across1 = own.across1;
  fit.first = first;
  fit.last = last;
  fit.corner_first = corner_at[0];
  fit.corner_last = corner_at[1];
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
  // Every confirmed gap, then the best supported first (the line whose disparity the most
  // evidence agrees with: the outline's own segments and its corners; a line from a print
  // letter's edge to the outline rests on little more than its two ends), then the straightest (a
  // segment whose orientation print has pulled off the outline has a worse angle than its neighbour
  // on the line).
  struct Gap {
    double angle;  // rad: the larger of the two tangents' angles to the connecting vector
    int i, j;
    double support;  // LineFit::support of the gap's line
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
      const LineFit fit =
          FitLine(segments, grid, a.position_left, u, d2, step, cos_parallel, options.min_segments);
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
      // The gap's positions, every step between a and b (its evidence), then those from each
      // corner of the line (FitLine) back to the line's last sample before it, a step apart:
      // the outline goes on to the corner at the corner's depth.
      std::vector<double> alongs;
      for (int k = 1; k <= m; ++k) alongs.push_back(static_cast<double>(k) / (m + 1) * d2);
      for (double x = fit.corner_first + step; x < fit.first - 0.5 * step; x += step) {
        alongs.push_back(x);
      }
      for (double x = fit.corner_last - step; x > fit.last + 0.5 * step; x -= step) {
        alongs.push_back(x);
      }
      int inner = 0;  // confirmed positions in the gap
      for (size_t k = 0; k < alongs.size(); ++k) {
        const Eigen::Vector2d p = on_line(alongs[k]);
        const double disparity = fit.Disparity(alongs[k]);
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
        inner += static_cast<int>(k) < m;
      }
      if (m <= 0 || inner == 0 || inner < options.bridge_min_evidence * m) continue;
      for (LineSegment3D& s : found) {
        // The direction's sense follows the 2D tangent (LineSegment3D::direction).
        const Eigen::Vector3d ahead = s.position + 0.01 * s.position.z() * s.direction;
        if ((cam.Project(ahead) - s.position_left).dot(t) < 0) {
          s.direction = s.direction_stereo = -s.direction;
        }
      }
      gaps.push_back(Gap{angle, i, j, fit.support, std::move(found)});
    }
  }
  std::sort(gaps.begin(), gaps.end(), [](const Gap& x, const Gap& y) {
    if (x.support != y.support) return x.support > y.support;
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
