#include "io/section.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace visforce::scenario_io {
namespace {

// yaml-cpp also reads .nan/.inf spellings; anything else must be a plain decimal number:
// [+-] (digits [. digits] | . digits) [(e|E) [+-] digits].
bool parses_as_number(const std::string& s) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return true;
  std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  const std::string rest = s.substr(i);
  if (rest == ".inf" || rest == ".Inf" || rest == ".INF") return true;
  auto digits = [&] {
    const std::size_t start = i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    return i - start;
  };
  std::size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

thread_local std::vector<SchemaEntry>* recording = nullptr;

// `path` with each list index "[k]" written "[]": the schema has one entry for all items of a list.
std::string without_indices(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] != '[') continue;
    std::size_t j = i + 1;
    while (j < path.size() && path[j] >= '0' && path[j] <= '9') ++j;
    if (j > i + 1 && j < path.size() && path[j] == ']') i = j - 1;
  }
  return out;
}

// The record of `path`, made when first met; nullptr when nothing records.
SchemaEntry* record_of(const std::string& indexed_path) {
  if (recording == nullptr) return nullptr;
  const std::string path = without_indices(indexed_path);
  for (SchemaEntry& e : *recording) {
    if (e.path == path) return &e;
  }
  recording->push_back(SchemaEntry{path, "", "", "", nullptr, {}, ""});
  return &recording->back();
}

void add_rule(const std::string& path, const std::string& text) {
  if (SchemaEntry* e = record_of(path)) {
    if (std::find(e->rules.begin(), e->rules.end(), text) == e->rules.end()) e->rules.push_back(text);
  }
}

}  // namespace

Default::Default(const std::vector<double>& v) : value_(nlohmann::ordered_json::array()) {
  text_ = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    text_ += (i ? ", " : "") + format_shortest(v[i]);
    value_.push_back(v[i]);
  }
  text_ += "]";
}

bool schema_recording() { return recording != nullptr; }

SchemaRecorder::SchemaRecorder(std::vector<SchemaEntry>& out) : previous_(recording) { recording = &out; }
SchemaRecorder::~SchemaRecorder() { recording = previous_; }

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

Section::Section(const YAML::Node& node, std::string path, Problems& problems, std::initializer_list<Key> keys,
                 bool required)
    : node_(node), path_(std::move(path)), problems_(problems) {
  for (const Key& k : keys) keys_.emplace_back(k.name);
  if (recording != nullptr) {
    if (!path_.empty()) {
      SchemaEntry* e = record_of(path_);
      if (e->type.empty()) {
        e->type = "section";
        e->default_text = required ? "required" : "optional";
      }
      // An item of a list of sections ("key[]") is described by its list.
      if (e->description.empty() && e->path.size() > 2 && e->path.compare(e->path.size() - 2, 2, "[]") == 0) {
        e->description = "each item of " + e->path.substr(0, e->path.size() - 2);
      }
    }
    for (const Key& k : keys) {
      SchemaEntry* e = record_of(key_path(k.name));
      if (e->description.empty()) {
        e->unit = k.unit;
        e->description = k.description;
      }
    }
  }
  if (!node_.IsDefined() || node_.IsNull()) {
    present_ = false;
    if (required) problems_.push_back(path_ + ": missing (required section)");
  } else if (!node_.IsMap()) {
    present_ = false;
    problems_.push_back((path_.empty() ? std::string("(top level)") : path_) + " = " + show(node_) +
                        ": must be a map of keys");
  }
}

bool Section::has(const std::string& key) const {
  const YAML::Node n = get(key);
  return n.IsDefined() && !n.IsNull();
}

YAML::Node Section::get(const std::string& key) const {
  // A reader asking for a key its section does not list is a bug of the reader, not of the file.
  if (std::find(keys_.begin(), keys_.end(), key) == keys_.end()) {
    throw std::logic_error("scenario reader: " + key_path(key) + " is not a key of its section");
  }
  if (!present_) return YAML::Node();
  return node_[key];
}

void Section::problem(const std::string& key, const std::string& value, const std::string& rule) {
  problems_.push_back(key_path(key) + " = " + value + ": " + rule);
}

void Section::missing(const std::string& key, const std::string& why) {
  problems_.push_back(key_path(key) + ": missing (" + why + ")");
}

void Section::note(const std::string& key, const std::string& type, const Default& d) {
  if (SchemaEntry* e = record_of(key_path(key)); e != nullptr && e->type.empty()) {
    e->type = type;
    e->default_text = d.text();
    e->default_value = d.value();
  }
}

std::string Section::rule(const std::string& key, const std::string& text) {
  add_rule(key_path(key), text);
  return text;
}

void Section::note_rules(const std::string& key, std::initializer_list<Rule> rules) {
  for (const Rule& r : rules) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
    std::string text;
    if (r.element >= 0) {
      text += '[';
      text += std::to_string(r.element);
      text += "] ";
    }
    text += r.text;
    add_rule(key_path(key), text);
  }
}

void Section::check(const std::string& key, const std::vector<double>& v, std::initializer_list<Rule> rules) {
  for (const Rule& r : rules) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (r.element >= 0 && static_cast<std::size_t>(r.element) != i) continue;
      if (r.ok(v[i])) continue;
      problem(key + "[" + std::to_string(i) + "]", format_shortest(v[i]), r.text);
    }
  }
}

std::optional<double> Section::number(const std::string& key, const Default& d, std::initializer_list<Rule> rules) {
  note(key, "number", d);
  note_rules(key, rules);
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  const auto v = to_number(n, key_path(key));
  if (v) {
    for (const Rule& r : rules) {
      if (!r.ok(*v)) problem(key, format_shortest(*v), r.text);
    }
  }
  return v;
}

