// scenario_schema(): the validator's own record of every key. Each key is described; each rule it
// records is the text the validator prints for a value that breaks it (one violating value per rule,
// so a rule whose text and check drift apart fails here); each default is the value --dump-scenario
// writes (scenario_to_yaml, which the command prints) when the key is not given; the fixture that
// sets every key holds known keys only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visforce/io/scenario_file.hpp"
#include "visforce/io/scenario_schema.hpp"

// Named: in a unity build this file shares a translation unit with the other scenario tests.
namespace schema_test {
namespace {

using visforce::SchemaEntry;

// Every key path of a YAML map ("analysis.region.q1"), sections included.
void paths_of(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    out.insert(path);
    if (kv.second.IsMap()) paths_of(kv.second, path, out);
  }
}

// The node at a dotted path, or an undefined node.
YAML::Node at_path(const YAML::Node& root, const std::string& path) {
  YAML::Node node = YAML::Clone(root);
  std::string::size_type start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    // "key[]": the first item of the list at key.
    const bool item = part.size() > 2 && part.compare(part.size() - 2, 2, "[]") == 0;
    const std::string name = item ? part.substr(0, part.size() - 2) : part;
    if (!node.IsMap() || !node[name]) return YAML::Node(YAML::NodeType::Undefined);
    node = node[name];
    if (item) {
      if (!node.IsSequence() || node.size() == 0) return YAML::Node(YAML::NodeType::Undefined);
      node = node[0];
    }
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

// The smallest file the validator accepts, and two that reach the keys it leaves out: every default
// the dump writes is written by one of them without being given.
const std::string kMinimal = R"(name: minimal
wall: {stiffness: [200, 0], rest_point: [0.3, 0]}
target: {position: [0.3, 0.145]}
controller: {desired_force: 18, K_xi: [0.1, 0.1], K_p: [1, 0.1], K_Fc: [10, 0.1]}
initial: {q: [1.5707963267948966, -1.5707963267948966]}
simulation: {duration: 5}
)";
// The line target, a disturbance, the estimated loop with the ca model, analysis.margins.
const std::string kEstimated = kMinimal + R"(disturbance: {force: [0.5, -0.3]}
analysis: {margins: {}}
)";
const std::vector<std::string> kEstimatedSets = {"target.motion=line", "target.velocity=[0, 0.05]",
                                                 "controller.target_velocity=estimated",
                                                 "controller.observer.model=ca"};
// The sine target, the sampled loop, the rendered camera, the estimated loop's default model.
const std::vector<std::string> kSampledSets = {"target.motion=sine", "target.amplitude=[0, 0.02]",
                                               "target.frequency=0.5", "camera.source=rendered", "sensing={}",
                                               "controller.target_velocity=estimated"};

// The path target, one segment of each motion.
const std::vector<std::string> kPathSets = {
    "target.motion=path",
    "target.segments=[{motion: circle, centre: [0.01, 0], angular_velocity: 2, duration: 1}, {motion: line, "
    "velocity: [0, 0.05], duration: 1}, {motion: static, duration: 1}]"};

struct Variant {
  const char* name;
  std::string text;
  std::vector<std::string> sets;
};
const std::vector<Variant> kVariants = {{"minimal", kMinimal, {}},
                                        {"estimated", kEstimated, kEstimatedSets},
                                        {"sampled", kMinimal, kSampledSets},
                                        {"path", kMinimal, kPathSets}};

// The input as given (the file and its overrides), and the dump of it.
struct Read {
  YAML::Node given;
  YAML::Node dumped;
};
Read read(const Variant& v) {
  Read r{YAML::Load(v.text), YAML::Load(visforce::scenario_to_yaml(visforce::load_scenario_text(v.text, v.sets)))};
  for (const std::string& s : v.sets) {
    const auto eq = s.find('=');
    YAML::Node node = r.given;
    const std::string path = s.substr(0, eq);
    std::string::size_type start = 0;
    for (std::string::size_type dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
      node.reset(node[path.substr(start, dot - start)]);
    }
    node[path.substr(start)] = YAML::Load(s.substr(eq + 1));
  }
  return r;
}

const SchemaEntry& entry(const std::vector<SchemaEntry>& schema, const std::string& path) {
  const auto it = std::find_if(schema.begin(), schema.end(), [&](const SchemaEntry& e) { return e.path == path; });
  if (it == schema.end()) throw std::runtime_error(path + ": not in the schema");
  return *it;
}

