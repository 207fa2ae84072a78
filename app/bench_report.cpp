// SPDX-License-Identifier: MIT
#include "app/bench_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <functional>
#include <map>
#include <vector>

namespace ecvgrasp {

namespace {

std::string Esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                          "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::vector<std::string> CurveTypes(const nlohmann::json& summary) {
  std::vector<std::string> t;
  for (const auto& x : summary.at("options").at("types")) t.push_back(x.get<std::string>());
  for (const auto& x : summary.at("options").at("extra_types")) t.push_back(x.get<std::string>());
  t.push_back("combined");
  return t;
}

double At(const nlohmann::json& j, const std::string& cat, const std::string& type, int n) {
  if (!j.contains(cat) || !j[cat].contains(type)) return 0;
  return j[cat][type].at(n).get<double>();
}

// Success vs N, one line per type, combined thick and black.
std::string CurvePlot(const nlohmann::json& summary, const std::string& cat) {
  const int w = 420, h = 260, l = 40, r = 110, t = 20, b = 30;
  const auto types = CurveTypes(summary);
  const int max_n = summary.at("options").at("max_n").get<int>();
  const auto x = [&](int n) {
    return l + (w - l - r) * (max_n > 1 ? (n - 1.0) / (max_n - 1) : 0.5);
  };
  const auto y = [&](double v) { return t + (h - t - b) * (1 - v); };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" role=\"img\" "
      "aria-label=\"success versus N, {}\">",
      w, h, Esc(cat));
  for (int k = 0; k <= 4; ++k) {
    const double v = k / 4.0;
    s += fmt::format(
        "<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"end\">{:.2f}</text>",
        l, w - r, y(v), y(v), l - 4, y(v) + 3, v);
  }
  for (int n = 1; n <= max_n; ++n)
    s +=
        fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"10\" text-anchor=\"middle\">{}</text>",
                    x(n), h - b + 14, n);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"10\">N</text>", w - r + 4, h - b + 14);
  const auto& curves = summary.at("success_vs_n");
  for (size_t i = 0; i < types.size(); ++i) {
    const bool comb = types[i] == "combined";
    const std::string colour = comb ? "#000" : kColours[i % 10];
    std::string pts;
    for (int n = 1; n <= max_n; ++n)
      pts += fmt::format("{:.1f},{:.1f} ", x(n), y(At(curves, cat, types[i], n - 1)));
    s += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" points=\"{}\"/>",
                     colour, comb ? 3 : 1.5, pts);
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"{}\">{}</text>", w - r + 8,
                     t + 14 * i + 4, colour, Esc(types[i]));
  }
  return s + "</svg>";
}

// Combined success at N = 1 per object, horizontal bars.
std::string ObjectBars(const nlohmann::json& per_object) {
  const int row = 16, l = 170, w = 420;
  const int h = static_cast<int>(per_object.size()) * row + 10;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" role=\"img\" "
      "aria-label=\"combined success per object at N = 1\">",
      w, h);
  int i = 0;
  for (const auto& [obj, per_type] : per_object.items()) {
    const double v = per_type.value("combined", 0.0);
    const int yy = 5 + i * row;
    s += fmt::format(
        "<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"end\">{}</text>"
        "<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{}\" fill=\"#4a78b5\"/>"
        "<text x=\"{:.1f}\" y=\"{}\" font-size=\"10\">{:.2f}</text>",
        l - 4, yy + 11, Esc(obj), l, yy, (w - l - 40) * v, row - 4, l + (w - l - 40) * v + 3,
        yy + 11, v);
    ++i;
  }
  return s + "</svg>";
}

std::string Num(double v) { return fmt::format("{:.2f}", v); }

}  // namespace

