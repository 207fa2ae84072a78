// SPDX-License-Identifier: MIT
#include "core/edges/contours.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <unordered_map>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

// Spatial hash of segment positions with cells of `cell` metres.
class Grid {
 public:
  Grid(const std::vector<LineSegment3D>& s, double cell) : cell_(cell) {
    for (size_t i = 0; i < s.size(); ++i) cells_[Key(s[i].position)].push_back(static_cast<int>(i));
  }
  template <class F>
  void ForNear(const Eigen::Vector3d& p, F&& f) const {
    const Eigen::Vector3i k = Cell(p);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells_.find(Hash(k + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (int j : it->second) f(j);
        }
      }
    }
  }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static long long Hash(const Eigen::Vector3i& k) {
    return (static_cast<long long>(k.x()) * 73856093LL) ^
           (static_cast<long long>(k.y()) * 19349663LL) ^
           (static_cast<long long>(k.z()) * 83492791LL);
  }
  long long Key(const Eigen::Vector3d& p) const { return Hash(Cell(p)); }
  double cell_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

void SimplifyRange(const std::vector<Eigen::Vector3d>& p, size_t a, size_t b, double tol,
                   std::vector<bool>& keep) {
  if (b <= a + 1) return;
  const Eigen::Vector3d ab = p[b] - p[a];
  const double len = ab.norm();
  double worst = -1;
  size_t worst_i = a;
  for (size_t i = a + 1; i < b; ++i) {
    const Eigen::Vector3d ap = p[i] - p[a];
    const double d = len > 1e-12 ? ab.cross(ap).norm() / len : ap.norm();
    if (d > worst) {
      worst = d;
      worst_i = i;
    }
  }
  if (worst > tol) {
    keep[worst_i] = true;
    SimplifyRange(p, a, worst_i, tol, keep);
    SimplifyRange(p, worst_i, b, tol, keep);
  }
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const ContourId& id) {
  return os << "contour " << id.value;
}

bool Contour::operator==(const Contour& o) const {
  return id == o.id && segments == o.segments && points == o.points && polyline == o.polyline &&
         centre == o.centre && direction == o.direction && length == o.length &&
         confidence == o.confidence && colour_left == o.colour_left &&
         colour_middle == o.colour_middle && colour_right == o.colour_right;
}

std::ostream& operator<<(std::ostream& os, const Contour& c) {
  return os << fmt::format(
             "Contour{{{}: {} segments, centre ({:.4f}, {:.4f}, {:.4f}) m, direction ({:.3f}, "
             "{:.3f}, {:.3f}), length {:.4f} m, {} polyline points}}",
             c.id.value, c.segments.size(), c.centre.x(), c.centre.y(), c.centre.z(),
             c.direction.x(), c.direction.y(), c.direction.z(), c.length, c.polyline.size());
}

void ContourOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("contours.") + field, what);
  };
  if (!(max_link_distance > 0 && max_link_distance <= 20)) {
    fail("max_link_distance", "must be in (0, 20] segment lengths");
  }
  if (!(max_link_angle > 0 && max_link_angle <= 90))
    fail("max_link_angle", "must be in (0, 90] deg");
  if (!(max_direction_change > 0 && max_direction_change <= 90)) {
    fail("max_direction_change", "must be in (0, 90] deg");
  }
  if (!(max_colour_distance > 0)) fail("max_colour_distance", "must be > 0");
  if (!(max_gap_distance >= 0 && max_gap_distance <= 20)) {
    fail("max_gap_distance", "must be in [0, 20] segment lengths");
  }
  if (!(max_gap_angle > 0 && max_gap_angle <= 90)) fail("max_gap_angle", "must be in (0, 90] deg");
  if (min_segments < 2) fail("min_segments", "must be >= 2");
  if (!(polyline_tolerance > 0)) fail("polyline_tolerance", "must be > 0");
  if (refine_half_window < 0 || refine_half_window > 50) {
    fail("refine_half_window", "must be in [0, 50] segments");
  }
  if (!(bridge_max_distance >= 0 && bridge_max_distance <= 40)) {
    fail("bridge_max_distance", "must be in [0, 40] segment lengths");
  }
  if (!(bridge_max_angle > 0 && bridge_max_angle <= 30)) {
    fail("bridge_max_angle", "must be in (0, 30] deg");
  }
  if (!(bridge_min_step > 0)) fail("bridge_min_step", "must be > 0");
  if (!(bridge_min_evidence >= 0 && bridge_min_evidence <= 1)) {
    fail("bridge_min_evidence", "must be in [0, 1]");
  }
  if (!(noise_sigmas >= 0 && noise_sigmas <= 10)) fail("noise_sigmas", "must be in [0, 10]");
}