TEST(ScenarioSchema, EachKeyOnceWithTheSectionsAndTheirKeys) {
  const std::vector<std::string> keys = visforce::scenario_keys();
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size()) << "a key path twice";
  // A few from each depth, written out by hand from the format's description, and the keys of one
  // motion only (velocity: line; frequency: sine), met by reading each choice.
  for (const char* k : {"name", "arm.masses", "sensing", "sensing.camera.latency", "sensing.force_sensor.cutoff",
                        "controller.observer.model", "target.appearance.colour", "analysis.region.min_det",
                        "analysis.margins.control_rates", "simulation.mujoco_integrator", "target.velocity",
                        "target.frequency"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
  // Each key after its section.
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto dot = keys[i].rfind('.');
    if (dot == std::string::npos) continue;
    const auto parent = std::find(keys.begin(), keys.end(), keys[i].substr(0, dot));
    EXPECT_LT(parent - keys.begin(), static_cast<std::ptrdiff_t>(i)) << keys[i];
  }
}

// The unit's words are SI units, pixels or the observer's two models (the process noise's unit
// depends on the model): a misspelt unit fails. kNoUnit is the empty text.
bool is_unit(const std::string& unit) {
  static const std::set<std::string> words = {"m", "kg", "s", "Hz", "px", "N", "rad", "cv", "ca"};
  std::string word;
  for (const char c : unit + " ") {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      word += c;
    } else {
      if (!word.empty() && !words.count(word)) return false;
      word.clear();
      if (!std::isdigit(static_cast<unsigned char>(c)) && std::string(" /^(),").find(c) == std::string::npos) return false;
    }
  }
  return true;
}

TEST(ScenarioSchema, EveryKeyHasATypeADefaultADescriptionAndAUnitOrNone) {
  for (const SchemaEntry& e : visforce::scenario_schema()) {
    EXPECT_FALSE(e.type.empty()) << e.path << ": no accessor recorded a type";
    EXPECT_FALSE(e.default_text.empty()) << e.path << ": no default recorded";
    EXPECT_FALSE(e.description.empty()) << e.path << ": not declared by its section";
    EXPECT_TRUE(is_unit(e.unit)) << e.path << ": unit " << e.unit;
    // A default value is only where the text says the value.
    if (e.default_text == "required") {
      EXPECT_TRUE(e.default_value.is_null()) << e.path;
    }
  }
  // A section's type, and no unit where there is none, from the format's description.
  const auto schema = visforce::scenario_schema();
  EXPECT_EQ(entry(schema, "sensing.camera").type, "section");
  EXPECT_EQ(entry(schema, "wall.stiffness").unit, "N/m");
  EXPECT_EQ(entry(schema, "name").unit, "");
  EXPECT_EQ(entry(schema, "target.motion").type, "one of static | line | sine | path");
  EXPECT_EQ(entry(schema, "target.segments").type, "list of sections");
  EXPECT_EQ(entry(schema, "target.segments[].motion").type, "one of static | line | circle");
  EXPECT_EQ(entry(schema, "analysis.worst_case.frequencies").type, "whole number in [1, 10000]");
  EXPECT_EQ(entry(schema, "controller.desired_force").default_text, "required");
}

// A number that breaks a rule, read from the rule's own words (not from the validator's predicate):
// "> 0" and ">= 0" are broken by -1, an interval "[a, b)" or "(a, b]" by b + 1, a whole number in
// [lo, hi] by lo - 1. Empty when the words are none of these.
std::string breaking(const std::string& rule) {
  const auto starts = [&](const char* head) { return rule.rfind(head, 0) == 0; };
  if (starts("must be > 0") || starts("must be >= 0") || starts("must be finite and > 0") ||
      starts("must be finite and >= 0") || starts("must be a finite rate > 0")) {
    return "-1";
  }
  if (starts("must be a whole number of pixels")) return "1.5";
  if (starts("must not be 0")) return "0";
  if (starts("must be a whole number") && rule.find(" in [") != std::string::npos) {
    return std::to_string(std::stod(rule.substr(rule.find(" in [") + 5)) - 1);
  }
  const std::string upper = rule.substr(rule.find(", ") + 2);
  if ((starts("must be in (") || starts("must be in [") || starts("must lie in [")) && !upper.empty() &&
      std::isdigit(static_cast<unsigned char>(upper[0]))) {
    return std::to_string(std::stod(upper) + 1);
  }
  return "";
}

