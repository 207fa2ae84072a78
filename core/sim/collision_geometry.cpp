// SPDX-License-Identifier: MIT
#include "core/sim/collision_geometry.h"

#include <LinearMath/btConvexHullComputer.h>
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/common/errors.h"

namespace ecvgrasp {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Runs Bullet's exact hull (Preparata-Hong) on the points; empty when degenerate.
bool ComputeHull(const std::vector<Eigen::Vector3d>& points, btConvexHullComputer& hull) {
  if (points.size() < 4) return false;
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Eigen::Vector3d& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  return hull.faces.size() >= 4;
}

// The hull computer works on quantised coordinates (its vertices are off by up to ~1e-4 of
// the extent); the original input point of a hull vertex is exact.
Eigen::Vector3d HullVertex(const btConvexHullComputer& hull, int i,
                           const std::vector<Eigen::Vector3d>& points) {
  return points[hull.original_vertex_index[i]];
}

// Ring of `n` points of radius r at height z (one point on the axis when r == 0).
void AddRing(std::vector<Eigen::Vector3d>& out, double r, double z, int n, double phase = 0) {
  if (r <= 0) {
    out.emplace_back(0, 0, z);
    return;
  }
  for (int k = 0; k < n; ++k) {
    const double a = phase + kTwoPi * k / n;
    out.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
}

// Radius of the profile at height z on the segment a-b (z_a < z_b).
double RadiusAt(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z) {
  const double t = (z - a.y()) / (b.y() - a.y());
  return a.x() + t * (b.x() - a.x());
}

[[noreturn]] void ShapeError(const SceneObject& object, const std::string& what) {
  const std::string where =
      object.model_file.empty() ? "object '" + object.name + "'" : object.model_file.string();
  throw InputError(where, "shape", what);
}

// Slabs of the solid of revolution between heights z_lo and z_hi (one convex piece per
// profile segment with some height inside the range).
void AddRevolutionSlabs(const std::vector<Eigen::Vector2d>& profile, double z_lo, double z_hi,
                        int n, std::vector<std::vector<Eigen::Vector3d>>& pieces) {
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const Eigen::Vector2d& a = profile[i];
    const Eigen::Vector2d& b = profile[i + 1];
    if (!(b.y() > a.y())) continue;  // flat annulus: covered by the neighbouring slabs
    const double za = std::max(a.y(), z_lo), zb = std::min(b.y(), z_hi);
    if (!(zb > za)) continue;
    std::vector<Eigen::Vector3d> pts;
    AddRing(pts, RadiusAt(a, b, za), za, n);
    AddRing(pts, RadiusAt(a, b, zb), zb, n);
    pieces.push_back(std::move(pts));
  }
}

// The wall of an open vessel between z_lo and the rim as wedges: outer radius from the
// profile, inner radius `wall` less.
void AddVesselWall(const std::vector<Eigen::Vector2d>& profile, double z_lo, double wall, int n,
                   std::vector<std::vector<Eigen::Vector3d>>& pieces) {
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const Eigen::Vector2d& a = profile[i];
    const Eigen::Vector2d& b = profile[i + 1];
    if (!(b.y() > a.y())) continue;
    const double za = std::max(a.y(), z_lo), zb = b.y();
    if (!(zb > za)) continue;
    const double ra = RadiusAt(a, b, za), rb = RadiusAt(a, b, zb);
    for (int k = 0; k < n; ++k) {
      std::vector<Eigen::Vector3d> pts;
      for (int side = 0; side < 2; ++side) {
        const double ang = kTwoPi * (k + side) / n;
        const double c = std::cos(ang), s = std::sin(ang);
        for (const auto& [r, z] : {std::pair{ra, za}, {rb, zb}}) {
          const double r_in = std::max(r - wall, 0.0);
          pts.emplace_back(r * c, r * s, z);
          pts.emplace_back(r_in * c, r_in * s, z);
        }
      }
      pieces.push_back(std::move(pts));
    }
  }
}