std::vector<Eigen::Vector3d> SimplifyPolyline(const std::vector<Eigen::Vector3d>& points,
                                              double tolerance) {
  if (points.size() <= 2) return points;
  std::vector<bool> keep(points.size(), false);
  keep.front() = keep.back() = true;
  SimplifyRange(points, 0, points.size() - 1, tolerance, keep);
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < points.size(); ++i) {
    if (keep[i]) out.push_back(points[i]);
  }
  return out;
}

double ContourLinkReach(const std::vector<LineSegment3D>& segments, const ContourOptions& options) {
  double max_len = 0, max_sigma = 0;
  for (const auto& s : segments) {
    max_len = std::max(max_len, s.length);
    max_sigma = std::max(max_sigma, s.depth_sigma);
  }
  return std::hypot(std::max(options.max_link_distance, options.max_gap_distance) * max_len,
                    options.noise_sigmas * std::sqrt(2.0) * max_sigma);
}

ContourLinkTest TestContourLink(const LineSegment3D& a, const LineSegment3D& b,
                                const Eigen::Vector3f& lab_left_a,
                                const Eigen::Vector3f& lab_right_a,
                                const Eigen::Vector3f& lab_left_b,
                                const Eigen::Vector3f& lab_right_b, const ContourOptions& options,
                                ContourLinkMeasure* measure) {
  ContourLinkMeasure local;
  ContourLinkMeasure& m = measure ? *measure : local;
  m = ContourLinkMeasure();
  const double max_angle = options.max_link_angle * kDegToRad;
  const double max_turn = options.max_direction_change * kDegToRad;
  const double max_gap_angle = options.max_gap_angle * kDegToRad;
  const Eigen::Vector2d ta(std::cos(a.orientation_left), std::sin(a.orientation_left));
  const double longer = std::max(a.length, b.length);
  const double noise = options.noise_sigmas * std::hypot(a.depth_sigma, b.depth_sigma);
  const double radius = std::hypot(options.max_link_distance * longer, noise);
  // A gap link needs a gap radius (max_gap_distance 0 turns them off).
  const double gap_radius =
      options.max_gap_distance > 0 ? std::hypot(options.max_gap_distance * longer, noise) : 0;
  const double dist = (b.position - a.position).norm();
  m.distance = longer > 0 ? std::sqrt(std::max(0.0, dist * dist - noise * noise)) / longer : 0;
  m.distance_m = dist;
  m.radius_m = radius;
  m.noise_m = noise;
  if (dist > std::max(radius, gap_radius)) return ContourLinkTest::kFar;
  if (dist < 1e-9) return ContourLinkTest::kCoincident;
  m.gap = dist > radius;
  const Eigen::Vector2d v2 = b.position_left - a.position_left;
  const double d2 = v2.norm();
  if (d2 < 1e-6) return ContourLinkTest::kCoincident;
  const Eigen::Vector2d u2 = v2 / d2;
  const Eigen::Vector2d tb(std::cos(b.orientation_left), std::sin(b.orientation_left));
  m.angle_a = std::acos(std::clamp(std::abs(ta.dot(u2)), 0.0, 1.0));
  m.angle_b = std::acos(std::clamp(std::abs(tb.dot(u2)), 0.0, 1.0));
  m.turn = std::acos(std::clamp(std::abs(ta.dot(tb)), 0.0, 1.0));
  m.end_a = v2.dot(ta) > 0 ? 1 : 0;
  m.end_b = -v2.dot(tb) > 0 ? 1 : 0;
  // Colours on corresponding sides; with opposite tangents the sides swap.
  const bool same = ta.dot(tb) >= 0;
  const double el = (lab_left_a - (same ? lab_left_b : lab_right_b)).norm();
  const double er = (lab_right_a - (same ? lab_right_b : lab_left_b)).norm();
  m.colour = std::min(el, er);
  // Across a gap (samples lost where print or a corner touches the edge) only a nearly
  // straight continuation links.
  const double angle_limit = m.gap ? max_gap_angle : max_angle;
  if (m.angle_a > angle_limit || m.angle_b > angle_limit) return ContourLinkTest::kAngle;
  if (m.turn > (m.gap ? max_gap_angle : max_turn)) return ContourLinkTest::kTurn;
  if (m.colour > options.max_colour_distance) return ContourLinkTest::kColour;
  return ContourLinkTest::kPass;
}