std::optional<double> Section::required_number(const std::string& key, std::initializer_list<Rule> rules) {
  if (!has(key)) {
    note(key, "number", Default::required());
    note_rules(key, rules);
    if (present_) missing(key);
    return std::nullopt;
  }
  return number(key, Default::required(), rules);
}

std::optional<std::array<double, 2>> Section::pair(const std::string& key, const Default& d,
                                                   std::initializer_list<Rule> rules, bool allow_infinity) {
  note(key, allow_infinity ? "pair of numbers (.inf allowed)" : "pair of numbers", d);
  return read_pair(key, rules, allow_infinity);
}

std::optional<std::array<double, 2>> Section::required_pair(const std::string& key, std::initializer_list<Rule> rules) {
  note(key, "pair of numbers", Default::required());
  if (!has(key)) {
    note_rules(key, rules);
    if (present_) missing(key);
    return std::nullopt;
  }
  return read_pair(key, rules, false);
}

std::optional<std::array<double, 2>> Section::read_pair(const std::string& key, std::initializer_list<Rule> rules,
                                                        bool allow_infinity) {
  note_rules(key, rules);
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (!n.IsSequence() || n.size() != 2) {
    problem(key, show(n), "must be a list of 2 numbers");
    return std::nullopt;
  }
  std::array<double, 2> out{};
  bool ok = true;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto v = to_number(n[i], key_path(key) + "[" + std::to_string(i) + "]", allow_infinity);
    if (v) out[i] = *v; else ok = false;
  }
  if (!ok) return std::nullopt;
  check(key, {out[0], out[1]}, rules);
  return out;
}

std::optional<std::vector<double>> Section::list(const std::string& key, std::size_t n, const Default& d,
                                                 std::initializer_list<Rule> rules, bool allow_infinity) {
  note(key, "list of " + std::to_string(n) + (allow_infinity ? " numbers (.inf allowed)" : " numbers"), d);
  note_rules(key, rules);
  const YAML::Node node = get(key);
  if (!node.IsDefined() || node.IsNull()) return std::nullopt;
  if (!node.IsSequence() || node.size() != n) {
    problem(key, show(node), "must be a list of " + std::to_string(n) + " numbers");
    return std::nullopt;
  }
  std::vector<double> out(n);
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = to_number(node[i], key_path(key) + "[" + std::to_string(i) + "]", allow_infinity);
    if (v) out[i] = *v; else ok = false;
  }
  if (!ok) return std::nullopt;
  check(key, out, rules);
  return out;
}

std::optional<std::string> Section::string(const std::string& key, const Default& d) {
  note(key, "string", d);
  return read_string(key);
}

std::optional<std::string> Section::read_string(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (!n.IsScalar()) {
    problem(key, show(n), "must be a string");
    return std::nullopt;
  }
  return n.Scalar();
}

void Section::finish() {
  if (!present_) return;
  std::string expected;
  for (const auto& k : keys_) expected += (expected.empty() ? "" : ", ") + k;
  std::set<std::string> seen;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      problems_.push_back((path_.empty() ? std::string("(top level)") : path_) + ": the key " + show(kv.first) +
                          " is not a name (expected one of: " + expected + ")");
      continue;
    }
    const std::string k = kv.first.Scalar();
    // yaml-cpp keeps duplicate keys and lookups see only the first: the other would be ignored.
    if (!seen.insert(k).second) {
      problems_.push_back(key_path(k) + ": given more than once (each key may appear only once)");
      continue;
    }
    if (std::find(keys_.begin(), keys_.end(), k) == keys_.end()) {
      problems_.push_back(key_path(k) + ": unknown key (expected one of: " + expected + ")");
    }
  }
}

std::optional<double> Section::to_number(const YAML::Node& n, const std::string& where, bool allow_infinity) {
  double v = 0;
  // A quoted scalar ("10") is a string in YAML, even when its text reads as a number.
  if (n.IsScalar() && n.Tag() == "!") {
    problems_.push_back(where + " = \"" + n.Scalar() + "\": must be a number, not a quoted string");
    return std::nullopt;
  }
  if (!n.IsScalar() || !parses_as_number(n.Scalar())) {
    problems_.push_back(where + " = " + show(n) + ": must be a number");
    return std::nullopt;
  }
  // A well-formed number the conversion refuses lies beyond the range of a double (1e400).
  if (!YAML::convert<double>::decode(n, v)) {
    problems_.push_back(where + " = " + show(n) + ": out of range (a number must be finite, |x| < 1.8e308)");
    return std::nullopt;
  }
  if (allow_infinity && v == INFINITY) return v;
  if (!std::isfinite(v)) {
    problems_.push_back(where + " = " + show(n) + (allow_infinity ? ": must be a number or .inf" : ": must be finite"));
    return std::nullopt;
  }
  return v;
}

std::string show_pair(const std::array<double, 2>& v) {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
  std::string out = "[";
  out += format_shortest(v[0]);
  out += ", ";
  out += format_shortest(v[1]);
  out += "]";
  return out;
}

int whole_number(Section& s, const std::string& key, int fallback, int lo, int hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  s.note(key, "whole number in " + range, Default(static_cast<double>(fallback)));
  const std::string rule = s.rule(key, "must be a whole number in " + range);
  const auto v = s.number(key, Default(static_cast<double>(fallback)));
  if (!v) return fallback;
  if (*v != std::floor(*v) || *v < lo || *v > hi) {
    s.problem(key, format_shortest(*v), rule);
    return fallback;
  }
  return static_cast<int>(*v);
}

}  // namespace visforce::scenario_io
