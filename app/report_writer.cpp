// SPDX-License-Identifier: MIT
#include "app/report_writer.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <mustache.hpp>
#include <set>

#include "app/embedded_files.h"
#include "app/version.h"
#include "core/common/errors.h"
#include "core/io/image_io.h"
#include "core/io/json_file.h"
#include "core/io/output_dir.h"

namespace ecvgrasp {
namespace fs = std::filesystem;
namespace mstch = kainjow::mustache;

namespace {

// nlohmann JSON -> mustache data. Numbers are formatted here so pages never show
// "0.30000000000000004".
mstch::data ToMustache(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      mstch::data d{mstch::data::type::object};
      for (auto it = j.begin(); it != j.end(); ++it) d.set(it.key(), ToMustache(it.value()));
      return d;
    }
    case nlohmann::json::value_t::array: {
      mstch::data d{mstch::data::type::list};
      for (const auto& v : j) d.push_back(ToMustache(v));
      return d;
    }
    case nlohmann::json::value_t::string:
      return mstch::data{j.get<std::string>()};
    case nlohmann::json::value_t::boolean:
      return mstch::data{j.get<bool>()};
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return mstch::data{std::to_string(j.get<long long>())};
    case nlohmann::json::value_t::number_float:
      return mstch::data{fmt::format("{:.4g}", j.get<double>())};
    default:
      return mstch::data{mstch::data::type::bool_false};
  }
}

const std::string& Embedded(const std::string& name) {
  const auto& files = EmbeddedFiles();
  const auto it = files.find(name);
  if (it == files.end()) throw WorkError(fmt::format("report template '{}' is not embedded", name));
  return it->second;
}

}  // namespace

std::string RenderTemplate(const std::string& name, const nlohmann::json& data) {
  mstch::mustache tmpl{Embedded(name)};
  if (!tmpl.is_valid()) {
    throw WorkError(fmt::format("report template '{}': {}", name, tmpl.error_message()));
  }
  return tmpl.render(ToMustache(data));
}

void PageOptions::Check() const {
  if (jpeg_quality < 50 || jpeg_quality > 100) {
    throw InputError("--set", "page.jpeg_quality",
                     fmt::format("must be in [50, 100], got {}", jpeg_quality));
  }
}

