// SPDX-License-Identifier: MIT
#include "core/texture/seams.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"
#include "core/geometry/plane.h"

namespace ecvgrasp {

void SeamOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("seams.") + field, what);
  };
  if (!(min_side_delta_e >= 0)) fail("min_side_delta_e", "must be >= 0");
  if (!(max_line_residual_spacings > 0)) fail("max_line_residual_spacings", "must be > 0");
  if (!(band_spacings > 0)) fail("band_spacings", "must be > 0");
  if (!(gap_spacings >= 0 && gap_spacings < band_spacings)) {
    fail("gap_spacings", "must be in [0, band_spacings)");
  }
  if (!(face_spacings > 0)) fail("face_spacings", "must be > 0");
  if (min_side_texlets < 3) fail("min_side_texlets", "must be >= 3 (a plane fit)");
  if (!(face_angle_deg > 0 && face_angle_deg <= 90)) fail("face_angle_deg", "must be in (0, 90]");
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg <= 90)) {
    fail("max_normal_angle_deg", "must be in (0, 90] deg");
  }
  if (!(min_step_spacings > 0)) fail("min_step_spacings", "must be > 0");
  if (!(max_step_spacings > min_step_spacings)) fail("max_step_spacings", "must be > min_step");
  if (!(min_step_to_rms >= 0)) fail("min_step_to_rms", "must be >= 0");
  if (!(window_spacings > 0)) fail("window_spacings", "must be > 0");
  if (min_window_texlets < 1) fail("min_window_texlets", "must be >= 1");
}

bool Seam::operator==(const Seam& o) const {
  return contour == o.contour && a == o.a && b == o.b && step == o.step &&
         side_delta_e == o.side_delta_e && side_texlets[0] == o.side_texlets[0] &&
         side_texlets[1] == o.side_texlets[1];
}

std::ostream& operator<<(std::ostream& os, const Seam& s) {
  return os << fmt::format(
             "Seam{{contour {}: ({:.1f}, {:.1f}) to ({:.1f}, {:.1f}) px, step {:.2f} mm, sides "
             "Delta E {:.1f}, {} and {} texlets}}",
             s.contour.value, s.a.x(), s.a.y(), s.b.x(), s.b.y(), s.step * 1000, s.side_delta_e,
             s.side_texlets[0], s.side_texlets[1]);
}

namespace {

// A line in the left image: centre, unit direction and normal (n = (-d.y, d.x)).
struct Line2 {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();
  double along(const Eigen::Vector2d& p) const { return (p - centre).dot(dir); }
  double across(const Eigen::Vector2d& p) const { return (p - centre).dot(normal); }
};

// Principal line of points and the RMS distance of the points from it.
Line2 FitLine(const std::vector<Eigen::Vector2d>& pts, double* rms) {
  Line2 l;
  for (const auto& p : pts) l.centre += p;
  l.centre /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - l.centre) * (p - l.centre).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  l.dir = eig.eigenvectors().col(1).normalized();
  l.normal = Eigen::Vector2d(-l.dir.y(), l.dir.x());
  *rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)) / static_cast<double>(pts.size()));
  return l;
}

// A plane through points, refitted once without the points farther from the first fit than
// three times the median distance (texlets of another face at the band's edge).
struct SidePlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();  // towards the camera
  int texlets = 0;
  double rms = 0;  // m, of the fitted texlets
  bool valid = false;
  double Distance(const Eigen::Vector3d& p) const { return normal.dot(p - centroid); }
};

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

SidePlane RobustPlane(const std::vector<Eigen::Vector3d>& pts, int min_points) {
  SidePlane out;
  if (static_cast<int>(pts.size()) < min_points) return out;
  PlaneFit fit = FitPlane(pts);
  if (!fit.valid) return out;
  std::vector<double> dist;
  for (const auto& p : pts) dist.push_back(std::abs(fit.normal.dot(p - fit.centroid)));
  const double limit = 3 * Median(dist);
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (dist[i] <= limit) kept.push_back(pts[i]);
  }
  if (static_cast<int>(kept.size()) < min_points) return out;
  fit = FitPlane(kept);
  if (!fit.valid) return out;
  out.centroid = fit.centroid;
  out.normal = fit.normal.dot(fit.centroid) > 0 ? -fit.normal : fit.normal;
  out.texlets = static_cast<int>(kept.size());
  double ss = 0;
  for (const auto& p : kept) ss += std::pow(out.Distance(p), 2);
  out.rms = std::sqrt(ss / static_cast<double>(kept.size()));
  out.valid = true;
  return out;
}

// Texlets by side of the line within the band, with their along-line coordinate (px).
struct Banded {
  int texlet;
  int side;  // 0: across < 0, 1: across > 0
  double along;
};