MassProperties FromSecondMoment(double volume, const Eigen::Vector3d& centroid,
                                const Eigen::Matrix3d& second_moment_about_origin) {
  MassProperties m;
  m.volume = volume;
  m.centre_of_mass = centroid;
  const Eigen::Matrix3d c = second_moment_about_origin - volume * centroid * centroid.transpose();
  const Eigen::Matrix3d inertia = c.trace() * Eigen::Matrix3d::Identity() - c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia / volume);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  // Near-diagonal tensors (symmetric solids) keep the object's own axes, so a can's principal
  // frame is its frame rather than an arbitrary rotation about z.
  const Eigen::Matrix3d unit = inertia / volume;
  const double off = unit.cwiseAbs().sum() - unit.diagonal().cwiseAbs().sum();
  if (off <= 1e-9 * unit.trace()) {
    m.object_from_principal.setIdentity();
    m.unit_inertia = unit.diagonal();
  } else {
    m.object_from_principal = axes;
    m.unit_inertia = eig.eigenvalues();
  }
  return m;
}

// At most `max_points` hull vertices: the support points of the hull in evenly spread
// directions (a Fibonacci sphere), an inner approximation that keeps the extreme points.
std::vector<Eigen::Vector3d> LimitHullPoints(const std::vector<Eigen::Vector3d>& hull,
                                             int max_points) {
  if (static_cast<int>(hull.size()) <= max_points) return hull;
  std::vector<char> used(hull.size(), 0);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < max_points; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / max_points;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d d(r * std::cos(golden * i), r * std::sin(golden * i), z);
    size_t best = 0;
    for (size_t k = 1; k < hull.size(); ++k) {
      if (hull[k].dot(d) > hull[best].dot(d)) best = k;
    }
    used[best] = 1;
  }
  std::vector<Eigen::Vector3d> out;
  for (size_t k = 0; k < hull.size(); ++k) {
    if (used[k]) out.push_back(hull[k]);
  }
  return ConvexHullVertices(out);
}

}  // namespace

std::vector<Eigen::Vector3d> ConvexHullVertices(const std::vector<Eigen::Vector3d>& points) {
  btConvexHullComputer hull;
  if (!ComputeHull(points, hull)) return {};
  std::vector<Eigen::Vector3d> out;
  out.reserve(hull.vertices.size());
  for (int i = 0; i < hull.vertices.size(); ++i) out.push_back(HullVertex(hull, i, points));
  return out;
}

HullMass ConvexHullMass(const std::vector<Eigen::Vector3d>& points) {
  HullMass m;
  btConvexHullComputer hull;
  if (!ComputeHull(points, hull)) return m;
  // Tetrahedra from a vertex of the hull to every triangle of its faces (fans). For a
  // tetrahedron p0..p3: V = det[p1-p0, p2-p0, p3-p0] / 6 and
  // integral of x x^T dV = V/20 (sum_i p_i p_i^T + s s^T), s = sum_i p_i.
  const Eigen::Vector3d p0 = HullVertex(hull, 0, points);
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* start = &hull.edges[hull.faces[f]];
    std::vector<Eigen::Vector3d> poly;
    const btConvexHullComputer::Edge* e = start;
    do {
      poly.push_back(HullVertex(hull, e->getTargetVertex(), points));
      e = e->getNextEdgeOfFace();
    } while (e != start);
    for (size_t k = 1; k + 1 < poly.size(); ++k) {
      const Eigen::Vector3d& p1 = poly[0];
      const Eigen::Vector3d& p2 = poly[k];
      const Eigen::Vector3d& p3 = poly[k + 1];
      const double v = (p1 - p0).dot((p2 - p0).cross(p3 - p0)) / 6.0;
      const Eigen::Vector3d s = p0 + p1 + p2 + p3;
      m.volume += v;
      first_moment += v * s / 4.0;
      m.second_moment += v / 20.0 *
                         (p0 * p0.transpose() + p1 * p1.transpose() + p2 * p2.transpose() +
                          p3 * p3.transpose() + s * s.transpose());
    }
  }
  // Face loops are counter-clockwise seen from outside, so volumes come out positive; guard
  // against the opposite convention anyway.
  if (m.volume < 0) {
    m.volume = -m.volume;
    first_moment = -first_moment;
    m.second_moment = -m.second_moment;
  }
  if (m.volume > 0) m.centroid = first_moment / m.volume;
  return m;
}

