#pragma once
// Strict reading of one map of a scenario file: every key the section knows is listed up front,
// every problem is collected (never thrown) with its key path, value and rule, and a key nobody
// knows is reported, so a typo never falls back to a default. The same calls that read a key record
// what it is (type, unit, default, rules, description) while a SchemaRecorder is alive: the
// scenario format's reference is the validator's own (scenario_schema()).
#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "visforce/core/enum_names.hpp"
#include "visforce/core/types.hpp"
#include "visforce/io/scenario_schema.hpp"

namespace visforce::scenario_io {

using Problems = std::vector<std::string>;

/// The node as the user wrote it, in one line, for messages.
std::string show(const YAML::Node& n);

/// The unit of a value that has none: a name, a count, a choice, a section.
inline constexpr const char* kNoUnit = "";
/// The type a list of sections records (Section::note): its items are sections at "key[i]", recorded
/// for the schema as "key[]".
inline constexpr const char* kListOfSections = "list of sections";

/// A key as its section declares it. All three are required: a key without a unit (or kNoUnit) or a
/// description does not compile.
struct Key {
  constexpr Key(const char* key_name, const char* key_unit, const char* key_description)
      : name(key_name), unit(key_unit), description(key_description) {}
  const char* name;
  const char* unit;
  const char* description;
};

/// A rule on one number: the predicate and the text its problem states ("must be > 0"). With
/// `element` >= 0 it applies to that element of a list only, else to each.
struct Rule {
  bool (*ok)(double);
  const char* text;
  int element = -1;
};
constexpr Rule at(int element, Rule r) { return {r.ok, r.text, element}; }
inline constexpr Rule kPositive{[](double v) { return v > 0; }, "must be > 0"};
inline constexpr Rule kNonNegative{[](double v) { return v >= 0; }, "must be >= 0"};

/// What applies when a key is absent: a value (the option struct's own default), "required", or a
/// text saying what applies instead (another key's value, nothing).
class Default {
 public:
  Default(double v) : text_(format_shortest(v)), value_(v) {}
  Default(const std::array<double, 2>& v) : Default(std::vector<double>(v.begin(), v.end())) {}
  Default(const Vec2& v) : Default(std::vector<double>{v[0], v[1]}) {}
  template <std::size_t N>
  Default(const std::array<double, N>& v) : Default(std::vector<double>(v.begin(), v.end())) {}
  explicit Default(const std::vector<double>& v);
  static Default required() { return Default("required", nullptr); }
  /// Not one value: `text` says what applies ("half the length", "none: no image bounds").
  static Default text(std::string text) { return Default(std::move(text), nullptr); }
  static Default name(const std::string& choice) { return Default(choice, choice); }
  const std::string& text() const { return text_; }
  const nlohmann::ordered_json& value() const { return value_; }

 private:
  Default(std::string text, nlohmann::ordered_json value) : text_(std::move(text)), value_(std::move(value)) {}
  std::string text_;
  nlohmann::ordered_json value_;
};

/// While alive, every Section made on this thread records its keys into `out`: each key's path,
/// unit and description from the section's declaration, its type and default from the accessor
/// that reads it, and its rules, in the order met (scenario_schema()). A key met again (another
/// run of the readers) keeps what was recorded first and gains only rules not yet recorded.
class SchemaRecorder {
 public:
  explicit SchemaRecorder(std::vector<SchemaEntry>& out);
  ~SchemaRecorder();
  SchemaRecorder(const SchemaRecorder&) = delete;
  SchemaRecorder& operator=(const SchemaRecorder&) = delete;

 private:
  std::vector<SchemaEntry>* previous_;
};

/// A SchemaRecorder is alive on this thread: a reader whose items hang on another key's choice reads
/// them anyway, so that the schema's discovery meets their keys.
bool schema_recording();

class Section {
 public:
  /// `keys` are all the keys the section may hold, in the order of the file format.
  Section(const YAML::Node& node, std::string path, Problems& problems, std::initializer_list<Key> keys,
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

  /// Records `type` and `d` for `key` (for a key read without one of the accessors below).
  void note(const std::string& key, const std::string& type, const Default& d);
  /// Records a rule of `key` checked elsewhere (another key's value, the options' own checks of
  /// sim), and returns its text for the problem message: one text for both.
  std::string rule(const std::string& key, const std::string& text);

  /// Number at `key`; nullopt when absent, or (with a problem) when not a finite number. `rules` are
  /// checked on a number read, each breach a problem.
  std::optional<double> number(const std::string& key, const Default& d, std::initializer_list<Rule> rules = {});
  /// The number at `key`, or `fallback` (the option struct's own default) when absent or invalid.
  double number(const std::string& key, double fallback, std::initializer_list<Rule> rules = {}) {
    return number(key, Default(fallback), rules).value_or(fallback);
  }
  std::optional<double> required_number(const std::string& key, std::initializer_list<Rule> rules = {});
  /// With `allow_infinity`, .inf is a value (a limit that is not there); −.inf and NaN are not.
  std::optional<std::array<double, 2>> pair(const std::string& key, const Default& d,
                                            std::initializer_list<Rule> rules = {}, bool allow_infinity = false);
  std::optional<std::array<double, 2>> required_pair(const std::string& key, std::initializer_list<Rule> rules = {});
  /// A list of exactly `n` finite numbers at `key` (with `allow_infinity`, .inf too); nullopt when
  /// absent, or (with a problem) when not.
  std::optional<std::vector<double>> list(const std::string& key, std::size_t n, const Default& d,
                                          std::initializer_list<Rule> rules = {}, bool allow_infinity = false);
  std::optional<std::string> string(const std::string& key, const Default& d);

  /// The enumerator named at `key`; `fallback` when absent; nullopt (with a problem) when the
  /// name is not in E's table.
  template <NamedEnum E>
  std::optional<E> choice(const std::string& key, E fallback) {
    note(key, "one of " + enum_choices<E>(), Default::name(to_string(fallback)));
    const auto s = read_string(key);
    if (!s) return has(key) ? std::nullopt : std::optional<E>(fallback);
    if (const auto v = parse_enum<E>(*s)) return v;
    problem(key, *s, "must be one of " + enum_choices<E>());
    return std::nullopt;
  }

  /// Reports the keys present that the section does not know, and keys given twice.
  void finish();

 private:
  std::optional<double> to_number(const YAML::Node& n, const std::string& where, bool allow_infinity = false);
  std::optional<std::string> read_string(const std::string& key);
  std::optional<std::array<double, 2>> read_pair(const std::string& key, std::initializer_list<Rule> rules,
                                                 bool allow_infinity);
  void check(const std::string& key, const std::vector<double>& v, std::initializer_list<Rule> rules);
  void note_rules(const std::string& key, std::initializer_list<Rule> rules);

  YAML::Node node_;
  std::string path_;
  Problems& problems_;
  std::vector<std::string> keys_;
  bool present_ = true;
};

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
