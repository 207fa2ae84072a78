// SPDX-License-Identifier: MIT
#include "core/texture/surfling.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/geometry/plane.h"
#include "core/texture/union_find.h"

namespace ecvgrasp {

void SurflingOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("surflings.") + field, what);
  };
  if (!(colour_delta_e >= 0)) fail("colour_delta_e", "must be >= 0");
  if (min_texlets < 1) fail("min_texlets", "must be >= 1");
  if (max_texlets < 2 * min_texlets - 1) {
    fail("max_texlets",
         fmt::format("must be at least 2 * min_texlets - 1 = {} so that splitting keeps sizes in "
                     "range, got {}",
                     2 * min_texlets - 1, max_texlets));
  }
  if (target_texlets < min_texlets || target_texlets > max_texlets) {
    fail("target_texlets", fmt::format("must be in [min_texlets, max_texlets] = [{}, {}], got {}",
                                       min_texlets, max_texlets, target_texlets));
  }
  if (kmeans_iterations < 1) fail("kmeans_iterations", "must be >= 1");
  if (!(fold_split_sigmas >= 0 && std::isfinite(fold_split_sigmas))) {
    fail("fold_split_sigmas", fmt::format("must be >= 0, got {}", fold_split_sigmas));
  }
}

bool Surfling::operator==(const Surfling& o) const {
  return id == o.id && texlets == o.texlets && pool == o.pool && centre == o.centre &&
         normal == o.normal && major_axis == o.major_axis && length == o.length &&
         width == o.width && colour == o.colour && confidence == o.confidence &&
         centre_sigma == o.centre_sigma && normal_sigma == o.normal_sigma && surface == o.surface &&
         boundary == o.boundary && boundary_direction == o.boundary_direction &&
         boundary_point == o.boundary_point && corner == o.corner && on_table == o.on_table;
}

std::ostream& operator<<(std::ostream& os, const Surfling& s) {
  os << "Surfling{id " << s.id << ", " << s.texlets.size() << " texlets, c ["
     << s.centre.transpose() << "], n [" << s.normal.transpose() << "], " << s.length * 1000
     << " x " << s.width * 1000 << " mm, surface " << s.surface;
  if (s.boundary) os << ", boundary dir [" << s.boundary_direction.transpose() << "]";
  if (s.corner) os << ", corner";
  if (s.on_table) os << ", on table";
  return os << "}";
}

namespace {

using Cluster = std::vector<int>;  // indices into the pool's point list

constexpr int kChunkSurflings = 16;         // surflings per k-means chunk of a large pool
constexpr double kFoldFloorSpacings = 0.1;  // least RMS plane distance of a straddling cluster

Eigen::Vector3d Mean(const std::vector<Eigen::Vector3d>& pts, const Cluster& c) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int i : c) m += pts[i];
  return m / static_cast<double>(c.size());
}

// Lloyd's k-means with k-means++ seeding; deterministic for a given generator state.
std::vector<Cluster> KMeans(const std::vector<Eigen::Vector3d>& pts, int k, int iterations,
                            std::mt19937& rng) {
  const int n = static_cast<int>(pts.size());
  std::vector<Eigen::Vector3d> centres;
  centres.push_back(pts[std::uniform_int_distribution<int>(0, n - 1)(rng)]);
  std::vector<double> d2(n, std::numeric_limits<double>::max());
  while (static_cast<int>(centres.size()) < k) {
    double total = 0;
    for (int i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], (pts[i] - centres.back()).squaredNorm());
      total += d2[i];
    }
    if (!(total > 0)) break;
    double pick = std::uniform_real_distribution<double>(0, total)(rng);
    int chosen = n - 1;
    for (int i = 0; i < n; ++i) {
      pick -= d2[i];
      if (pick <= 0) {
        chosen = i;
        break;
      }
    }
    centres.push_back(pts[chosen]);
  }
  std::vector<int> label(n, -1);
  for (int it = 0; it < iterations; ++it) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      double best_d = std::numeric_limits<double>::max();
      for (size_t c = 0; c < centres.size(); ++c) {
        const double d = (pts[i] - centres[c]).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = static_cast<int>(c);
        }
      }
      if (label[i] != best) {
        label[i] = best;
        changed = true;
      }
    }
    if (!changed) break;
    std::vector<Eigen::Vector3d> sum(centres.size(), Eigen::Vector3d::Zero());
    std::vector<int> cnt(centres.size(), 0);
    for (int i = 0; i < n; ++i) {
      sum[label[i]] += pts[i];
      ++cnt[label[i]];
    }
    for (size_t c = 0; c < centres.size(); ++c) {
      if (cnt[c] > 0) centres[c] = sum[c] / cnt[c];
    }
  }
  std::vector<Cluster> clusters(centres.size());
  for (int i = 0; i < n; ++i) clusters[label[i]].push_back(i);
  clusters.erase(
      std::remove_if(clusters.begin(), clusters.end(), [](const Cluster& c) { return c.empty(); }),
      clusters.end());
  return clusters;
}