std::vector<Banded> Band(const Line2& line, const std::vector<Texlet>& texlets, double gap,
                         double band) {
  std::vector<Banded> out;
  for (const Texlet& t : texlets) {
    const double b = line.across(t.cell_centre);
    if (std::abs(b) < gap || std::abs(b) > band) continue;
    out.push_back({t.id.value, b > 0 ? 1 : 0, line.along(t.cell_centre)});
  }
  return out;
}

// The texlets on one side of the line (|across| in [gap, reach], along within reach of the
// contour's extent [s0, s1]) that are 3D-linked, directly or through each other, to the texlets
// of the band beside the contour on that side, with normals within the angle of theirs.
std::vector<Eigen::Vector3d> SideTexlets(const Line2& line, const std::vector<Banded>& band,
                                         const std::vector<Texlet>& texlets, int side, double s0,
                                         double s1, double gap, double reach, double cos_angle) {
  std::vector<char> seen(texlets.size(), 0);
  std::vector<int> stack;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const Banded& t : band) {
    if (t.side == side && t.along >= s0 && t.along <= s1) {
      seen[t.texlet] = 1;
      stack.push_back(t.texlet);
      normal += texlets[t.texlet].normal;
    }
  }
  if (stack.empty()) return {};
  normal.normalize();
  std::vector<Eigen::Vector3d> out;
  while (!stack.empty()) {
    const Texlet& t = texlets[stack.back()];
    stack.pop_back();
    out.push_back(t.position);
    for (TexletId j : t.neighbours) {
      if (seen[j.value]) continue;
      const Eigen::Vector2d& p = texlets[j.value].cell_centre;
      const double a = line.along(p), b = line.across(p);
      if ((b > 0) != (side == 1) || std::abs(b) < gap || std::abs(b) > reach) continue;
      if (a < s0 - reach || a > s1 + reach) continue;
      // Not around a crease onto another face (the links allow a gradual turn).
      if (texlets[j.value].normal.dot(normal) < cos_angle) continue;
      seen[j.value] = 1;
      stack.push_back(j.value);
    }
  }
  return out;
}

// Distance between the two planes where the left camera's ray through pixel `px` meets them
// (m, along the first plane's normal); infinite when the ray misses one of them.
double StepAt(const SidePlane planes[2], const Eigen::Vector2d& px, const StereoRig& rig) {
  const Eigen::Vector3d ray = rig.camera.RayZ1(px.x(), px.y());
  Eigen::Vector3d hit[2];
  for (int side = 0; side < 2; ++side) {
    const double denom = planes[side].normal.dot(ray);
    if (std::abs(denom) < 1e-9) return std::numeric_limits<double>::infinity();
    hit[side] = planes[side].normal.dot(planes[side].centroid) / denom * ray;
  }
  return std::abs(planes[0].normal.dot(hit[1] - hit[0]));
}

// Whether the window [s - w, s + w] along the line still shows the two faces: each side holds
// enough texlets, each side's median distance to its own plane is under half the step, and the
// two planes are still at least half the step apart where they meet the line.
bool WindowShowsStep(const Line2& line, const std::vector<Banded>& band,
                     const std::vector<Texlet>& texlets, const SidePlane planes[2], double s,
                     double w, double step, int min_texlets, const StereoRig& rig) {
  std::vector<double> own[2];
  for (const Banded& t : band) {
    if (std::abs(t.along - s) > w) continue;
    own[t.side].push_back(planes[t.side].Distance(texlets[t.texlet].position));
  }
  for (int side = 0; side < 2; ++side) {
    if (static_cast<int>(own[side].size()) < min_texlets) return false;
    if (std::abs(Median(own[side])) > 0.5 * step) return false;
  }
  return StepAt(planes, line.centre + s * line.dir, rig) >= 0.5 * step;
}

