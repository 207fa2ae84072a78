// SPDX-License-Identifier: MIT
#include "core/sim/trial_io.h"

#include <fmt/format.h>

namespace ecvgrasp {

namespace {

// RFC 4180 quoting when a field needs it.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void TrialSummary::Add(const TrialResult& r) {
  ++outcomes[static_cast<int>(r.outcome)];
  ++trials;
  switch (r.outcome) {
    case TrialOutcome::kNoSlip:
    case TrialOutcome::kLowSlip:
      ++successes;
      ++attempts;
      break;
    case TrialOutcome::kHighSlip:
    case TrialOutcome::kDrop:
    case TrialOutcome::kMiss:
      ++attempts;
      break;
    case TrialOutcome::kCollision:
    case TrialOutcome::kUnreachable:
    case TrialOutcome::kSimFailure:
      break;
  }
}

std::map<std::string, TrialSummary> SummariseByType(const std::vector<TrialResult>& results) {
  std::map<std::string, TrialSummary> out;
  out["all"];
  for (const TrialResult& r : results) {
    out[r.type].Add(r);
    out["all"].Add(r);
  }
  return out;
}

nlohmann::json TrialsToJson(const TrialsFileInfo& info, const std::vector<TrialResult>& results,
                            const std::vector<std::string>& frames) {
  nlohmann::json j;
  j["format"] = kTrialsFileFormat;
  j["scene"] = info.scene;
  j["scene_file"] = info.scene_file;
  j["grasps_file"] = info.grasps_file;
  j["options"] = info.options;
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < results.size(); ++i) {
    const TrialResult& r = results[i];
    nlohmann::json row;
    row["grasp_id"] = r.grasp_id;
    row["type"] = r.type;
    row["fingers"] = r.fingers;
    row["outcome"] = ToString(r.outcome);
    row["visgrab"] = VisGraBName(r.outcome, r.detail);
    row["success"] = r.success();
    row["q_lift"] = r.q_lift;
    row["sim_seconds"] = r.sim_seconds;
    row["object"] = r.object;
    row["fingers_in_contact"] = r.fingers_in_contact;
    row["grip_force_n"] = r.grip_force;
    row["hold_drift_mm"] = r.hold_drift * 1000;
    row["palm_displacement"] = Vec(r.palm_displacement);
    row["object_displacement"] = Vec(r.object_displacement);
    row["frames"] = i < frames.size() ? frames[i] : "";
    row["detail"] = r.detail;
    rows.push_back(std::move(row));
  }
  j["trials"] = std::move(rows);
  nlohmann::json per_type = nlohmann::json::object();
  for (const auto& [type, s] : SummariseByType(results)) {
    nlohmann::json t;
    t["trials"] = s.trials;
    t["attempts"] = s.attempts;
    t["successes"] = s.successes;
    t["success_rate"] = s.success_rate();
    nlohmann::json counts = nlohmann::json::object();
    for (int o = 0; o < kTrialOutcomeCount; ++o) {
      counts[ToString(static_cast<TrialOutcome>(o))] = s.outcomes[o];
    }
    t["outcomes"] = std::move(counts);
    per_type[type] = std::move(t);
  }
  j["per_type"] = std::move(per_type);
  return j;
}

std::string TrialsToCsv(const std::string& scene, const std::vector<TrialResult>& results,
                        const std::vector<std::string>& frames) {
  std::string out =
      "scene,grasp_id,type,fingers,outcome,visgrab,success,q_lift,sim_seconds,object,"
      "fingers_in_contact,grip_force_n,hold_drift_mm,frames,detail\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const TrialResult& r = results[i];
    out +=
        fmt::format("{},{},{},{},{},{},{},{:.6f},{:.3f},{},{},{:.3f},{:.4f},{},{}\n",
                    CsvField(scene), r.grasp_id, CsvField(r.type), r.fingers, ToString(r.outcome),
                    VisGraBName(r.outcome, r.detail), r.success() ? 1 : 0, r.q_lift, r.sim_seconds,
                    r.object, r.fingers_in_contact, r.grip_force, r.hold_drift * 1000,
                    CsvField(i < frames.size() ? frames[i] : ""), CsvField(r.detail));
  }
  return out;
}

}  // namespace ecvgrasp