// The rules whose breach needs other keys, or a value of a whole list: the overrides that break
// each, and what the message holds where it puts a value met into the rule's text.
struct Breach {
  std::vector<std::string> sets;
  std::string problem_key;  // the key path the message names
  std::map<std::string, std::string> replace = {};  // in the rule's text, to give the message's
  int variant = -1;  // of kVariants; -1: the first whose dump holds the key
};
const std::map<std::string, Breach> kBreaches = {
    {"name", {{"name=-bad"}, "name"}},
    {"arm.com", {{"arm.com=[0.15, 0.5]"}, "arm.com[1]", {{"lengths[i]]", "lengths[1] = 0.3]"}}}},
    {"camera.image_size", {{"camera.image_size=[8, 480]"}, "camera.image_size[0]"}},
    {"camera.source", {{"camera.source=rendered"}, "camera.source", {}, 0}},
    {"target.velocity", {{"target.motion=static", "target.velocity=[0, 1]"}, "target.velocity"}},
    {"target.interval", {{"target.motion=static", "target.interval=[0, 1]"}, "target.interval"}},
    {"target.amplitude", {{"target.motion=static", "target.amplitude=[0, 1]"}, "target.amplitude"}},
    {"target.frequency", {{"target.motion=static", "target.frequency=1"}, "target.frequency"}},
    {"controller.image", {{"controller.image=predicted"}, "controller.image", {}, 0}},
    {"target.start", {{"target.motion=static", "target.start=1"}, "target.start"}},
    {"target.segments", {{"target.motion=static", "target.segments=[]"}, "target.segments"}},
    {"target.segments[].velocity",
     {{"target.segments[0].velocity=[0, 1]"}, "target.segments[0].velocity", {}, 3}},
    {"target.segments[].angular_velocity",
     {{"target.segments[1].angular_velocity=1"}, "target.segments[1].angular_velocity", {}, 3}},
    {"target.segments[].turns", {{"target.segments[1].turns=1"}, "target.segments[1].turns", {}, 3}},
    {"target.segments[].duration", {{"target.segments[0].turns=1"}, "target.segments[0].duration", {}, 3}},
    {"controller.observer.initial_acceleration_std",
     {{"controller.observer.model=cv", "controller.observer.initial_acceleration_std=5"},
      "controller.observer.initial_acceleration_std"}},
    {"controller.observer.rate", {{"sensing={}", "controller.observer.rate=30"}, "controller.observer.rate"}},
    {"initial.q", {{"initial.q=[0.5, 0]"}, "initial.q"}},
    {"simulation.output_rate", {{"simulation.output_rate=1e8"}, "simulation.output_rate"}},
    {"simulation.step", {{"simulation.integrator=rk4", "simulation.step=1e-9"}, "simulation.step"}},
    {"simulation.mujoco_timestep", {{"simulation.mujoco_timestep=1e-9"}, "simulation.mujoco_timestep"}},
    {"simulation.plant",
     {{"simulation.plant=mujoco", "wall.stiffness=[200, 5]"},
      "simulation.plant",
      {{"mujoco: ", ""}, {"= 0:", "= 0 (is 5):"}}}},
    {"analysis.region.n", {{"analysis.region.n=[100000, 100000]"}, "analysis.region.n"}},
    {"analysis.margins.control_rates", {{"analysis.margins.control_rates=[]"}, "analysis.margins.control_rates"}},
    {"sensing.control_rate", {{"sensing.control_rate=1e9"}, "sensing.control_rate"}},
    {"sensing.camera.rate", {{"sensing.camera.rate=1e8"}, "sensing.camera.rate"}},
    {"sensing.force_sensor.latency",
     {{"sensing.force_sensor.latency=0.0005"}, "sensing.force_sensor.latency"}},
};

// The rules of a key with more than one rule that needs other keys: by key and rule.
const std::map<std::pair<std::string, std::string>, Breach> kRuleBreaches = {
    {{"target.segments[].centre", "only allowed with motion: circle"},
     {{"target.segments[1].centre=[0, 1]"}, "target.segments[1].centre", {}, 3}},
    {{"target.segments[].centre", "must not be [0, 0] (its length is the circle's radius)"},
     {{"target.segments[0].centre=[0, 0]"}, "target.segments[0].centre", {}, 3}},
};

// "key[]" (a list's items in the schema) as its first item "key[0]", in an override or a message.
std::string first_item(std::string path) {
  const std::string::size_type key_end = path.find('=');
  for (std::string::size_type at; (at = path.find("[]")) != std::string::npos && at < key_end;) path.replace(at, 2, "[0]");
  return path;
}

