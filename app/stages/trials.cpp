// SPDX-License-Identifier: MIT
// The trials: every grasp the grasp stage kept (up to trials.max_per_scene) simulated with the
// SDH-2 in Bullet on the scene's true geometry (core/sim), when the scene is known (`report`;
// a real pair has no ground truth to simulate). trials.json, trials.csv and frames/ go beside
// hierarchy.json; the page lists every grasp's outcome and q_lift and the per-type success.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <map>
#include <memory>

#include "app/stages/stages.h"
#include "core/common/timer.h"
#include "core/grasp/grasp.h"
#include "core/sim/trial_io.h"
#include "render/osmesa/grasp_drawing.h"
#include "render/osmesa/trial_frames.h"
#include "render/overlay/grasp_layers.h"

namespace ecvgrasp {
namespace {

// Outcome colours on the page: greens for success, warm colours for failures, greys for the
// trials excluded from the statistics.
const char* OutcomeColourHex(TrialOutcome o) {
  switch (o) {
    case TrialOutcome::kNoSlip:
      return "#1a9850";
    case TrialOutcome::kLowSlip:
      return "#91cf60";
    case TrialOutcome::kHighSlip:
      return "#fdae61";
    case TrialOutcome::kDrop:
      return "#f46d43";
    case TrialOutcome::kMiss:
      return "#d73027";
    case TrialOutcome::kCollision:
      return "#7b3294";
    case TrialOutcome::kUnreachable:
      return "#999999";
    case TrialOutcome::kSimFailure:
      return "#000000";
  }
  return "";
}

std::string Rate(const TrialSummary& s) {
  return s.attempts ? fmt::format("{:.2f}", s.success_rate()) : "-";
}

ReportTable PerTypeTable(const SceneTrials& t) {
  ReportTable table;
  table.id = "trial-success";
  table.title = "Trial success per type";
  table.caption = fmt::format(
      "Grasp trials in Bullet with the SDH-2 on the scene's true geometry: per EGA type, the "
      "grasps kept, those simulated (at most {} per scene, trials.max_per_scene), each "
      "outcome's count, and successes (no or low slip) of attempts. Collisions at the start "
      "pose, unreachable grasps and simulator failures are counted but are not attempts.",
      t.max_trials);
  table.columns = {"type", "grasps", "simulated"};
  for (int o = 0; o < kTrialOutcomeCount; ++o) {
    table.columns.push_back(ToString(static_cast<TrialOutcome>(o)));
  }
  for (const char* c : {"successes / attempts", "success rate"}) table.columns.push_back(c);
  table.numeric.assign(table.columns.size(), true);
  table.numeric[0] = false;
  const std::map<std::string, TrialSummary> by_type = SummariseByType(t.results);
  auto row = [&](const std::string& type, int grasps, const std::string& swatch) {
    const auto it = by_type.find(type);
    const TrialSummary s = it == by_type.end() ? TrialSummary{} : it->second;
    std::vector<std::string> cells = {type, std::to_string(grasps), std::to_string(s.trials)};
    for (int n : s.outcomes) cells.push_back(std::to_string(n));
    cells.push_back(fmt::format("{} / {}", s.successes, s.attempts));
    cells.push_back(Rate(s));
    table.rows.push_back(std::move(cells));
    table.row_swatches.push_back(swatch);
  };
  for (EgaType type : kAllEgaTypes) {
    int grasps = 0;
    for (const TrialGrasp& g : t.grasps) grasps += g.type == ToString(type);
    row(ToString(type), grasps, EgaColourHex(type));
  }
  row("all", static_cast<int>(t.grasps.size()), "");
  return table;
}

ReportTable TrialTable(const SceneTrials& t) {
  ReportTable table;
  table.id = "trial-list";
  table.title = "Trials";
  table.caption =
      "Every grasp's trial: outcome (VisGraB's name beside it), q_lift = 1 - |h - o| / |h| "
      "over the lift (h, o: palm and object displacements), the object grasped, fingers "
      "touching it and their normal force when closing ended, the object's drift in the palm "
      "over the hold, and simulated time. trials.csv and trials.json hold the same rows; "
      "frames/<grasp id>.frames the recorded body poses.";
  table.columns = {"grasp",           "type",          "outcome", "VisGraB",
                   "q_lift",          "object",        "fingers", "grip force (N)",
                   "hold drift (mm)", "simulated (s)", "detail"};
  table.numeric = {true, false, false, false, true, true, true, true, true, true, false};
  table.filter_columns = {1, 2};  // type, outcome
  for (size_t g = 0; g < t.grasps.size(); ++g) {
    const int k = t.ResultIndexOf(static_cast<int>(g));
    // Selecting the row shows the grasp's pictures (its side view, its trial).
    table.row_keys.push_back(fmt::format("grasp-{}", t.grasps[g].id));
    if (k < 0) {
      table.rows.push_back({std::to_string(t.grasps[g].id), t.grasps[g].type,
                            "not simulated (trials.max_per_scene)", "", "", "", "", "", "", "",
                            ""});
      table.row_swatches.push_back("");
      continue;
    }
    const TrialResult& r = t.results[k];
    const bool lifted = r.outcome == TrialOutcome::kNoSlip || r.outcome == TrialOutcome::kLowSlip ||
                        r.outcome == TrialOutcome::kHighSlip || r.outcome == TrialOutcome::kDrop;
    table.rows.push_back({std::to_string(r.grasp_id), r.type, ToString(r.outcome),
                          VisGraBName(r.outcome, r.detail), fmt::format("{:.3f}", r.q_lift),
                          r.object >= 0 ? std::to_string(r.object) : "-",
                          std::to_string(r.fingers_in_contact), fmt::format("{:.1f}", r.grip_force),
                          lifted ? fmt::format("{:.1f}", r.hold_drift * 1000) : "-",
                          fmt::format("{:.2f}", r.sim_seconds), r.detail});
    table.row_swatches.push_back(OutcomeColourHex(r.outcome));
  }
  return table;
}

// Every simulated grasp's trial as an animation of its recorded frames (at most
// views.animation_frames of them, views.picture_width px wide, 4:3) from a 3/4 view on the side
// of the grasp's side view, so the two pictures of a selected grasp are seen from one side.
std::vector<RowPictures3D> TrialAnimations(const PipelineOptions& options,
                                           const PipelineState& state) {
  static const HandModel hand = MakeSdh2();
  const SceneTrials& t = *state.trials;
  auto scene = std::make_shared<AnimationScene>(*state.scene, hand);
  std::map<int, const Grasp*> grasp_of;
  for (const Grasp& g : state.grasps->grasps) grasp_of[g.id] = &g;
  const StereoRig& rig = state.frame.rig;
  const Eigen::Vector3d up = ViewUp(rig);
  const Eigen::Vector3d eye_hint = ViewWorldFromCam(rig).translation();
  const int width = options.views.picture_width;
  const int height = std::max(16, width * 3 / 4);
  std::vector<RowPictures3D> out;
  for (size_t k = 0; k < t.results.size() && k < t.frames.size(); ++k) {
    const TrialResult& r = t.results[k];
    const TrialFrames& recorded = t.frames[k];
    if (recorded.frames.empty()) continue;
    // Seen from the grasp's side view's side (across its contacts), else the camera's.
    Eigen::Vector3d toward_eye =
        eye_hint - recorded.frames.front().poses.front().position.cast<double>();
    const auto g = grasp_of.find(r.grasp_id);
    if (g != grasp_of.end()) {
      toward_eye =
          -GraspView(*g->second, up, eye_hint, width, height).world_from_cam.linear().col(2);
    }
    auto animation = std::make_shared<TrialAnimation>(MakeTrialAnimation(
        recorded, hand, state.scene->objects.size(), options.views.animation_frames));
    RowPictures3D p;
    p.key = fmt::format("grasp-{}", r.grasp_id);
    p.id = fmt::format("grasp-{}-trial", r.grasp_id);
    p.title = fmt::format("Trial of grasp {} ({}): {}, q_lift {:.3f}", r.grasp_id, r.type,
                          ToString(r.outcome), r.q_lift);
    p.caption = fmt::format(
        "Outcome {} (VisGraB: {}), q_lift {:.3f}{}. {} of the {} recorded frames ({:.0f} Hz, "
        "{:.2f} s simulated) in Bullet on the scene's true geometry; the table, the objects in "
        "their mean colours, the SDH-2 in grey.",
        ToString(r.outcome), VisGraBName(r.outcome, r.detail), r.q_lift,
        r.detail.empty() ? "" : fmt::format(" ({})", r.detail), animation->poses.size(),
        recorded.frames.size(), recorded.frame_rate, r.sim_seconds);
    p.view = TrialView(*scene, animation->poses, up, toward_eye, width, height);
    p.frame_count = static_cast<int>(animation->poses.size());
    p.frame_labels = animation->labels;
    if (animation->poses.size() > 1) {
      p.frame_seconds = (animation->poses.back().time - animation->poses.front().time) /
                        static_cast<double>(animation->poses.size() - 1);
    }
    p.frame = [scene, animation](int f) { return scene->Frame(animation->poses[f]); };
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

std::function<void(const TrialProgress&)> TrialProgressLog(const std::string& what) {
  // "trials 12/40, 3.1/s, ETA 9 s" at most every two seconds, and at the end.
  auto last = std::make_shared<double>(-1e9);
  return [what, last](const TrialProgress& p) {
    if (p.done < p.total && p.elapsed_seconds < *last + 2.0) return;
    *last = p.elapsed_seconds;
    const double rate = p.elapsed_seconds > 0 ? p.done / p.elapsed_seconds : 0.0;
    const double eta = rate > 0 ? (p.total - p.done) / rate : 0.0;
    spdlog::info("{}: trials {}/{}, {:.1f}/s, ETA {:.0f} s", what, p.done, p.total, rate, eta);
  };
}

PipelineStage TrialStage() {
  PipelineStage s;
  s.name = "trials";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    if (!state.scene || !state.grasps) return;
    StageTimer timer(timings_ms);
    TrialRunnerOptions runner;  // every core
    runner.on_progress = TrialProgressLog(state.scene->name);
    // The grasps as grasps.json holds them (poses as quaternions), so that `trial --grasps
    // grasps.json` repeats these trials bit for bit: the physics is chaotic enough that a
    // rotation matrix 1e-16 away changes a grip force in the third digit.
    const GraspFile file =
        ParseGraspFile(GraspFileToJson(ToGraspFile(*state.grasps)), "grasps.json");
    state.trials = RunSceneTrials(*state.scene, file, "grasps.json", options.sim,
                                  options.trials.max_per_scene, runner);
    timer.Done("simulation");
  };
  s.files = [](const PipelineState& state) {
    std::vector<std::pair<std::string, nlohmann::json>> files;
    if (state.trials) {
      files.push_back({"trials.json", SceneTrialsToJson(*state.trials, state.scene->file.string(),
                                                        "grasps.json")});
    }
    return files;
  };
  s.raw_files = [](const PipelineState& state) {
    return state.trials ? SceneTrialFiles(*state.trials)
                        : std::vector<std::pair<std::string, std::string>>{};
  };
  s.tables = [](const PipelineState& state) {
    if (!state.trials) return std::vector<ReportTable>{};
    return std::vector<ReportTable>{PerTypeTable(*state.trials), TrialTable(*state.trials)};
  };
  s.pictures_3d = [](const PipelineOptions& options, const PipelineState& state) {
    if (!state.trials || !state.scene || !state.grasps) return std::vector<RowPictures3D>{};
    return TrialAnimations(options, state);
  };
  s.counts = [](const PipelineState& state) {
    // The same rows with or without trials, so the index's columns line up.
    TrialSummary all;
    if (state.trials) all = SummariseByType(state.trials->results).at("all");
    std::vector<StageCount> counts = {
        {"trials simulated", all.trials, "trials"},
        {"trial attempts (no collision, reachable, no simulator failure)", all.attempts},
        {"trial successes (no or low slip) / attempts", all.successes, "successes", all.attempts},
        {"trials: collision at the start pose", all.outcomes[int(TrialOutcome::kCollision)]},
        {"trials: unreachable", all.outcomes[int(TrialOutcome::kUnreachable)]},
        {"trials: simulator failure", all.outcomes[int(TrialOutcome::kSimFailure)]},
    };
    // Per type, successes of attempts: the index's per-type columns.
    const std::map<std::string, TrialSummary> by_type = state.trials
                                                            ? SummariseByType(state.trials->results)
                                                            : std::map<std::string, TrialSummary>{};
    for (EgaType type : kAllEgaTypes) {
      const auto it = by_type.find(ToString(type));
      const TrialSummary s = it == by_type.end() ? TrialSummary{} : it->second;
      counts.push_back({fmt::format("{} trial successes / attempts", ToString(type)), s.successes,
                        ToString(type), s.attempts});
    }
    return counts;
  };
  return s;
}

}  // namespace ecvgrasp
