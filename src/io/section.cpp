#include "io/section.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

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

thread_local std::vector<std::string>* recorded_keys = nullptr;

}  // namespace

KeyRecorder::KeyRecorder(std::vector<std::string>& out) : previous_(recorded_keys) { recorded_keys = &out; }
KeyRecorder::~KeyRecorder() { recorded_keys = previous_; }

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

Section::Section(const YAML::Node& node, std::string path, Problems& problems, std::initializer_list<const char*> keys,
                 bool required)
    : node_(node), path_(std::move(path)), problems_(problems), keys_(keys.begin(), keys.end()) {
  if (recorded_keys != nullptr) {
    for (const std::string& k : keys_) recorded_keys->push_back(key_path(k));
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

std::optional<double> Section::number(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  return to_number(n, key_path(key));
}

std::optional<double> Section::required_number(const std::string& key) {
  if (!has(key)) {
    if (present_) missing(key);
    return std::nullopt;
  }
  return number(key);
}

std::optional<std::array<double, 2>> Section::pair(const std::string& key, bool allow_infinity) {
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
  return ok ? std::optional(out) : std::nullopt;
}

std::optional<std::array<double, 2>> Section::required_pair(const std::string& key) {
  if (!has(key)) {
    if (present_) missing(key);
    return std::nullopt;
  }
  return pair(key);
}

std::optional<std::vector<double>> Section::list(const std::string& key, std::size_t n) {
  const YAML::Node node = get(key);
  if (!node.IsDefined() || node.IsNull()) return std::nullopt;
  if (!node.IsSequence() || node.size() != n) {
    problem(key, show(node), "must be a list of " + std::to_string(n) + " numbers");
    return std::nullopt;
  }
  std::vector<double> out(n);
  bool ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = to_number(node[i], key_path(key) + "[" + std::to_string(i) + "]");
    if (v) out[i] = *v; else ok = false;
  }
  return ok ? std::optional(out) : std::nullopt;
}

std::optional<std::string> Section::string(const std::string& key) {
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

void require(Section& s, const std::string& key, double v, bool ok, const char* rule) {
  if (!ok) s.problem(key, format_shortest(v), rule);
}

void require_each(Section& s, const std::string& key, const std::array<double, 2>& v,
                  const std::function<bool(double)>& ok, const char* rule) {
  for (int i = 0; i < 2; ++i) {
    if (!ok(v[i])) s.problem(key + "[" + std::to_string(i) + "]", format_shortest(v[i]), rule);
  }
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
  const auto v = s.number(key);
  if (!v) return fallback;
  if (*v != std::floor(*v) || *v < lo || *v > hi) {
    s.problem(key, format_shortest(*v), "must be a whole number in [" + std::to_string(lo) + ", " +
                                            std::to_string(hi) + "]");
    return fallback;
  }
  return static_cast<int>(*v);
}

}  // namespace visforce::scenario_io