// A rule held by several keys of one shape, broken the same way for each.
Breach shared_breach(const SchemaEntry& e, const std::string& rule) {
  if (rule == "is empty: must satisfy lo <= hi") return {{e.path + "=[2, 1]"}, e.path};
  if (rule == "must satisfy 0 <= t0 < t1") return {{e.path + "=[1, 0]"}, e.path};
  if (rule == "with sensing and plant mujoco: must divide the control period 1/sensing.control_rate (a whole "
              "number of MuJoCo steps per tick)") {
    return {{"simulation.plant=mujoco", "simulation.mujoco_timestep=0.0003", "sensing={}"},
            "simulation.mujoco_timestep",
            {{"with sensing and plant mujoco: ", ""}, {"control_rate (", "control_rate = 0.001 s ("}}};
  }
  return {};
}

// The variant whose dump holds `path` first (the keys of one motion or loop need it), else the one
// that holds its section (a key the dump resolves away, as a circle's turns), else the minimal.
const Variant& variant_for(const std::string& path) {
  for (std::string p = path;; p = p.substr(0, p.rfind('.'))) {
    for (const Variant& v : kVariants) {
      if (at_path(read(v).dumped, p).IsDefined()) return v;
    }
    if (p.find('.') == std::string::npos) return kVariants[0];
  }
}

// A valid list for `path` in `v`, to break one element of: the dump's, else the default.
std::vector<std::string> valid_list(const SchemaEntry& e, const Variant& v) {
  std::vector<std::string> out;
  const YAML::Node dumped = at_path(read(v).dumped, e.path);
  if (dumped.IsSequence()) {
    for (const auto& x : dumped) out.push_back(x.Scalar());
  } else if (e.default_value.is_array()) {
    for (const auto& x : e.default_value) out.push_back(x.dump());
  } else {
    out = {"640", "480"};  // camera.image_size: no default, any image
  }
  return out;
}