void WriteScenePage(const fs::path& dir, const ScenePageInput& in) {
  const PageOptions& po = in.page_options;
  po.Check();
  // Every file is a task: distinct paths, read-only inputs, so they run on every core once the
  // page's data is assembled (encoding dominates, PNG above all), each giving the same bytes.
  std::vector<std::function<void()>> writes;
  // Queues `image` as <stem>.png or .jpg and returns the file name.
  auto picture = [&](const std::string& stem, const cv::Mat& image, bool lossless) {
    const bool png = lossless || po.lossless || image.channels() == 4;  // JPEG has no alpha
    const std::string file = stem + (png ? ".png" : ".jpg");
    writes.push_back([&dir, file, &image, png, quality = po.jpeg_quality] {
      if (png) {
        WritePng(dir / file, image);
      } else {
        WriteJpeg(dir / file, image, quality);
      }
    });
    return file;
  };
  writes.push_back([&] { WriteStereoFrame(dir, *in.frame); });
  // The page shows the pair from its own copies (JPEG unless page.lossless); left.png and
  // right.png stay the lossless originals that `analyze`, `report` and --compare read back.
  const std::string left_file = po.lossless ? "left.png" : picture("left", in.frame->left, false);
  const std::string right_file =
      po.lossless ? "right.png" : picture("right", in.frame->right, false);
  fs::create_directories(dir / "layers");

  // Group layers by branch, keeping first-seen branch order.
  nlohmann::json branches = nlohmann::json::array();
  for (const ReportLayer& layer : in.layers) {
    std::string file = layer.existing_file == "left.png"    ? left_file
                       : layer.existing_file == "right.png" ? right_file
                                                            : layer.existing_file;
    nlohmann::json views = nlohmann::json::array();
    if (!layer.views.empty()) {
      fs::create_directories(dir / "layers" / layer.id);
      for (size_t i = 0; i < layer.views.size(); ++i) {
        const ReportView& v = layer.views[i];
        const std::string view_file = picture("layers/" + layer.id + "/" + v.id, v.image, false);
        views.push_back({{"file", view_file},
                         {"title", v.title},
                         {"index", static_cast<long long>(i)},
                         {"first", i == 0}});
      }
      file = views[0]["file"];
    } else if (file.empty()) {
      file = picture("layers/" + layer.id, layer.image, layer.lossless);
    }
    nlohmann::json counts = nlohmann::json::array();
    for (size_t i = 0; i < layer.counts.size(); ++i) {
      counts.push_back({{"name", layer.counts[i].first},
                        {"value", layer.counts[i].second},
                        {"last", i + 1 == layer.counts.size()}});
    }
    nlohmann::json l = {{"id", layer.id},
                        {"title", layer.title},
                        {"caption", layer.caption},
                        {"file", file},
                        {"counts", counts},
                        {"has_counts", !counts.empty()},
                        {"is_3d", !views.empty()},
                        {"views", views},
                        {"view_count", static_cast<long long>(views.size())}};
    if (!layer.counts.empty()) l["main_count"] = layer.counts.front().second;
    auto it = std::find_if(branches.begin(), branches.end(),
                           [&](const nlohmann::json& b) { return b["name"] == layer.branch; });
    if (it == branches.end()) {
      branches.push_back({{"name", layer.branch}, {"layers", nlohmann::json::array()}});
      it = branches.end() - 1;
    }
    (*it)["layers"].push_back(l);
  }
  nlohmann::json objects = nlohmann::json::array();
  for (size_t i = 0; i < in.objects.size(); ++i) {
    objects.push_back({{"index", static_cast<long long>(i)},
                       {"gt_id", static_cast<long long>(i + 2)},
                       {"name", in.objects[i].name},
                       {"model", in.objects[i].model}});
  }
  nlohmann::json tables = nlohmann::json::array();
  for (const ReportTable& t : in.tables) {
    nlohmann::json columns = nlohmann::json::array();
    for (size_t c = 0; c < t.columns.size(); ++c) {
      columns.push_back({{"name", t.columns[c]}, {"num", c < t.numeric.size() && t.numeric[c]}});
    }
    nlohmann::json rows = nlohmann::json::array();
    for (size_t r = 0; r < t.rows.size(); ++r) {
      nlohmann::json cells = nlohmann::json::array();
      for (size_t c = 0; c < t.rows[r].size(); ++c) {
        nlohmann::json cell = {{"text", t.rows[r][c]},
                               {"num", c < t.numeric.size() && t.numeric[c]}};
        if (c == 0 && r < t.row_swatches.size() && !t.row_swatches[r].empty()) {
          cell["swatch"] = t.row_swatches[r];
        }
        cells.push_back(cell);
      }
      nlohmann::json row = {{"cells", cells}};
      if (r < t.row_keys.size() && !t.row_keys[r].empty()) row["key"] = t.row_keys[r];
      rows.push_back(row);
    }
    // Filter menus: each filtered column's distinct values, sorted.
    nlohmann::json filters = nlohmann::json::array();
    for (int c : t.filter_columns) {
      std::set<std::string> values;
      for (const auto& row : t.rows) {
        if (c >= 0 && static_cast<size_t>(c) < row.size()) values.insert(row[c]);
      }
      if (c < 0 || static_cast<size_t>(c) >= t.columns.size()) continue;
      filters.push_back({{"column", c}, {"name", t.columns[c]}, {"values", values}});
    }
    tables.push_back({{"id", t.id},
                      {"title", t.title},
                      {"caption", t.caption},
                      {"columns", columns},
                      {"rows", rows},
                      {"filters", filters},
                      {"has_filters", !filters.empty()},
                      {"row_count", static_cast<long long>(t.rows.size())},
                      {"empty", t.rows.empty()}});
  }
  // Row pictures, grouped by key in first-seen order (a grasp's side view, then its trial).
  nlohmann::json selections = nlohmann::json::array();
  if (!in.pictures.empty()) fs::create_directories(dir / "pictures");
  for (const ReportPictures& p : in.pictures) {
    const std::string file = "pictures/" + p.id + ".jpg";
    writes.push_back([&dir, file, &p] { WriteJpeg(dir / file, p.strip, 80); });
    std::string labels;
    for (size_t i = 0; i < p.frame_labels.size(); ++i) labels += (i ? "|" : "") + p.frame_labels[i];
    const nlohmann::json picture = {{"id", p.id},
                                    {"title", p.title},
                                    {"caption", p.caption},
                                    {"file", file},
                                    {"animated", p.frame_count > 1},
                                    {"frame_count", p.frame_count},
                                    {"last_frame", p.frame_count - 1},
                                    {"frame_width", p.frame_width},
                                    {"frame_height", p.frame_height},
                                    {"strip_width", p.frame_width * p.frame_count},
                                    {"frame_ms", static_cast<long long>(p.frame_seconds * 1000)},
                                    {"labels", labels}};
    auto it = std::find_if(selections.begin(), selections.end(),
                           [&](const nlohmann::json& s) { return s["key"] == p.key; });
    if (it == selections.end()) {
      selections.push_back({{"key", p.key}, {"pictures", nlohmann::json::array()}});
      it = selections.end() - 1;
    }
    (*it)["pictures"].push_back(picture);
  }
  nlohmann::json files = nlohmann::json::array();
  for (const auto& file : in.files) {
    writes.push_back([&dir, &file] {
      WriteJsonFile(dir / file.first, file.second, OutputJsonLayout(file.first));
    });
    files.push_back(file.first);
  }
  for (const auto& file : in.raw_files) {
    writes.push_back([&dir, &file] { WriteRawFiles(dir, {file}); });
    if (file.first.find('/') == std::string::npos) files.push_back(file.first);
  }
  nlohmann::json scripts = nlohmann::json::array();
  for (const auto& data : in.page_data) {
    // JSON is a JavaScript expression; the name is a stage's constant ([a-z0-9_]).
    writes.push_back([&dir, &data] {
      WriteTextFile(dir / (data.first + ".js"),
                    "window.ECVGRASP_DATA = window.ECVGRASP_DATA || {};\nwindow.ECVGRASP_DATA[\"" +
                        data.first + "\"] = " + data.second.dump() + ";\n");
    });
    scripts.push_back(data.first + ".js");
  }
  const StereoRig& rig = in.frame->rig;
  if (!in.compare.is_null()) {
    fs::create_directories(dir / "compare");
    writes.push_back([&] { WritePng(dir / "compare" / "texture-surfaces.png", in.compare_image); });
  }
  writes.push_back([&] {
    WriteJsonFile(dir / "hierarchy.json", in.hierarchy, OutputJsonLayout("hierarchy.json"));
  });
  writes.push_back([&] { WriteJsonFile(dir / "options.json", in.options); });
  const auto t_write = std::chrono::steady_clock::now();
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, writes.size(), 1),
      [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) writes[i]();
      },
      tbb::simple_partitioner());
  const double write_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_write).count();
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& [name, value] : in.summary)
    summary.push_back({{"name", name}, {"value", value}});
  summary.push_back({{"name", fmt::format("report: writing {} files (ms)", writes.size())},
                     {"value", fmt::format("{:.0f}", write_ms)}});
  nlohmann::json data = {
      {"name", in.name},
      {"category", in.category.empty() ? "uncategorised" : in.category},
      {"file", in.file},
      {"seed", in.seed},
      {"objects", static_cast<long long>(in.objects.size())},
      {"object_rows", objects},
      {"width", rig.camera.width},
      {"height", rig.camera.height},
      {"baseline_mm", fmt::format("{:.1f}", rig.baseline * 1000)},
      {"branches", branches},
      {"summary", summary},
      {"tables", tables},
      {"selections", selections},
      {"has_selections", !selections.empty()},
      {"files", files},
      {"option_stages", in.option_catalogue},
      {"warnings", in.warnings},
      {"has_warnings", !in.warnings.empty()},
      {"scripts", scripts},
      {"version", kVersion},
      {"left_file", left_file},
      {"right_file", right_file},
      {"gltf", in.gltf_file},
      {"gl_renderer", in.gl_renderer},
  };
  if (!in.compare.is_null()) data["compare"] = in.compare;
  WriteTextFile(dir / "index.html", RenderTemplate("scene.mustache", data));
}