std::vector<Finding> CheckFindings(const nlohmann::json& summary) {
  std::vector<Finding> f;
  const auto& c = summary.at("success_vs_n");
  const auto n1 = [&](const std::string& cat, const std::string& type) {
    return At(c, cat, type, 0);
  };
  const std::vector<std::string> edges = {"e2EGA1", "e2EGA2", "e2EGA3"};
  const std::vector<std::string> surfaces = {"s2EGA1", "s3EGA1", "s2EGA3"};
  const std::vector<std::string> six = {"e2EGA1", "e2EGA2", "e2EGA3", "s2EGA1", "s3EGA1", "s2EGA3"};
  const auto mean = [&](const std::vector<std::string>& ts, const std::string& cat) {
    double s = 0;
    for (const auto& t : ts) s += n1(cat, t);
    return s / ts.size();
  };
  const bool have = c.contains("all");
  {
    const double e = mean(edges, "all"), s = mean(surfaces, "all");
    f.push_back({"Surface grasps beat edge grasps overall", have, have && s > e,
                 fmt::format("all scenes, N = 1: surface types {} vs edge types {} (means)", Num(s),
                             Num(e))});
  }
  {
    std::string best;
    double bv = -1;
    for (const auto& t : six)
      if (n1("single/standing", t) > bv) bv = n1("single/standing", t), best = t;
    f.push_back({"s3EGA1 is the best type on standing objects", c.contains("single/standing"),
                 c.contains("single/standing") && best == "s3EGA1",
                 fmt::format("single/standing, N = 1: best {} ({}), s3EGA1 {}", best, Num(bv),
                             Num(n1("single/standing", "s3EGA1")))});
  }
  {
    // Strictly worst: a tie at the bottom (several types at 0 when none of their grasps
    // survives the pre-grasp checks) does not single e2EGA2 out.
    double wv = 2;
    for (const auto& t : six) wv = std::min(wv, n1("all", t));
    std::vector<std::string> worst;
    for (const auto& t : six)
      if (n1("all", t) <= wv + 1e-9) worst.push_back(t);
    f.push_back(
        {"e2EGA2 is the worst type", have, have && worst == std::vector<std::string>{"e2EGA2"},
         fmt::format("all scenes, N = 1: worst {} ({}{}), e2EGA2 {}", fmt::join(worst, ", "),
                     Num(wv), worst.size() > 1 ? ", tied" : "", Num(n1("all", "e2EGA2")))});
  }
  {
    bool ok = have;
    double best = 0;
    for (const auto& t : six) {
      best = std::max(best, n1("all", t));
      for (int n = 0; n < summary.at("options").at("max_n").get<int>(); ++n)
        if (have && At(c, "all", "combined", n) <= At(c, "all", t, n) && At(c, "all", t, n) < 1)
          ok = false;
    }
    f.push_back({"Combining the types beats every single type", have, ok,
                 fmt::format("all scenes, N = 1: combined {} vs best single type {}",
                             Num(n1("all", "combined")), Num(best))});
  }
  {
    const double st = n1("single/standing", "combined"), ly = n1("single/lying", "combined");
    const bool both = c.contains("single/standing") && c.contains("single/lying");
    f.push_back({"Lying objects are harder than standing ones", both, both && ly < st,
                 fmt::format("combined, N = 1: standing {}, lying {}", Num(st), Num(ly))});
  }
  {
    const double ap = n1("double/apart", "combined"), to = n1("double/touching", "combined");
    const bool both = c.contains("double/apart") && c.contains("double/touching");
    f.push_back({"Touching pairs are harder than pairs apart", both, both && to < ap,
                 fmt::format("combined, N = 1: apart {}, touching {}", Num(ap), Num(to))});
  }
  {
    const auto& g = summary.at("generated_per_scene");
    const auto fam = [&](const std::vector<std::string>& ts) {
      double s = 0;
      for (const auto& t : ts)
        if (g.contains("all") && g["all"].contains(t)) s += g["all"][t].at("mean").get<double>();
      return s;
    };
    const double e2 = fam(edges), s2 = fam({"s2EGA1", "s2EGA3"}), s3 = fam({"s3EGA1"});
    const auto in = [](double v) { return v >= 20 && v <= 40; };
    f.push_back({"20-40 grasps per scene per family (e2, s2, s3 EGAs)", have,
                 have && in(e2) && in(s2) && in(s3),
                 fmt::format("generated per scene: e2 {:.1f}, s2 {:.1f}, s3 {:.1f}", e2, s2, s3)});
  }
  {
    // Not the paper's (it had no baselines): the EGA types on average beat each baseline at
    // N = 1 and at N = max_n over all scenes (N grasps of one generator each, not combined).
    std::vector<std::string> baselines;
    for (const auto& x : summary.at("options").at("extra_types"))
      baselines.push_back(x.get<std::string>());
    const int last = summary.at("options").at("max_n").get<int>() - 1;
    const auto ega_mean = [&](int n) {
      double s = 0;
      for (const auto& t : six) s += At(c, "all", t, n);
      return s / six.size();
    };
    const bool testable = have && !baselines.empty();
    bool ok = testable;
    std::string ev = fmt::format("all scenes, N = 1 / {}: EGA types' mean {} / {}", last + 1,
                                 Num(ega_mean(0)), Num(ega_mean(last)));
    for (const auto& b : baselines) {
      const double b1 = At(c, "all", b, 0), bn = At(c, "all", b, last);
      if (!(ega_mean(0) > b1 && ega_mean(last) > bn)) ok = false;
      ev += fmt::format(", {} {} / {}", b, Num(b1), Num(bn));
    }
    f.push_back({"The EGAs beat the baselines (ours, not the paper's)", testable, ok, ev,
                 "the run has no baselines (bench --no-baselines)"});
  }
  return f;
}

