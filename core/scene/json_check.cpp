// SPDX-License-Identifier: MIT
#include "core/scene/json_check.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/io/json_file.h"
#include "core/io/read_file.h"

namespace ecvgrasp::internal {
namespace {

using Json = nlohmann::json;

// SAX handler that only tracks where in the document the parser is, so that an error the
// DOM parser reports without context (number overflow) can be given its JSON path.
class PathTracker : public nlohmann::json_sax<Json> {
 public:
  std::string error_path;
  size_t error_position = 0;
  bool failed = false;

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override {
    stack_.push_back({false, 0, {}});
    return true;
  }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return Value();
  }
  bool start_array(std::size_t) override {
    stack_.push_back({true, 0, {}});
    return true;
  }
  bool end_array() override {
    stack_.pop_back();
    return Value();
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception&) override {
    failed = true;
    error_position = position;
    error_path = Path();
    return false;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string key;
  };
  bool Value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  std::string Path() const {
    std::string out;
    for (const Frame& f : stack_) {
      if (f.array) {
        out += fmt::format("[{}]", f.index);
      } else {
        out += (out.empty() ? "" : ".") + f.key;
      }
    }
    return out;
  }
  std::vector<Frame> stack_;
};

std::string JsonTypeName(const Json& j) {
  if (j.is_number()) return "a number";
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    return s.size() <= 24 ? "the string \"" + s + "\"" : "a string";
  }
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

}  // namespace

Json ReadCheckedJsonFile(const std::filesystem::path& file, size_t max_bytes) {
  try {
    return ReadJsonFile(file, max_bytes);
  } catch (const InputError& e) {
    if (!e.field().empty() || !std::filesystem::is_regular_file(file)) throw;
    // A syntax error (a NaN literal, a missing comma): say where in the document it is.
    std::string text;
    try {
      text = ReadFileBytes(file, max_bytes);
    } catch (const InputError&) {
      throw e;  // too large, unreadable: the first error says so
    }
    PathTracker tracker;
    Json::sax_parse(text, &tracker);
    if (!tracker.failed || tracker.error_path.empty()) throw;
    std::string what = e.what();
    const std::string prefix = e.where() + ": ";
    if (what.compare(0, prefix.size(), prefix) == 0) what = what.substr(prefix.size());
    throw InputError(e.where(), tracker.error_path, what);
  } catch (const nlohmann::json::out_of_range&) {
    // Only number overflow reaches here (ReadJsonFile maps syntax errors itself): find where.
    const std::string text = ReadFileBytes(file, max_bytes);
    PathTracker tracker;
    Json::sax_parse(text, &tracker);
    const size_t upto = std::min(tracker.error_position, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(upto), '\n');
    throw InputError(file.string(), tracker.error_path,
                     fmt::format("number out of range (not finite) at line {}", line));
  }
}

void JsonNode::Fail(const std::string& what) const { throw InputError(file_, path_, what); }

void JsonNode::RequireObject() const {
  if (!value_->is_object()) Fail("expected an object, got " + JsonTypeName(*value_));
}

void JsonNode::AllowOnly(std::initializer_list<const char*> keys) const {
  RequireObject();
  for (const auto& item : value_->items()) {
    const bool known =
        std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
    if (!known) {
      std::string allowed;
      for (const char* k : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
      const std::string child = path_.empty() ? item.key() : path_ + "." + item.key();
      throw InputError(file_, child, "unknown key (allowed here: " + allowed + ")");
    }
  }
}

bool JsonNode::Has(const char* key) const {
  RequireObject();
  return value_->contains(key);
}

std::optional<JsonNode> JsonNode::Find(const char* key) const {
  RequireObject();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonNode(*it, file_, path_.empty() ? key : path_ + "." + key);
}

JsonNode JsonNode::At(const char* key) const {
  std::optional<JsonNode> child = Find(key);
  if (!child) {
    throw InputError(file_, path_.empty() ? key : path_ + "." + key, "missing required field");
  }
  return *child;
}

std::vector<JsonNode> JsonNode::Items(size_t min_size, size_t max_size) const {
  if (!value_->is_array()) Fail("expected an array, got " + JsonTypeName(*value_));
  const size_t n = value_->size();
  if (n < min_size || n > max_size) {
    if (min_size == max_size) Fail(fmt::format("expected {} elements, got {}", min_size, n));
    if (max_size == SIZE_MAX)
      Fail(fmt::format("expected at least {} elements, got {}", min_size, n));
    Fail(fmt::format("expected {} to {} elements, got {}", min_size, max_size, n));
  }
  std::vector<JsonNode> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i)
    out.emplace_back((*value_)[i], file_, fmt::format("{}[{}]", path_, i));
  return out;
}

double JsonNode::Number() const {
  if (!value_->is_number()) Fail("expected a number, got " + JsonTypeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) Fail("not a finite number");
  return v;
}

double JsonNode::Positive() const {
  const double v = Number();
  if (!(v > 0)) Fail(fmt::format("must be > 0, got {}", v));
  return v;
}

double JsonNode::NonNegative() const {
  const double v = Number();
  if (!(v >= 0)) Fail(fmt::format("must be >= 0, got {}", v));
  return v;
}

double JsonNode::InRange(double lo, double hi, const char* unit) const {
  const double v = Number();
  if (!(v >= lo && v <= hi)) {
    Fail(fmt::format("must be in [{}, {}]{}{}, got {}", lo, hi, *unit ? " " : "", unit, v));
  }
  return v;
}

int JsonNode::Integer(long long lo, long long hi) const {
  const double v = Number();
  if (v != std::floor(v)) Fail(fmt::format("expected an integer, got {}", v));
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
    Fail(fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  }
  return static_cast<int>(v);
}

bool JsonNode::Bool() const {
  if (!value_->is_boolean()) Fail("expected true or false, got " + JsonTypeName(*value_));
  return value_->get<bool>();
}

std::string JsonNode::String() const {
  if (!value_->is_string()) Fail("expected a string, got " + JsonTypeName(*value_));
  return value_->get<std::string>();
}

Eigen::Vector2d JsonNode::Vector2() const {
  const std::vector<JsonNode> items = Items(2, 2);
  return {items[0].Number(), items[1].Number()};
}

Eigen::Vector3d JsonNode::Vector3() const {
  const std::vector<JsonNode> items = Items(3, 3);
  return {items[0].Number(), items[1].Number(), items[2].Number()};
}

Eigen::Vector3d JsonNode::Vector3InRange(double lo, double hi, const char* unit) const {
  const std::vector<JsonNode> items = Items(3, 3);
  return {items[0].InRange(lo, hi, unit), items[1].InRange(lo, hi, unit),
          items[2].InRange(lo, hi, unit)};
}

Eigen::Vector3f JsonNode::Colour() const {
  const std::string s = String();
  const bool ok =
      s.size() == 7 && s[0] == '#' &&
      std::all_of(s.begin() + 1, s.end(), [](unsigned char c) { return std::isxdigit(c) != 0; });
  if (!ok) Fail("expected a colour \"#rrggbb\" (sRGB hex), got \"" + s + "\"");
  Eigen::Vector3f rgb;
  for (int i = 0; i < 3; ++i) {
    const int byte = std::stoi(s.substr(1 + 2 * i, 2), nullptr, 16);
    rgb[i] = SrgbToLinear(static_cast<float>(byte) / 255.0f);
  }
  return rgb;
}

}  // namespace ecvgrasp::internal
