// SPDX-License-Identifier: MIT
// Static HTML pages from report_templates/ (kainjow mustache; every value is HTML-escaped by
// the template engine, so strings from scene files can never inject markup).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/report_table.h"
#include "core/io/json_file.h"
#include "core/io/stereo_frame.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

// How the scene page's pictures are written (`--set page.<name>=...`).
struct PageOptions {
  // JPEG quality of the 2D layers drawn over the image, every 3D view and the stereo pair's
  // page copies (left.jpg, right.jpg). 90 was chosen by looking at 3x crops: thin coloured lines
  // and texlet outlines show no ringing; at 80 chroma smears on red lines.
  int jpeg_quality = 90;
  // Every layer, 3D view and the stereo pair shown from PNG (lossless; the page is ~2x heavier
  // and slower to write).
  bool lossless = false;

  template <class V>
  void Visit(V&& v) {
    v("jpeg_quality", jpeg_quality,
      "quality: JPEG quality of the page's 2D layers, 3D views and stereo pair; in [50, 100]");
    v("lossless", lossless,
      "show every layer, 3D view and the stereo pair from PNG instead of JPEG (heavier page)");
  }
  void Check() const;  // throws InputError("--set", "page.<field>", ...)
};

struct ReportObjectRow {
  std::string name;
  std::string model;  // model file as named in the scene
};

// Everything one scene page shows.
struct ScenePageInput {
  std::string name;
  std::string category;
  std::string file;  // scene file (or the pair's left image)
  int seed = 0;
  std::vector<ReportObjectRow> objects;
  std::vector<std::string> warnings;   // the scene's warnings (core/scene/scene_warnings.h)
  const StereoFrame* frame = nullptr;  // left/right/calib/gt are written beside the page
  std::vector<ReportLayer> layers;     // in display order; grouped by branch
  std::vector<std::pair<std::string, std::string>> summary;  // counts and timings
  nlohmann::json hierarchy;                                  // written as hierarchy.json
  nlohmann::json options;                                    // written as options.json
  nlohmann::json option_catalogue;  // OptionCatalogue(): shown on the page with units
  std::vector<std::pair<std::string, nlohmann::json>> files;   // more JSON files beside it
  std::vector<std::pair<std::string, std::string>> raw_files;  // (path, bytes), e.g. trials.csv
  std::vector<ReportTable> tables;                             // the stages' tables
  // Written as <name>.js (window.ECVGRASP_DATA[name] = JSON) and loaded by the page.
  std::vector<std::pair<std::string, nlohmann::json>> page_data;
  std::vector<ReportPictures> pictures;  // of the tables' rows, written as pictures/<id>.jpg
  std::string gltf_file;                 // the scene's glTF export beside the page, empty when none
  std::string gl_renderer;  // the OpenGL implementation of the 3D views (shown on the page)
  // report --compare (app/compare.h): the compare section's data (CompareSection) and the other
  // run's surfaces layer, written as compare/texture-surfaces.png; null/empty when none.
  nlohmann::json compare;
  cv::Mat compare_image;
  PageOptions page_options;
};

// Writes <dir>/index.html with left.png, right.png, calib.yml, gt/, the page's copies of the
// pair (left.jpg, right.jpg), layers/<layer>.jpg or .png (a 3D layer's views as
// layers/<layer>/<view>.jpg), hierarchy.json, options.json and the stages' files (grasps.json,
// trials.json, trials.csv, frames/). The files are encoded and written in parallel; each is the
// same bytes whatever the thread count. `dir` must exist.
void WriteScenePage(const std::filesystem::path& dir, const ScenePageInput& in);
// Writes each (relative path, bytes) under `dir`, creating sub-folders.
// How analyze, report and bench write a pipeline output file: hierarchy.json, links.json and
// edge_links.json (megabytes of records) compact, the others indented.
JsonLayout OutputJsonLayout(const std::string& file_name);

void WriteRawFiles(const std::filesystem::path& dir,
                   const std::vector<std::pair<std::string, std::string>>& files);

struct IndexRow {
  std::string name, category, file, page, thumb;
  int thumb_width = 0, thumb_height = 0;  // px, so the page lays out before thumbnails load
  int objects = 0;
  std::vector<long> counts;    // one per IndexInput::count_columns
  std::vector<long> count_of;  // per column: the whole a count is part of (shown "3 / 5"), or -1
  double seconds = 0;
  std::uintmax_t bytes = 0;  // the scene folder: page, images, animations, data files
};

struct IndexInput {
  std::string title;
  std::string command;  // the command line that produced the report
  std::string overrides;
  std::string seed;  // the --seed given, or a note that each scene uses its own
  std::vector<std::string> count_columns;
  std::vector<IndexRow> rows;
};

// Writes <out>/index.html (a sortable, filterable scene table with totals; thumbnails load
// lazily) and <out>/assets/ (CSS, JS), the assets every page of the report shares.
void WriteIndexPage(const std::filesystem::path& out, const IndexInput& in);

// Renders an embedded template with `data`; throws WorkError on template errors.
std::string RenderTemplate(const std::string& name, const nlohmann::json& data);

}  // namespace ecvgrasp