// Splits a cluster in two halves at the median along its principal axis.
std::pair<Cluster, Cluster> Bisect(const std::vector<Eigen::Vector3d>& pts, Cluster c) {
  std::vector<Eigen::Vector3d> p;
  for (int i : c) p.push_back(pts[i]);
  const PlaneFit fit = FitPlane(p);
  const Eigen::Vector3d axis = fit.major_axis;
  std::stable_sort(c.begin(), c.end(),
                   [&](int a, int b) { return pts[a].dot(axis) < pts[b].dot(axis); });
  const size_t half = c.size() / 2;
  Cluster a(c.begin(), c.begin() + half), b(c.begin() + half, c.end());
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return {a, b};
}

// Enforces min <= size <= max on the clusters of one pool (whose size is >= min).
std::vector<Cluster> EnforceSizes(const std::vector<Eigen::Vector3d>& pts,
                                  std::vector<Cluster> clusters, int min_size, int max_size) {
  std::vector<Cluster> out;
  std::vector<Cluster> todo = std::move(clusters);
  auto settle = [&](Cluster c, auto&& self) -> void {
    if (static_cast<int>(c.size()) <= max_size) {
      out.push_back(std::move(c));
      return;
    }
    auto [a, b] = Bisect(pts, std::move(c));
    self(std::move(a), self);
    self(std::move(b), self);
  };
  for (Cluster& c : todo) settle(std::move(c), settle);
  for (;;) {
    int small = -1;
    for (size_t i = 0; i < out.size(); ++i) {
      if (static_cast<int>(out[i].size()) < min_size) {
        small = static_cast<int>(i);
        break;
      }
    }
    if (small < 0 || out.size() < 2) break;
    const Eigen::Vector3d m = Mean(pts, out[small]);
    int nearest = -1;
    double best = std::numeric_limits<double>::max();
    for (size_t i = 0; i < out.size(); ++i) {
      if (static_cast<int>(i) == small) continue;
      const double d = (Mean(pts, out[i]) - m).squaredNorm();
      if (d < best) {
        best = d;
        nearest = static_cast<int>(i);
      }
    }
    Cluster merged = out[nearest];
    merged.insert(merged.end(), out[small].begin(), out[small].end());
    std::sort(merged.begin(), merged.end());
    out.erase(out.begin() + std::max(small, nearest));
    out.erase(out.begin() + std::min(small, nearest));
    settle(std::move(merged), settle);
  }
  for (Cluster& c : out) std::sort(c.begin(), c.end());
  std::sort(out.begin(), out.end());
  return out;
}

