// SPDX-License-Identifier: MIT
#include "app/compare.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/common/errors.h"
#include "core/io/image_io.h"
#include "core/io/json_file.h"
#include "core/texture/surface_truth.h"
#include "core/texture/texture_branch.h"
#include "render/overlay/texture_layers.h"

namespace ecvgrasp {
namespace fs = std::filesystem;

namespace {

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool IsRun(const fs::path& dir) {
  return IsFile(dir / "hierarchy.json") && IsFile(dir / "options.json") && IsFile(dir / "left.png");
}

// The texture branch of a hierarchy.json, as far as drawing the surfaces layer and counting
// need (see DrawSurfacesLayer): texlets' grid cells, pixels and surflings, surflings' texlets and
// surfaces, surfaces, seams. Every index is checked, so a damaged file is refused, not read
// out of bounds.
TextureBranchResult TextureFromHierarchy(const nlohmann::json& h, const std::string& where) {
  TextureBranchResult r;
  try {
    for (const char* key : {"texlets", "surflings", "surfaces"}) {
      if (!h.is_object() || !h.contains(key) || !h.at(key).is_array()) {
        throw InputError(where, key, "missing: not a hierarchy with the texture branch");
      }
    }
    const auto& texlets = h.at("texlets");
    const auto& surflings = h.at("surflings");
    const auto& surfaces = h.at("surfaces");
    const int nt = static_cast<int>(texlets.size()), ns = static_cast<int>(surflings.size()),
              nf = static_cast<int>(surfaces.size());
    auto index = [&](const nlohmann::json& v, int n, const std::string& field, bool allow_none) {
      const int i = v.get<int>();
      if (i >= n || i < (allow_none ? -1 : 0)) {
        throw InputError(where, field, fmt::format("index {} out of range [0, {})", i, n));
      }
      return i;
    };
    for (int i = 0; i < nt; ++i) {
      const auto& j = texlets[i];
      Texlet t;
      t.id = TexletId{i};
      t.grid_row = j.at("grid").at(0).get<int>();
      t.grid_col = j.at("grid").at(1).get<int>();
      t.pixel = {j.at("pixel").at(0).get<double>(), j.at("pixel").at(1).get<double>()};
      t.surfling =
          SurflingId{index(j.at("surfling"), ns, fmt::format("texlets/{}/surfling", i), true)};
      r.texlets.push_back(t);
    }
    for (int i = 0; i < ns; ++i) {
      const auto& j = surflings[i];
      Surfling s;
      s.id = SurflingId{i};
      s.surface =
          SurfaceId{index(j.at("surface"), nf, fmt::format("surflings/{}/surface", i), false)};
      for (const auto& t : j.at("texlets")) {
        s.texlets.push_back(TexletId{index(t, nt, fmt::format("surflings/{}/texlets", i), false)});
      }
      r.surflings.push_back(s);
    }
    for (int i = 0; i < nf; ++i) {
      const auto& j = surfaces[i];
      Surface f;
      f.id = SurfaceId{i};
      for (const auto& s : j.at("surflings")) {
        f.surflings.push_back(
            SurflingId{index(s, ns, fmt::format("surfaces/{}/surflings", i), false)});
      }
      f.texlet_count = j.at("texlet_count").get<int>();
      f.is_table = j.at("is_table").get<bool>();
      f.on_table = j.value("on_table", false);
      r.surfaces.push_back(f);
    }
    if (h.contains("seams")) {
      for (const auto& j : h.at("seams")) {
        Seam s;
        s.a = {j.at("a").at(0).get<double>(), j.at("a").at(1).get<double>()};
        s.b = {j.at("b").at(0).get<double>(), j.at("b").at(1).get<double>()};
        r.seams.push_back(s);
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, "",
                     std::string("not a hierarchy with the texture branch: ") + e.what());
  }
  return r;
}

SurfaceCounts Count(const TextureBranchResult& r, const cv::Mat& ids) {
  SurfaceCounts c;
  c.surfaces = static_cast<long>(r.surfaces.size());
  for (const Surface& f : r.surfaces) c.table_surfaces += f.is_table ? 1 : 0;
  c.texlets = static_cast<long>(r.texlets.size());
  for (const Texlet& t : r.texlets) c.texlets_in_surfaces += t.surfling.valid() ? 1 : 0;
  if (!ids.empty() && ids.type() == CV_16UC1) {
    c.has_gt = true;
    c.surfaces_per_object =
        ComputeSurfacesTruth(r.texlets, r.surflings, r.surfaces, ids).surfaces_per_object;
  }
  return c;
}

std::string Text(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return v.dump();
}

}  // namespace

SurfaceCounts CountSurfaces(const nlohmann::json& hierarchy, const cv::Mat& ids,
                            const std::string& where) {
  return Count(TextureFromHierarchy(hierarchy, where), ids);
}

CompareRun LoadCompareRun(const fs::path& dir, const std::string& name, const std::string& slug,
                          int width, int height) {
  const std::string where = "--compare " + dir.string();
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError(where, "", "no such folder");
  if (!fs::is_directory(dir, ec)) throw InputError(where, "", "not a folder");
  CompareRun run;
  if (IsRun(dir)) {
    run.dir = dir;
  } else if (IsRun(dir / "scenes" / slug)) {
    run.dir = dir / "scenes" / slug;  // a report: its page of this scene
  } else if (fs::is_directory(dir / "scenes", ec)) {
    throw InputError(where, "",
                     fmt::format("a report without a page of scene '{}' (no scenes/{}/ with "
                                 "hierarchy.json, options.json and left.png)",
                                 name, slug));
  } else {
    throw InputError(where, "",
                     "not a report or analysis of a scene (no hierarchy.json, options.json and "
                     "left.png, nor scenes/" +
                         slug + "/ holding them)");
  }
  const std::string run_where = "--compare " + run.dir.string();
  // The scene's name: render.json (analyze, report) when there, else the report folder's name.
  if (IsFile(run.dir / "render.json")) {
    const nlohmann::json info = ReadJsonFile(run.dir / "render.json");
    const std::string other = info.is_object() ? info.value("name", "") : "";
    if (other != name) {
      throw InputError(run_where, "render.json",
                       fmt::format("a run of scene '{}', not '{}'", other, name));
    }
  } else if (run.dir != dir / "scenes" / slug && run.dir.filename() != slug) {
    throw InputError(run_where, "",
                     fmt::format("a run of scene '{}' (its folder's name), not '{}'",
                                 run.dir.filename().string(), name));
  }
  run.is_page = IsFile(run.dir / "index.html");
  run.options = ReadJsonFile(run.dir / "options.json");
  if (!run.options.is_object()) throw InputError(run_where, "options.json", "not an object");
  const cv::Mat left = ReadColourImage(run.dir / "left.png", "--compare");
  if (left.cols != width || left.rows != height) {
    throw InputError(run_where, "left.png",
                     fmt::format("image {}x{}, this scene's is {}x{}: a run of another scene",
                                 left.cols, left.rows, width, height));
  }
  cv::Mat ids;
  if (IsFile(run.dir / "gt" / "ids.png")) {
    ids = ReadImageFile(run.dir / "gt" / "ids.png", cv::IMREAD_UNCHANGED, run_where, "gt/ids.png");
    if (ids.size() != left.size() || ids.type() != CV_16UC1) {
      throw InputError(run_where, "gt/ids.png", "not a 16-bit image of the left image's size");
    }
  }
  const std::string h_where = (run.dir / "hierarchy.json").string();
  TextureBranchResult r = TextureFromHierarchy(ReadJsonFile(run.dir / "hierarchy.json"), h_where);
  double cell_radius = 0;
  try {
    cell_radius = run.options.at("texlets").at("cell_radius").get<double>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(run_where, "options.json", "no number texlets.cell_radius");
  }
  TexletOptions texlet_options;
  texlet_options.cell_radius = cell_radius;
  if (!(cell_radius > 0 && cell_radius <= 100)) {
    throw InputError(run_where, "options.json", "texlets.cell_radius out of (0, 100]");
  }
  r.grid = HexGrid::For(width, height, texlet_options);
  for (const Texlet& t : r.texlets) {
    if (!r.grid.Contains(t.grid_row, t.grid_col)) {
      throw InputError(h_where, fmt::format("texlets/{}/grid", t.id.value),
                       "cell outside the grid of texlets.cell_radius");
    }
  }
  run.counts = Count(r, ids);
  StereoFrame frame;
  frame.left = left;
  run.surfaces_image = DrawSurfacesLayer(frame, r).image;
  return run;
}

nlohmann::json DifferingOptions(const nlohmann::json& a, const nlohmann::json& b) {
  nlohmann::json out = nlohmann::json::array();
  auto add = [&](const std::string& stage, const std::string& option, const nlohmann::json& x,
                 const nlohmann::json& y) {
    if (x == y) return;
    out.push_back({{"name", stage + "." + option}, {"this", Text(x)}, {"other", Text(y)}});
  };
  auto member = [](const nlohmann::json& j, const std::string& stage, const std::string& option) {
    if (j.is_object() && j.contains(stage) && j[stage].is_object() && j[stage].contains(option))
      return j[stage][option];
    return nlohmann::json();
  };
  if (a.is_object()) {
    for (auto s = a.begin(); s != a.end(); ++s) {
      if (!s.value().is_object()) continue;
      for (auto o = s.value().begin(); o != s.value().end(); ++o)
        add(s.key(), o.key(), o.value(), member(b, s.key(), o.key()));
    }
  }
  if (b.is_object()) {
    for (auto s = b.begin(); s != b.end(); ++s) {
      if (!s.value().is_object()) continue;
      for (auto o = s.value().begin(); o != s.value().end(); ++o) {
        if (member(a, s.key(), o.key()).is_null()) add(s.key(), o.key(), nullptr, o.value());
      }
    }
  }
  return out;
}

nlohmann::json CompareSection(const CompareRun& other, const nlohmann::json& this_options,
                              const SurfaceCounts& mine, const std::vector<std::string>& names,
                              const std::string& other_link) {
  const SurfaceCounts& theirs = other.counts;
  nlohmann::json counts = nlohmann::json::array();
  auto add = [&](const std::string& key, const std::string& name, long a, long b) {
    counts.push_back({{"key", key}, {"name", name}, {"this", a}, {"other", b}});
  };
  add("surfaces", "surfaces", mine.surfaces, theirs.surfaces);
  add("table_surfaces", "table surfaces", mine.table_surfaces, theirs.table_surfaces);
  add("texlets", "texlets", mine.texlets, theirs.texlets);
  add("texlets_in_surfaces", "texlets in surfaces", mine.texlets_in_surfaces,
      theirs.texlets_in_surfaces);
  if (mine.has_gt && theirs.has_gt) {
    std::set<int> ids;
    for (const auto& [id, n] : mine.surfaces_per_object) ids.insert(id);
    for (const auto& [id, n] : theirs.surfaces_per_object) ids.insert(id);
    for (int id : ids) {
      if (id < 2) continue;  // nothing, the table: not objects
      const size_t i = static_cast<size_t>(id - 2);
      const std::string name = i < names.size() ? names[i] : fmt::format("GT id {}", id);
      auto get = [id](const std::map<int, int>& m) {
        const auto it = m.find(id);
        return it == m.end() ? 0L : static_cast<long>(it->second);
      };
      add(fmt::format("object_{}", id - 2),
          fmt::format("surfaces of object {} ({}), 20+ texlets", id - 2, name),
          get(mine.surfaces_per_object), get(theirs.surfaces_per_object));
    }
  }
  const nlohmann::json differences = DifferingOptions(this_options, other.options);
  return {{"dir", other.dir.string()},
          {"link", other_link},
          {"differences", differences},
          {"has_differences", !differences.empty()},
          {"difference_count", static_cast<long long>(differences.size())},
          {"counts", counts},
          {"image", "compare/texture-surfaces.png"}};
}

}  // namespace ecvgrasp