TEST(ScenarioSchema, EachRuleIsTheTextTheValidatorPrintsForABreach) {
  int checked = 0;
  for (const SchemaEntry& e : visforce::scenario_schema()) {
    for (const std::string& recorded : e.rules) {
      // "[1] must be >= 0": the rule of one element; "[i] ...": of each.
      int element = -1;
      std::string rule = recorded;
      if (rule.size() > 4 && rule[0] == '[' && rule[2] == ']' && rule[3] == ' ') {
        element = rule[1] == 'i' ? 0 : rule[1] - '0';
        rule = rule.substr(4);
      }
      const Variant* v = &variant_for(e.path);
      Breach b;
      // A rule of one number is broken by its words' value; the others as told above.
      if (const std::string value = breaking(rule); !value.empty()) {
        const bool is_list = e.type.rfind("pair", 0) == 0 || e.type.rfind("list", 0) == 0 ||
                             e.type.rfind("non-empty list", 0) == 0;
        if (is_list) {
          std::vector<std::string> list = valid_list(e, *v);
          const int i = element < 0 ? 0 : element;
          list[i] = value;
          std::string text = "[";
          for (std::size_t k = 0; k < list.size(); ++k) text += (k ? ", " : "") + list[k];
          b = {{e.path + "=" + text + "]"}, e.path + "[" + std::to_string(i) + "]"};
        } else {
          b = {{e.path + "=" + value}, e.path};
        }
      } else if (kRuleBreaches.count({e.path, rule})) {
        b = kRuleBreaches.at({e.path, rule});
      } else if (b = shared_breach(e, rule); b.sets.empty() && kBreaches.count(e.path)) {
        b = kBreaches.at(e.path);
      }
      for (std::string& set : b.sets) set = first_item(set);
      b.problem_key = first_item(b.problem_key);
      if (b.variant >= 0) v = &kVariants[b.variant];
      ASSERT_FALSE(b.sets.empty()) << e.path << ": no breach known for the rule \"" << recorded << "\"";
      std::string expected = rule;
      for (const auto& [from, to] : b.replace) {
        const auto at = expected.find(from);
        ASSERT_NE(at, std::string::npos) << e.path << ": " << from << " not in \"" << rule << "\"";
        expected.replace(at, from.size(), to);
      }
      std::vector<std::string> sets = v->sets;
      sets.insert(sets.end(), b.sets.begin(), b.sets.end());
      std::vector<std::string> problems;
      try {
        visforce::load_scenario_text(v->text, sets);
      } catch (const visforce::ScenarioError& err) {
        problems = err.problems();
      }
      const bool found = std::any_of(problems.begin(), problems.end(), [&](const std::string& p) {
        const std::string head = b.problem_key + " = ";
        return p.rfind(head, 0) == 0 && p.find(expected, head.size()) != std::string::npos;
      });
      std::string all;
      for (const std::string& p : problems) all += "\n  " + p;
      EXPECT_TRUE(found) << e.path << ": the rule \"" << recorded << "\" is not what the validator printed for "
                         << b.sets.back() << ":" << all;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

// Compares a dumped value with a default value: numbers as the doubles they read as, names as text.
bool same(const YAML::Node& dumped, const nlohmann::ordered_json& value) {
  if (value.is_array()) {
    if (!dumped.IsSequence() || dumped.size() != value.size()) return false;
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (!same(dumped[i], value[i])) return false;
    }
    return true;
  }
  if (value.is_string()) return dumped.Scalar() == value.get<std::string>();
  return dumped.as<double>() == value.get<double>();
}

TEST(ScenarioSchema, EachDefaultIsWhatTheDumpWritesWhenTheKeyIsNotGiven) {
  const auto schema = visforce::scenario_schema();
  std::vector<Read> reads;
  for (const Variant& v : kVariants) reads.push_back(read(v));
  // Written only when it is set: the dump writes camera.source only for the rendered camera.
  const std::set<std::string> never_dumped_by_default = {"camera.source"};
  for (const SchemaEntry& e : schema) {
    if (e.default_value.is_null() || e.type == "section") continue;
    int compared = 0;
    for (std::size_t i = 0; i < reads.size(); ++i) {
      if (at_path(reads[i].given, e.path).IsDefined()) continue;
      const YAML::Node dumped = at_path(reads[i].dumped, e.path);
      if (!dumped.IsDefined()) continue;
      EXPECT_TRUE(same(dumped, e.default_value))
          << e.path << " in " << kVariants[i].name << ": the dump writes " << YAML::Dump(dumped) << ", the schema says "
          << e.default_text;
      ++compared;
    }
    if (!never_dumped_by_default.count(e.path)) {
      EXPECT_GT(compared, 0) << e.path << ": in no dump";
    }
  }
  // The defaults that follow other keys, as their texts say, against the same dumps.
  const YAML::Node& minimal = reads[0].dumped;
  const auto pair = [](const YAML::Node& n) { return std::array<double, 2>{n[0].as<double>(), n[1].as<double>()}; };
  const auto l = pair(minimal["arm"]["lengths"]);
  const auto m = pair(minimal["arm"]["masses"]);
  EXPECT_NE(entry(schema, "arm.com").default_text.find("half of each length"), std::string::npos);
  EXPECT_EQ(pair(minimal["arm"]["com"]), (std::array<double, 2>{l[0] / 2, l[1] / 2}));
  EXPECT_NE(entry(schema, "arm.inertia").default_text.find("m l^2 / 12"), std::string::npos);
  // The same products in the same order as a uniform rod's m l^2 / 12: equal to the last bit.
  EXPECT_EQ(pair(minimal["arm"]["inertia"]), (std::array<double, 2>{m[0] * l[0] * l[0] / 12, m[1] * l[1] * l[1] / 12}));
  EXPECT_EQ(entry(schema, "target.interval").default_text, "[0, simulation.duration]");
  const double duration = reads[1].dumped["simulation"]["duration"].as<double>();
  EXPECT_EQ(pair(reads[1].dumped["target"]["interval"]), (std::array<double, 2>{0, duration}));
  EXPECT_EQ(pair(reads[1].dumped["disturbance"]["interval"]), (std::array<double, 2>{0, duration}));
  EXPECT_EQ(entry(schema, "analysis.region.min_det").default_text, "analysis.singular_det");
  EXPECT_EQ(minimal["analysis"]["region"]["min_det"].as<double>(), minimal["analysis"]["singular_det"].as<double>());
  // q2(0) = -pi/2 < 0: the elbow branch [-pi, 0].
  EXPECT_EQ(pair(minimal["analysis"]["region"]["q2"]), (std::array<double, 2>{-M_PI, 0}));
}

// tests/io/every_key.yaml sets every key the dump writes: each must be one the validator knows.
TEST(ScenarioSchema, TheEveryKeyFixtureHoldsKnownKeysOnly) {
  std::set<std::string> fixture;
  paths_of(YAML::LoadFile(std::string(VISFORCE_SOURCE_DIR) + "/tests/io/every_key.yaml"), "", fixture);
  const std::vector<std::string> keys = visforce::scenario_keys();
  for (const std::string& k : fixture) EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
}

}  // namespace
}  // namespace schema_test