JsonLayout OutputJsonLayout(const std::string& file_name) {
  const bool bulk =
      file_name == "hierarchy.json" || file_name == "links.json" || file_name == "edge_links.json";
  return bulk ? JsonLayout::kCompact : JsonLayout::kIndented;
}

void WriteRawFiles(const fs::path& dir,
                   const std::vector<std::pair<std::string, std::string>>& files) {
  for (const auto& [name, bytes] : files) {
    const fs::path file = dir / name;
    fs::create_directories(file.parent_path());
    WriteTextFile(file, bytes);
  }
}

void WriteIndexPage(const fs::path& out, const IndexInput& in) {
  // Shared by every page of the report, written once.
  fs::create_directories(out / "assets");
  for (const char* asset : {"style.css", "report.js", "table.js", "inspector.js"}) {
    WriteTextFile(out / "assets" / asset, Embedded(asset));
  }
  nlohmann::json rows = nlohmann::json::array();
  std::set<std::string> categories;
  long total_objects = 0;
  double total_seconds = 0;
  std::uintmax_t total_bytes = 0;
  std::vector<long> total_counts(in.count_columns.size(), 0);
  std::vector<long> total_of(in.count_columns.size(), -1);
  // A count cell: its text and sort key ("3/5" sorts by 0.6; no attempts sorts first).
  auto cell = [](long value, long of) -> nlohmann::json {
    if (of < 0) return {{"text", std::to_string(value)}, {"key", std::to_string(value)}};
    return {{"text", fmt::format("{}/{}", value, of)},
            {"key", of > 0 ? fmt::format("{:.4f}", double(value) / of) : "-1"}};
  };
  for (const IndexRow& r : in.rows) {
    const std::string category = r.category.empty() ? "uncategorised" : r.category;
    categories.insert(category);
    total_objects += r.objects;
    total_seconds += r.seconds;
    total_bytes += r.bytes;
    nlohmann::json counts = nlohmann::json::array();
    for (size_t i = 0; i < r.counts.size() && i < total_counts.size(); ++i) {
      const long of = i < r.count_of.size() ? r.count_of[i] : -1;
      total_counts[i] += r.counts[i];
      if (of >= 0) total_of[i] = std::max(total_of[i], 0L) + of;
      counts.push_back(cell(r.counts[i], of));
    }
    rows.push_back({{"name", r.name},
                    {"category", category},
                    {"file", r.file},
                    {"file_name", fs::path(r.file).filename().string()},
                    {"page", r.page},
                    {"thumb", r.thumb},
                    {"thumb_width", r.thumb_width},
                    {"thumb_height", r.thumb_height},
                    {"objects", r.objects},
                    {"counts", counts},
                    {"seconds", fmt::format("{:.1f}", r.seconds)},
                    {"megabytes", fmt::format("{:.2f}", r.bytes / 1e6)}});
  }
  nlohmann::json totals = nlohmann::json::array();
  nlohmann::json columns = nlohmann::json::array();
  for (size_t i = 0; i < total_counts.size(); ++i) {
    totals.push_back(cell(total_counts[i], total_of[i]));
    columns.push_back({{"name", in.count_columns[i]}, {"fraction", total_of[i] >= 0}});
  }
  const nlohmann::json data = {
      {"title", in.title},
      {"version", kVersion},
      {"scene_count", static_cast<long long>(in.rows.size())},
      {"seed", in.seed},
      {"command", in.command},
      {"overrides", in.overrides.empty() ? "none" : in.overrides},
      {"count_columns", columns},
      {"categories", categories},
      {"total_objects", total_objects},
      {"total_counts", totals},
      {"total_seconds", fmt::format("{:.1f}", total_seconds)},
      {"total_megabytes", fmt::format("{:.2f}", total_bytes / 1e6)},
      {"assets_kilobytes", fmt::format("{:.0f}", FolderBytes(out / "assets") / 1e3)},
      {"scenes", rows}};
  WriteTextFile(out / "index.html", RenderTemplate("index.mustache", data));
}

}  // namespace ecvgrasp