// 2D segments p-q and a-b properly cross (each pair of ends on opposite sides of the other).
bool Cross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a,
           const Eigen::Vector2d& b) {
  auto orient = [](const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    const Eigen::Vector2d x = u - o, y = v - o;
    return x.x() * y.y() - x.y() * y.x();
  };
  const double d1 = orient(a, b, p), d2 = orient(a, b, q);
  const double d3 = orient(p, q, a), d4 = orient(p, q, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

}  // namespace

std::vector<Seam> FindSeams(const std::vector<Contour>& contours,
                            const std::vector<LineSegment3D>& segments,
                            const std::vector<Texlet>& texlets, const HexGrid& grid,
                            const StereoRig& rig, const SeamOptions& options) {
  options.Check();
  std::vector<Seam> seams;
  if (!options.enabled) return seams;
  const double pitch = grid.col_pitch;  // px: one grid spacing in the image
  const double cos_parallel = std::cos(options.max_normal_angle_deg * kDegToRad);
  for (const Contour& c : contours) {
    const double delta_e = DeltaE(c.colour_left, c.colour_right);
    if (delta_e < options.min_side_delta_e || c.segments.size() < 2) continue;
    std::vector<Eigen::Vector2d> pts;
    for (int i : c.segments) pts.push_back(segments[i].position_left);
    double rms = 0;
    const Line2 line = FitLine(pts, &rms);
    if (rms > options.max_line_residual_spacings * pitch) continue;
    // Runs of measured segments (contour bridges, left_index -1, only say that the outline goes
    // on; beyond a touching box's corner it goes on along another face): the seam is tested on
    // each run of two or more, longest first, and extended from there as before.
    std::vector<std::pair<size_t, size_t>> runs;
    for (size_t k = 0; k < c.segments.size();) {
      if (segments[c.segments[k]].left_index < 0) {
        ++k;
        continue;
      }
      size_t e = k;
      while (e < c.segments.size() && segments[c.segments[e]].left_index >= 0) ++e;
      if (e - k >= 2) runs.emplace_back(k, e);
      k = e;
    }
    // No measured segment at all (segments made without primitives): the whole contour.
    if (runs.empty()) runs.emplace_back(0, c.segments.size());
    std::stable_sort(runs.begin(), runs.end(), [](const auto& x, const auto& y) {
      return x.second - x.first > y.second - y.first;
    });
    auto try_run = [&](size_t first, size_t last) {
      double s0 = 1e18, s1 = -1e18;
      for (size_t k = first; k < last; ++k) {
        s0 = std::min(s0, line.along(pts[k]));
        s1 = std::max(s1, line.along(pts[k]));
      }
      const std::vector<Banded> band =
          Band(line, texlets, options.gap_spacings * pitch, options.band_spacings * pitch);
      // Each side's plane from the texlets 3D-linked to the band beside the contour, on that side
      // and within face_spacings of the line: the faces' planes, not a strip's, whose tilt
      // across a narrow strip would be poorly fixed.
      std::vector<Eigen::Vector3d> side_points[2];
      for (int side = 0; side < 2; ++side) {
        side_points[side] = SideTexlets(line, band, texlets, side, s0, s1,
                                        options.gap_spacings * pitch, options.face_spacings * pitch,
                                        std::cos(options.face_angle_deg * kDegToRad));
      }
      SidePlane planes[2] = {RobustPlane(side_points[0], options.min_side_texlets),
                             RobustPlane(side_points[1], options.min_side_texlets)};
      if (!planes[0].valid || !planes[1].valid) return false;
      if (planes[0].normal.dot(planes[1].normal) < cos_parallel) return false;
      // The step where the two faces meet: the planes' distance at the contour's points.
      double sum = 0;
      for (size_t k = first; k < last; ++k) {
        sum += planes[0].Distance(c.points[k]) - planes[1].Distance(c.points[k]);
      }
      const double step = std::abs(sum / static_cast<double>(last - first));
      const double spacing = GridSpacingAt(grid, rig, c.centre.z());
      if (step < options.min_step_spacings * spacing ||
          step > options.max_step_spacings * spacing) {
        return false;
      }
      // The step stands out of both sides' scatter (a poor fit of a narrow strip does not).
      if (step < options.min_step_to_rms * std::max(planes[0].rms, planes[1].rms)) return false;
      // Extend each end while the window beyond it still shows the two faces.
      const double w = options.window_spacings * pitch, stride = 0.5 * pitch;
      for (const double sign : {1.0, -1.0}) {
        double& end = sign > 0 ? s1 : s0;
        while (WindowShowsStep(line, band, texlets, planes, end + sign * stride, w, step,
                               options.min_window_texlets, rig)) {
          end += sign * stride;
        }
      }
      Seam seam;
      seam.contour = c.id;
      seam.a = line.centre + (s0 - 0.5 * pitch) * line.dir;
      seam.b = line.centre + (s1 + 0.5 * pitch) * line.dir;
      seam.step = step;
      seam.side_delta_e = delta_e;
      seam.side_texlets[0] = planes[0].texlets;
      seam.side_texlets[1] = planes[1].texlets;
      seams.push_back(seam);
      return true;
    };
    for (const auto& [first, last] : runs) {
      if (try_run(first, last)) break;
    }
  }
  return seams;
}

int CutLinksAcrossSeams(const std::vector<Seam>& seams, std::vector<Texlet>& texlets) {
  if (seams.empty()) return 0;
  int cut = 0;
  for (Texlet& t : texlets) {
    std::vector<TexletId> kept;
    for (TexletId j : t.neighbours) {
      const Eigen::Vector2d& q = texlets[j.value].cell_centre;
      const bool crosses = std::any_of(seams.begin(), seams.end(), [&](const Seam& s) {
        return Cross(t.cell_centre, q, s.a, s.b);
      });
      if (crosses) {
        cut += t.id.value < j.value;  // each link once
      } else {
        kept.push_back(j);
      }
    }
    t.neighbours = std::move(kept);
  }
  return cut;
}

}  // namespace ecvgrasp