// A cluster that straddles a fold (texlets of two faces pooled through a chain of tilted
// texlets at the edge) lies on no plane: its fit's RMS distance is well above its texlets' depth
// noise (fold_split_sigmas of it, and at least kFoldFloorSpacings grid spacings: on the test
// scenes a planar cluster's RMS is under 0.05 spacings, a straddling one's 0.1-0.45). Such a
// cluster is split in two by 2-means on the texlets' normals (seeded with its two
// most different normals); a part under min_size leaves its texlets in no surfling.
std::vector<Cluster> SplitAtFolds(const std::vector<Texlet>& texlets,
                                  const std::vector<int>& members,
                                  const std::vector<Eigen::Vector3d>& pts,
                                  std::vector<Cluster> clusters, const HexGrid& grid,
                                  const StereoRig& rig, double sigmas, int min_size) {
  std::vector<Cluster> out;
  for (Cluster& c : clusters) {
    std::vector<Eigen::Vector3d> p;
    double depth_var = 0;
    for (int i : c) {
      p.push_back(pts[i]);
      depth_var += std::pow(texlets[members[i]].depth_sigma, 2);
    }
    depth_var /= static_cast<double>(c.size());
    const PlaneFit fit = FitPlane(p);
    const double spacing = GridSpacingAt(grid, rig, fit.centroid.z());
    const double rms = fit.valid ? std::sqrt(std::max(0.0, fit.eigenvalues(0))) : 0;
    const bool straddles =
        fit.valid && rms > sigmas * std::sqrt(depth_var) && rms > kFoldFloorSpacings * spacing;
    if (!straddles) {
      out.push_back(std::move(c));
      continue;
    }
    // Seeds: the two most different normals.
    size_t sa = 0, sb = 0;
    double lowest = 2;
    for (size_t x = 0; x < c.size(); ++x) {
      for (size_t y = x + 1; y < c.size(); ++y) {
        const double d = texlets[members[c[x]]].normal.dot(texlets[members[c[y]]].normal);
        if (d < lowest) {
          lowest = d;
          sa = x;
          sb = y;
        }
      }
    }
    Eigen::Vector3d na = texlets[members[c[sa]]].normal, nb = texlets[members[c[sb]]].normal;
    Cluster a, b;
    for (int it = 0; it < 10; ++it) {
      a.clear();
      b.clear();
      Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
      for (int i : c) {
        const Eigen::Vector3d& n = texlets[members[i]].normal;
        if (n.dot(na) >= n.dot(nb)) {
          a.push_back(i);
          ma += n;
        } else {
          b.push_back(i);
          mb += n;
        }
      }
      if (a.empty() || b.empty()) break;
      na = ma.normalized();
      nb = mb.normalized();
    }
    for (Cluster* part : {&a, &b}) {
      if (static_cast<int>(part->size()) >= min_size) out.push_back(std::move(*part));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Surfling FitSurfling(const std::vector<Texlet>& texlets, const std::vector<int>& members,
                     const HexGrid& grid, const StereoRig& rig) {
  Surfling s;
  std::vector<Eigen::Vector3d> p;
  Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  double confidence = 0;
  for (int i : members) {
    s.texlets.push_back(TexletId(i));
    p.push_back(texlets[i].position);
    mean_normal += texlets[i].normal;
    colour += texlets[i].colour.cast<double>();
    confidence += texlets[i].confidence;
  }
  const double n = static_cast<double>(members.size());
  const PlaneFit fit = FitPlane(p);
  s.centre = Eigen::Vector3d::Zero();
  for (const auto& q : p) s.centre += q;
  s.centre /= n;
  const double spacing = GridSpacingAt(grid, rig, s.centre.z());
  Eigen::Vector3d major = fit.major_axis;
  // The texlet centres pin the plane only when they spread in two directions (more than a
  // quarter grid spacing across); a thin line of texlets keeps their mean normal instead.
  const bool spread = fit.valid && fit.eigenvalues(1) > std::pow(0.25 * spacing, 2);
  Eigen::Vector3d normal = spread ? fit.normal : mean_normal.normalized();
  if (!spread && members.size() >= 2) {
    normal = (normal - normal.dot(major) * major).normalized();
  }
  if (normal.dot(s.centre) > 0) normal = -normal;
  major = (major - major.dot(normal) * normal);
  if (major.norm() < 1e-9) major = normal.unitOrthogonal();
  major.normalize();
  s.normal = normal;
  s.major_axis = major;
  const Eigen::Vector3d minor = s.minor_axis();
  double lo_a = 0, hi_a = 0, lo_b = 0, hi_b = 0;
  for (const auto& q : p) {
    const double a = (q - s.centre).dot(major), b = (q - s.centre).dot(minor);
    lo_a = std::min(lo_a, a);
    hi_a = std::max(hi_a, a);
    lo_b = std::min(lo_b, b);
    hi_b = std::max(hi_b, b);
  }
  s.length = hi_a - lo_a + spacing;
  s.width = hi_b - lo_b + spacing;
  s.colour = (colour / n).cast<float>();
  s.confidence = confidence / n;
  // Uncertainty: the texlets' depth noise (along the line of sight, taken as across the plane),
  // or the fit's residual when that is larger, averaged down over the members; the normal of a
  // spread set from the plane fit's lever arms, else the mean of the texlets' normals.
  double depth_var = 0, normal_var = 0;
  for (int i : members) {
    depth_var += texlets[i].depth_sigma * texlets[i].depth_sigma;
    normal_var += texlets[i].normal_sigma * texlets[i].normal_sigma;
  }
  depth_var /= n;
  normal_var /= n;
  if (fit.valid && n > 3) depth_var = std::max(depth_var, fit.eigenvalues(0) * n / (n - 3));
  s.centre_sigma = std::sqrt(depth_var / n);
  s.normal_sigma =
      spread ? std::sqrt(depth_var / n * (1 / fit.eigenvalues(1) + 1 / fit.eigenvalues(2)))
             : std::sqrt(normal_var / n);
  return s;
}

// Each pool smaller than min_size joins the neighbouring pool it shares the most 3D links with
// (ties: the smallest colour difference across a link, then the smaller root), in rounds until
// no small pool has a link out of it. A printed letter is linked mostly to the face around it; a
// stray texlet at a box's bottom edge mostly to the table. Deterministic: every round decides
// from the pools as they were at its start.
void JoinSmallPools(const std::vector<Texlet>& texlets, const std::vector<Eigen::Vector3f>& lab,
                    int min_size, internal::UnionFind& pools) {
  const int n = static_cast<int>(texlets.size());
  struct Out {
    int links = 0;
    float delta_e = std::numeric_limits<float>::max();
  };
  for (;;) {
    // Per small pool (by root), per neighbouring pool (by root): links and the closest colour.
    std::map<std::pair<int, int>, Out> out;
    for (int i = 0; i < n; ++i) {
      const int r = pools.Find(i);
      if (pools.Size(r) >= min_size) continue;
      for (TexletId j : texlets[i].neighbours) {
        const int q = pools.Find(j.value);
        if (q == r) continue;
        Out& o = out[{r, q}];
        ++o.links;
        o.delta_e = std::min(o.delta_e, (lab[i] - lab[j.value]).norm());
      }
    }
    std::vector<std::pair<int, int>> joins;  // (small root, chosen neighbour root)
    for (auto it = out.begin(); it != out.end();) {
      const int r = it->first.first;
      auto best = it;
      for (; it != out.end() && it->first.first == r; ++it) {
        const Out& o = it->second;
        const Out& b = best->second;
        if (o.links > b.links || (o.links == b.links && o.delta_e < b.delta_e)) best = it;
      }
      joins.push_back(best->first);
    }
    if (joins.empty()) return;
    for (const auto& [a, b] : joins) pools.Union(a, b);
  }
}

}  // namespace

std::vector<Surfling> BuildSurflings(std::vector<Texlet>& texlets, const HexGrid& grid,
                                     const StereoRig& rig, const SurflingOptions& options) {
  options.Check();
  const int n = static_cast<int>(texlets.size());
  std::vector<Eigen::Vector3f> lab(n);
  for (int i = 0; i < n; ++i) lab[i] = LinearRgbToLab(texlets[i].colour);
  internal::UnionFind pools(n);
  for (int i = 0; i < n; ++i) {
    for (TexletId j : texlets[i].neighbours) {
      if (j.value > i && (lab[i] - lab[j.value]).norm() <= options.colour_delta_e) {
        pools.Union(i, j.value);
      }
    }
  }
  if (options.join_small_pools) JoinSmallPools(texlets, lab, options.min_texlets, pools);
  std::mt19937 rng(static_cast<std::mt19937::result_type>(options.seed));
  std::vector<Surfling> surflings;
  for (Texlet& t : texlets) t.surfling = SurflingId();
  const auto groups = pools.Groups();
  for (size_t pool = 0; pool < groups.size(); ++pool) {
    const std::vector<int>& members = groups[pool];
    const int size = static_cast<int>(members.size());
    if (size < options.min_texlets) continue;
    std::vector<Eigen::Vector3d> pts;
    for (int i : members) pts.push_back(texlets[i].position);
    // k-means is O(n k); a pool as large as the table is first cut at position medians into
    // chunks of at most kChunkSurflings surflings, and k-means runs in each chunk.
    std::vector<Cluster> chunks(1, Cluster(size));
    std::iota(chunks[0].begin(), chunks[0].end(), 0);
    const int max_chunk = kChunkSurflings * options.target_texlets;
    for (size_t i = 0; i < chunks.size();) {
      if (static_cast<int>(chunks[i].size()) <= max_chunk) {
        ++i;
        continue;
      }
      auto [a, b] = Bisect(pts, std::move(chunks[i]));
      chunks[i] = std::move(a);
      chunks.push_back(std::move(b));
    }
    std::vector<Cluster> clusters;
    for (const Cluster& chunk : chunks) {
      const int n_chunk = static_cast<int>(chunk.size());
      const int k = (n_chunk + options.target_texlets - 1) / options.target_texlets;
      if (k <= 1) {
        clusters.push_back(chunk);
        continue;
      }
      std::vector<Eigen::Vector3d> chunk_pts;
      for (int i : chunk) chunk_pts.push_back(pts[i]);
      for (const Cluster& c : KMeans(chunk_pts, k, options.kmeans_iterations, rng)) {
        Cluster mapped;
        for (int i : c) mapped.push_back(chunk[i]);
        std::sort(mapped.begin(), mapped.end());
        clusters.push_back(std::move(mapped));
      }
    }
    clusters = EnforceSizes(pts, std::move(clusters), options.min_texlets, options.max_texlets);
    if (options.fold_split_sigmas > 0) {
      clusters = SplitAtFolds(texlets, members, pts, std::move(clusters), grid, rig,
                              options.fold_split_sigmas, options.min_texlets);
    }
    for (const Cluster& c : clusters) {
      std::vector<int> ids;
      for (int i : c) ids.push_back(members[i]);
      Surfling s = FitSurfling(texlets, ids, grid, rig);
      s.id = SurflingId(static_cast<int>(surflings.size()));
      s.pool = static_cast<int>(pool);
      for (int i : ids) texlets[i].surfling = s.id;
      surflings.push_back(std::move(s));
    }
  }
  return surflings;
}

}  // namespace ecvgrasp