std::ostream& operator<<(std::ostream& os, const CollisionGeometry& g) {
  switch (g.kind) {
    case CollisionGeometry::Kind::kBox:
      os << "box half extents " << g.box_half_extents.transpose();
      break;
    case CollisionGeometry::Kind::kCylinder:
      os << "cylinder r " << g.radius << " half height " << g.half_height;
      break;
    case CollisionGeometry::Kind::kConvexPieces:
      os << g.pieces.size() << " convex pieces";
      break;
  }
  return os << ", volume " << g.mass.volume << " m^3, com " << g.mass.centre_of_mass.transpose();
}

CollisionGeometry MakeCollisionGeometry(const SceneObject& object,
                                        const CollisionGeometryOptions& options) {
  CollisionGeometry g;
  const Shape& shape = object.shape;
  const int n = std::max(8, options.round_segments);
  switch (shape.kind) {
    case Shape::Kind::kBox: {
      g.kind = CollisionGeometry::Kind::kBox;
      g.box_half_extents = shape.box_size / 2;
      const Eigen::Vector3d s = shape.box_size;
      g.mass.volume = s.prod();
      g.mass.unit_inertia =
          Eigen::Vector3d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                          s.x() * s.x() + s.y() * s.y()) /
          12.0;
      return g;
    }
    case Shape::Kind::kCylinder: {
      g.kind = CollisionGeometry::Kind::kCylinder;
      g.radius = shape.radius;
      g.half_height = shape.height / 2;
      const double r2 = shape.radius * shape.radius, h2 = shape.height * shape.height;
      g.mass.volume = M_PI * r2 * shape.height;
      g.mass.unit_inertia = Eigen::Vector3d(r2 / 4 + h2 / 12, r2 / 4 + h2 / 12, r2 / 2);
      return g;
    }
    case Shape::Kind::kRevolution: {
      g.kind = CollisionGeometry::Kind::kConvexPieces;
      const auto& profile = shape.profile;
      if (profile.size() < 2) ShapeError(object, "a revolution profile needs two points");
      const double z0 = profile.front().y(), z1 = profile.back().y();
      if (shape.open_top) {
        const double wall = std::max(shape.wall, options.min_wall);
        const double floor_z = std::min(z0 + wall, z1);
        AddRevolutionSlabs(profile, z0, floor_z, n, g.pieces);
        AddVesselWall(profile, floor_z, wall, n, g.pieces);
      } else {
        AddRevolutionSlabs(profile, z0, z1, n, g.pieces);
      }
      break;
    }
    case Shape::Kind::kMesh: {
      g.kind = CollisionGeometry::Kind::kConvexPieces;
      std::vector<Eigen::Vector3d> pts;
      for (const MeshPart& part : object.parts) {
        for (const Eigen::Vector3f& v : part.mesh.vertices) pts.push_back(v.cast<double>());
      }
      std::vector<Eigen::Vector3d> hull = ConvexHullVertices(pts);
      if (hull.empty()) ShapeError(object, "the mesh is flat or empty (no convex hull)");
      g.pieces.push_back(LimitHullPoints(hull, options.max_hull_points));
      break;
    }
  }
  // Mass properties of the union of pieces (they only share faces).
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (auto& piece : g.pieces) {
    piece = ConvexHullVertices(piece);
    const HullMass hm = ConvexHullMass(piece);
    volume += hm.volume;
    first += hm.volume * hm.centroid;
    second += hm.second_moment;
  }
  g.pieces.erase(
      std::remove_if(g.pieces.begin(), g.pieces.end(), [](const auto& p) { return p.size() < 4; }),
      g.pieces.end());
  if (g.pieces.empty() || !(volume > 0)) ShapeError(object, "the shape has no volume");
  g.mass = FromSecondMoment(volume, first / volume, second);
  return g;
}

}  // namespace ecvgrasp
