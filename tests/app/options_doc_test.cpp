// SPDX-License-Identifier: MIT
// Every stage option is documented ("unit: meaning; in <range>", core/common/options.h), and
// every documented range is the one the stage's Check() enforces: the bounds themselves (when
// closed) pass, values just outside fail naming the option.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "app/pipeline.h"

namespace ecvgrasp {
namespace {

// Numeric options whose valid values are not one interval; their doc says the rule.
const std::set<std::string> kNoInterval = {"surflings.max_texlets", "surflings.seed", "table.seed"};

struct Bound {
  double value = 0;
  bool open = false;
  std::string other;  // the option it names, if not a number
};

struct Interval {
  Bound lo, hi;
};

std::optional<Interval> ParseInterval(const std::string& range,
                                      const std::map<std::string, double>& stage_values) {
  if (range.size() < 5) return std::nullopt;
  const char open = range.front(), close = range.back();
  const auto comma = range.find(", ");
  if ((open != '[' && open != '(') || (close != ']' && close != ')') || comma == std::string::npos)
    return std::nullopt;
  auto bound = [&](const std::string& text, bool is_open, double inf) -> std::optional<Bound> {
    Bound b;
    b.open = is_open;
    if (text == "inf" || text == "-inf") {
      b.value = inf;
      return b;
    }
    char* end = nullptr;
    b.value = std::strtod(text.c_str(), &end);
    if (end && *end == '\0' && !text.empty()) return b;
    const auto it = stage_values.find(text);
    if (it == stage_values.end()) return std::nullopt;
    b.value = it->second;
    b.other = text;
    return b;
  };
  const auto lo =
      bound(range.substr(1, comma - 1), open == '(', -std::numeric_limits<double>::infinity());
  const auto hi = bound(range.substr(comma + 2, range.size() - comma - 3), close == ')',
                        std::numeric_limits<double>::infinity());
  if (!lo || !hi) return std::nullopt;
  return Interval{*lo, *hi};
}

// The field named by Check() after setting `stage.name=value`, or "" when it passes.
std::string FieldRejected(const std::string& stage, const std::string& name, const std::string& v) {
  try {
    MakePipelineOptions({stage + "." + name + "=" + v});
    return "";
  } catch (const InputError& e) {
    return e.field();
  }
}

TEST(OptionDocs, EveryOptionHasAMeaningAndEveryNumberARange) {
  for (const OptionInfo& o : DescribeOptions(PipelineOptions{})) {
    const std::string q = o.stage + "." + o.name;
    EXPECT_FALSE(o.meaning.empty()) << q;
    if (o.type != "bool" && !kNoInterval.count(q)) {
      EXPECT_FALSE(o.range.empty()) << q;
    }
  }
}

TEST(OptionDocs, DocumentedRangesAreTheCheckedRanges) {
  const std::vector<OptionInfo> all = DescribeOptions(PipelineOptions{});
  std::map<std::string, std::map<std::string, double>> values;
  for (const OptionInfo& o : all) {
    if (o.type != "bool") values[o.stage][o.name] = o.value.get<double>();
  }
  int checked = 0;
  for (const OptionInfo& o : all) {
    if (o.type == "bool" || o.range.empty()) continue;
    const std::string q = o.stage + "." + o.name;
    SCOPED_TRACE(q + " in " + o.range);
    const std::optional<Interval> in = ParseInterval(o.range, values[o.stage]);
    ASSERT_TRUE(in.has_value()) << "unparsable range";
    const bool integer = o.type == "int";
    for (const Bound* b : {&in->lo, &in->hi}) {
      if (!std::isfinite(b->value)) continue;
      const double dir = b == &in->lo ? -1 : 1;  // outwards
      const double step = integer ? 1 : 1e-6 * std::max(1.0, std::abs(b->value));
      const double outside = b->open ? b->value : b->value + dir * step;
      const double inside = b->open ? b->value - dir * step : b->value;
      auto text = [&](double x) {
        return integer ? std::to_string(static_cast<long>(std::lround(x)))
                       : fmt::format("{:.17g}", x);
      };
      const std::string rejected = FieldRejected(o.stage, o.name, text(outside));
      const bool named =
          rejected == q || (!b->other.empty() && rejected == o.stage + "." + b->other);
      EXPECT_TRUE(named) << text(outside) << " outside the range was "
                         << (rejected.empty() ? "accepted" : "rejected naming " + rejected);
      EXPECT_NE(FieldRejected(o.stage, o.name, text(inside)), q)
          << text(inside) << " inside the range was rejected";
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
}

}  // namespace
}  // namespace ecvgrasp
