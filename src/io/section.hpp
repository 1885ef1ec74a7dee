#pragma once
// Strict reading of one map of a scenario file: every key the section knows is listed up front,
// every problem is collected (never thrown) with its key path, value and rule, and a key nobody
// knows is reported, so a typo never falls back to a default.
#include <array>
#include <functional>
#include <initializer_list>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "visforce/core/enum_names.hpp"
#include "visforce/core/types.hpp"

namespace visforce::scenario_io {

using Problems = std::vector<std::string>;

/// The node as the user wrote it, in one line, for messages.
std::string show(const YAML::Node& n);

/// While alive, every Section constructed on this thread appends the path of each key it knows to
/// `out` (scenario_keys(): the validator's own key lists, not a copy of them).
class KeyRecorder {
 public:
  explicit KeyRecorder(std::vector<std::string>& out);
  ~KeyRecorder();
  KeyRecorder(const KeyRecorder&) = delete;
  KeyRecorder& operator=(const KeyRecorder&) = delete;

 private:
  std::vector<std::string>* previous_;
};

class Section {
 public:
  /// `keys` are all the keys the section may hold, in the order of the file format.
  Section(const YAML::Node& node, std::string path, Problems& problems, std::initializer_list<const char*> keys,
          bool required = true);

  bool present() const { return present_; }
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  Problems& problems() { return problems_; }

  bool has(const std::string& key) const;
  /// The node at `key` (undefined when absent); `key` must be one of the section's keys.
  YAML::Node get(const std::string& key) const;

  void problem(const std::string& key, const std::string& value, const std::string& rule);
  void missing(const std::string& key, const std::string& why = "required");

  /// Number at `key`; nullopt when absent, or (with a problem) when not a finite number.
  std::optional<double> number(const std::string& key);
  /// The number at `key`, or `fallback` (the option struct's own default) when absent or invalid.
  double number(const std::string& key, double fallback) { return number(key).value_or(fallback); }
  std::optional<double> required_number(const std::string& key);
  /// With `allow_infinity`, .inf is a value (a limit that is not there); −.inf and NaN are not.
  std::optional<std::array<double, 2>> pair(const std::string& key, bool allow_infinity = false);
  std::optional<std::array<double, 2>> required_pair(const std::string& key);
  /// A list of exactly `n` finite numbers at `key`; nullopt when absent, or (with a problem) when not.
  std::optional<std::vector<double>> list(const std::string& key, std::size_t n);
  std::optional<std::string> string(const std::string& key);

  /// The enumerator named at `key`; `fallback` when absent; nullopt (with a problem) when the
  /// name is not in E's table.
  template <NamedEnum E>
  std::optional<E> choice(const std::string& key, E fallback) {
    const auto s = string(key);
    if (!s) return has(key) ? std::nullopt : std::optional<E>(fallback);
    if (const auto v = parse_enum<E>(*s)) return v;
    problem(key, *s, "must be one of " + enum_choices<E>());
    return std::nullopt;
  }

  /// Reports the keys present that the section does not know, and keys given twice.
  void finish();

 private:
  std::optional<double> to_number(const YAML::Node& n, const std::string& where, bool allow_infinity = false);

  YAML::Node node_;
  std::string path_;
  Problems& problems_;
  std::vector<std::string> keys_;
  bool present_ = true;
};

// Rules on values, each adding a problem naming the key and the value.
void require(Section& s, const std::string& key, double v, bool ok, const char* rule);
void require_each(Section& s, const std::string& key, const std::array<double, 2>& v,
                  const std::function<bool(double)>& ok, const char* rule);
inline bool positive(double v) { return v > 0; }
inline Vec2 vec(const std::array<double, 2>& a) { return Vec2(a[0], a[1]); }
std::string show_pair(const std::array<double, 2>& v);

/// A whole number in [lo, hi] at `key`, or `fallback` when absent or invalid.
int whole_number(Section& s, const std::string& key, int fallback, int lo, int hi);

/// Runs a library constructor's own check of what the section read; its std::invalid_argument
/// becomes a problem. Only when the section has no problem of its own: the library stops at its
/// first and names the same parameters, so it would repeat what the reader has reported.
/// The core's messages already name the parameter as a key path ("arm.masses[1] = ..."); others
/// are put under the section's.
template <class F>
void library_check(Section& s, std::size_t problems_before, F&& construct) {
  if (!s.present() || s.problems().size() != problems_before) return;
  try {
    construct();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string head = what.substr(0, what.find_first_of(" :"));
    s.problems().push_back(head.find('.') != std::string::npos ? what : s.path() + ": " + what);
  }
}

}  // namespace visforce::scenario_io