std::vector<Contour> BuildContours(const std::vector<LineSegment3D>& segments,
                                   const ContourOptions& options,
                                   std::vector<std::array<int, 2>>* chain_links) {
  options.Check();
  const int n = static_cast<int>(segments.size());
  if (chain_links) chain_links->assign(n, {-1, -1});
  if (n == 0) return {};
  double max_len = 0;
  for (const auto& s : segments) max_len = std::max(max_len, s.length);
  if (!(max_len > 0)) return {};
  std::vector<Eigen::Vector3f> lab_l(n), lab_r(n);
  for (int i = 0; i < n; ++i) {
    lab_l[i] = LinearRgbToLab(segments[i].colour_left);
    lab_r[i] = LinearRgbToLab(segments[i].colour_right);
  }
  const double max_angle = options.max_link_angle * kDegToRad;
  const double max_turn = options.max_direction_change * kDegToRad;

  // Candidate links between segment ends: end 1 lies ahead along a segment's tangent, end 0
  // behind. Collinearity and co-circularity are judged in the left image, where orientations
  // are accurate to a fraction of a degree; proximity in 3D (relative to depth) keeps links
  // from jumping across depth discontinuities (TestContourLink).
  struct Candidate {
    double score;
    int i, end_i, j, end_j;
  };
  std::vector<Candidate> links;
  const Grid grid(segments, ContourLinkReach(segments, options));
  for (int i = 0; i < n; ++i) {
    grid.ForNear(segments[i].position, [&](int j) {
      if (j <= i) return;  // each pair once
      ContourLinkMeasure m;
      if (TestContourLink(segments[i], segments[j], lab_l[i], lab_r[i], lab_l[j], lab_r[j], options,
                          &m) != ContourLinkTest::kPass) {
        return;
      }
      // Gap links rank after every ordinary link, so they only join ends left free.
      const double score = m.distance_m / m.radius_m + m.angle_a / max_angle +
                           m.angle_b / max_angle + 0.5 * m.turn / max_turn +
                           m.colour / options.max_colour_distance + (m.gap ? 100.0 : 0.0);
      links.push_back(Candidate{score, i, m.end_a, j, m.end_b});
    });
  }
  // Greedy by affinity: the best remaining link whose two ends are still free. Every segment
  // then has at most one neighbour per end, i.e. the links form chains.
  std::sort(links.begin(), links.end(), [](const Candidate& x, const Candidate& y) {
    return x.score != y.score ? x.score < y.score : std::tie(x.i, x.j) < std::tie(y.i, y.j);
  });
  std::vector<std::array<int, 2>> next(n, {-1, -1});
  for (const Candidate& c : links) {
    if (next[c.i][c.end_i] >= 0 || next[c.j][c.end_j] >= 0) continue;
    next[c.i][c.end_i] = c.j;
    next[c.j][c.end_j] = c.i;
  }
  if (chain_links) *chain_links = next;
  // Walk the chains: start at chain ends, then break the remaining cycles anywhere.
  std::vector<bool> used(n, false);
  std::vector<std::vector<int>> chains;
  auto degree = [&](int i) { return (next[i][0] >= 0) + (next[i][1] >= 0); };
  auto walk = [&](int start) {
    std::vector<int> chain{start};
    used[start] = true;
    int prev = -1, cur = start;
    while (true) {
      int nxt = -1;
      for (int end = 0; end < 2; ++end) {
        const int c = next[cur][end];
        if (c >= 0 && c != prev && !used[c]) nxt = c;
      }
      if (nxt < 0) break;
      used[nxt] = true;
      chain.push_back(nxt);
      prev = cur;
      cur = nxt;
    }
    return chain;
  };
  for (int i = 0; i < n; ++i) {
    if (!used[i] && degree(i) <= 1) chains.push_back(walk(i));
  }
  for (int i = 0; i < n; ++i) {
    if (!used[i]) chains.push_back(walk(i));
  }

  std::vector<Contour> out;
  for (const std::vector<int>& chain : chains) {
    if (static_cast<int>(chain.size()) < options.min_segments) continue;
    Contour c;
    c.segments = chain;
    double mean_len = 0;
    for (int i : chain) {
      c.points.push_back(segments[i].position);
      c.centre += segments[i].position;
      c.confidence += segments[i].confidence;
      mean_len += segments[i].length;
    }
    const double k = static_cast<double>(chain.size());
    c.centre /= k;
    c.confidence /= k;
    mean_len /= k;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : c.points) cov += (p - c.centre) * (p - c.centre).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    c.direction = eig.eigenvectors().col(2).normalized();
    if (c.direction.dot(c.points.back() - c.points.front()) < 0) c.direction = -c.direction;
    // Side colours relative to the chain direction: a segment pointing against the local chain
    // direction has its sides swapped. Per-channel medians, not means: along a printed label
    // a side sample now and then lands on a letter or stripe, and the median keeps the
    // surface's own colour that co-colority compares.
    std::array<std::vector<float>, 9> channels;
    for (size_t m = 0; m < chain.size(); ++m) {
      const LineSegment3D& s = segments[chain[m]];
      const Eigen::Vector3d local =
          m + 1 < chain.size() ? c.points[m + 1] - c.points[m] : c.points[m] - c.points[m - 1];
      const bool along = s.direction.dot(local) >= 0;
      const Eigen::Vector3f& l = along ? s.colour_left : s.colour_right;
      const Eigen::Vector3f& r = along ? s.colour_right : s.colour_left;
      for (int ch = 0; ch < 3; ++ch) {
        channels[ch].push_back(l[ch]);
        channels[3 + ch].push_back(s.colour_middle[ch]);
        channels[6 + ch].push_back(r[ch]);
      }
    }
    auto median = [](std::vector<float>& v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    for (int ch = 0; ch < 3; ++ch) {
      c.colour_left[ch] = median(channels[ch]);
      c.colour_middle[ch] = median(channels[3 + ch]);
      c.colour_right[ch] = median(channels[6 + ch]);
    }
    c.polyline = SimplifyPolyline(c.points, options.polyline_tolerance * mean_len);
    for (size_t m = 1; m < c.polyline.size(); ++m)
      c.length += (c.polyline[m] - c.polyline[m - 1]).norm();
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(), [](const Contour& a, const Contour& b) {
    return a.segments.size() > b.segments.size();
  });
  for (size_t i = 0; i < out.size(); ++i) out[i].id = ContourId{static_cast<int>(i)};
  return out;
}

void RefineAlongContours(const std::vector<Contour>& contours, const ContourOptions& options,
                         std::vector<LineSegment3D>& segments) {
  const int k = options.refine_half_window;
  if (k <= 0) return;
  for (const Contour& c : contours) {
    const int m = static_cast<int>(c.segments.size());
    for (int i = 0; i < m; ++i) {
      const int lo = std::max(0, i - k), hi = std::min(m - 1, i + k);
      if (hi - lo < 2) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int q = lo; q <= hi; ++q) mean += c.points[q];
      mean /= static_cast<double>(hi - lo + 1);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int q = lo; q <= hi; ++q) cov += (c.points[q] - mean) * (c.points[q] - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      Eigen::Vector3d dir = eig.eigenvectors().col(2).normalized();
      LineSegment3D& s = segments[c.segments[i]];
      if (dir.dot(s.direction_stereo) < 0) dir = -dir;
      s.direction = dir;
    }
  }
}

}  // namespace ecvgrasp