std::string BenchReportHtml(const nlohmann::json& summary) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ecvgrasp "
      "benchmark</title><style>body{font-family:sans-serif;margin:1.5em;max-width:1100px}"
      "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;"
      "padding:2px 6px;font-size:13px;text-align:right}th:first-child,td:first-child{text-align:"
      "left}.yes{color:#15803d;font-weight:bold}.no{color:#b91c1c;font-weight:bold}"
      ".plots{display:flex;flex-wrap:wrap;gap:1em}figure{margin:0}</style></head><body>\n"
      "<h1>ecvgrasp benchmark</h1>\n";
  const auto& scenes = summary.at("scenes");
  h += fmt::format(
      "<p>{} scenes; {} random draws per scene; success = no_slip or low_slip; a "
      "type with no attempt in a scene fails there.</p>\n",
      scenes.value("all", 0), summary.at("options").at("draws").get<int>());
  h += "<h2>Findings of the paper</h2>\n<table><tr><th>claim</th><th>reproduced</th><th>our "
       "numbers</th></tr>\n";
  for (const Finding& f : CheckFindings(summary)) {
    const char* verdict = !f.testable ? "not tested" : f.reproduced ? "yes" : "no";
    h += fmt::format("<tr><td>{}</td><td class=\"{}\">{}</td><td>{}</td></tr>\n", Esc(f.claim),
                     !f.testable    ? "na"
                     : f.reproduced ? "yes"
                                    : "no",
                     verdict, f.testable ? Esc(f.evidence) : Esc(f.not_tested));
  }
  h += "</table>\n<h2>Success versus N (Figs. 6, 7)</h2>\n<div class=\"plots\">\n";
  for (const auto& [cat, _] : summary.at("success_vs_n").items())
    h += fmt::format("<figure>{}<figcaption>{} ({} scenes)</figcaption></figure>\n",
                     CurvePlot(summary, cat), Esc(cat), scenes.value(cat, 0));
  h += "</div>\n<h2>Combined success per object at N = 1 (Fig. 8)</h2>\n<div class=\"plots\">\n";
  for (const auto& [cat, objs] : summary.at("per_object_n1").items()) {
    if (cat == "all") continue;
    h +=
        fmt::format("<figure>{}<figcaption>{}</figcaption></figure>\n", ObjectBars(objs), Esc(cat));
  }
  h += "</div>\n";
  const auto types = CurveTypes(summary);
  const auto table =
      [&](const std::string& title,
          const std::function<std::string(const std::string&, const std::string&)>& cell,
          bool with_combined) {
        h += "<h2>" + Esc(title) + "</h2>\n<table><tr><th>category</th>";
        for (const auto& t : types)
          if (with_combined || t != "combined") h += "<th>" + Esc(t) + "</th>";
        h += "</tr>\n";
        for (const auto& [cat, _] : summary.at("scenes").items()) {
          h += "<tr><td>" + Esc(cat) + "</td>";
          for (const auto& t : types)
            if (with_combined || t != "combined") h += "<td>" + cell(cat, t) + "</td>";
          h += "</tr>\n";
        }
        h += "</table>\n";
      };
  table(
      "Success at N = 1: random grasp / top-ranked grasp",
      [&](const std::string& cat, const std::string& t) {
        const auto& r = summary.at("ranked_n1");
        const double rv = r.contains(cat) && r[cat].contains(t) ? r[cat][t].get<double>() : 0;
        return Num(At(summary.at("success_vs_n"), cat, t, 0)) + " / " + Num(rv);
      },
      true);
  const auto count_cell = [&](const char* key) {
    return [&summary, key](const std::string& cat, const std::string& t) -> std::string {
      const auto& g = summary.at(key);
      if (!g.contains(cat) || !g[cat].contains(t)) return "0";
      const auto& c = g[cat][t];
      return fmt::format("{:.1f} ({}-{})", c.at("mean").get<double>(), c.at("min").get<long>(),
                         c.at("max").get<long>());
    };
  };
  table("Grasps generated per scene: mean (min-max)", count_cell("generated_per_scene"), false);
  table("Attempts (simulated, counted) per scene: mean (min-max)", count_cell("attempts_per_scene"),
        false);
  h += "<h2>Exclusions by reason (the EGAs; each baseline on its own)</h2>\n<table><tr>"
       "<th>category</th><th>types</th>";
  const std::vector<std::string> reasons = {"collision_visual", "collision_table", "collision",
                                            "unreachable", "sim_failure"};
  for (const auto& r : reasons) h += "<th>" + r + "</th>";
  h += "</tr>\n";
  std::vector<std::string> rows = {"all"};
  for (const auto& x : summary.at("options").at("extra_types"))
    rows.push_back(x.get<std::string>());
  for (const auto& [cat, per_type] : summary.at("exclusions").items()) {
    for (const auto& t : rows) {
      h += "<tr><td>" + Esc(cat) + "</td><td>" + (t == "all" ? "EGAs" : Esc(t)) + "</td>";
      for (const auto& r : reasons) {
        long n = per_type.contains(t) ? per_type[t].value(r, 0L) : 0L;
        h += fmt::format("<td>{}</td>", n);
      }
      h += "</tr>\n";
    }
  }
  h += "</table>\n<p>Machine-readable: summary.json, success_vs_n.csv, per_object.csv; per scene "
       "scenes/&lt;scene&gt;/result.json and trials.csv.</p>\n</body></html>\n";
  return h;
}

}  // namespace ecvgrasp
