// The sweep file: reading it and validating every key, value and grid point before anything runs.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "sweep/draws.hpp"
#include "sweep/text.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sweep/sweep_spec.hpp"

namespace visforce {
namespace fs = std::filesystem;
namespace {

using Problems = std::vector<std::string>;
using sweep_detail::grid_values;
using sweep_detail::overrides_for;
using sweep_detail::read_text;
using sweep_detail::representative;

// The node in one line, for messages. A copy of show() in src/io/scenario_yaml.cpp but for a null
// node (`seed:` with no value), which this prints as YAML's `~` and show() as `null`.
std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

// FNV-1a, 64 bits: a stable fingerprint of the sweep's inputs.
std::uint64_t fnv1a(std::string_view s, std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// A key as written, when it is a plain scalar; a key that is a list, a map or a tag without a value
// (`? [a, b]`, `!x:`) is a problem naming where it stands, and the key is skipped.
std::optional<std::string> key_name(const YAML::Node& key, const std::string& where, Problems& problems) {
  if (key.IsScalar()) return key.Scalar();
  problems.push_back(where + ": the key " + yaml_text(key) + " is not a name (keys are key paths such as controller.K_p)");
  return std::nullopt;
}

bool whole(const YAML::Node& n, std::uint64_t& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

bool number(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

// The problems of one run's scenario. `arm`: the base's arm (SweepSpec::urdf_dof), or −1 while the
// base itself is read, which sets it.
void problems_of(const std::string& prefix, const SweepSpec& spec, const std::vector<std::string>& overrides,
                 Problems& problems, int& arm) {
  try {
    const Scenario sc = load_sweep_scenario(spec, overrides);
    const int dof = sc.urdf_arm ? sc.urdf_arm->dof : 0;
    const auto name = [](int n) { return n ? "a URDF arm of " + std::to_string(n) + " joints" : std::string("the two-link arm"); };
    if (arm < 0) {
      arm = dof;
    } else if (dof != arm) {
      // sweep.csv has one column per joint of the base's arm.
      problems.push_back(prefix + "arm: has " + name(dof) + ", the base " + name(arm) +
                         ": every run of a sweep has the base's joints");
    }
  } catch (const ScenarioError& e) {
    for (const auto& p : e.problems()) problems.push_back(prefix + p);
  } catch (const std::exception& e) {
    problems.push_back(prefix + e.what());
  }
}

}  // namespace

Scenario load_sweep_scenario(const SweepSpec& spec, const std::vector<std::string>& overrides) {
  return load_scenario_text(spec.base_text, overrides, spec.base.parent_path());
}

std::size_t SweepSpec::grid_points() const {
  std::size_t n = 1;
  for (const auto& g : grid) n *= g.values.size();
  return n;
}

std::size_t SweepSpec::run_count() const { return grid_points() * runs_per_point; }

SweepSpec load_sweep_file(const std::string& path) {
  SweepSpec spec;
  spec.file = path;
  std::string text;
  YAML::Node root;
  try {
    text = read_text(path);
    root = YAML::Load(text);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError({e.what()});
  } catch (const YAML::Exception& e) {
    throw ScenarioError({path + ": not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")"});
  }
  if (!root.IsMap()) throw ScenarioError({path + ": a sweep file must be a map (base, seed, grid, random, runs, certify)"});

  Problems problems;
  static const std::set<std::string> known = {"base", "seed", "grid", "random", "runs", "certify"};
  for (const auto& kv : root) {
    const auto name = key_name(kv.first, "the sweep file", problems);
    if (!name) continue;
    const std::string& k = *name;
    if (!known.count(k)) problems.push_back(k + ": unknown key (known: base, seed, grid, random, runs, certify)");
  }

  // base
  const YAML::Node base = root["base"];
  bool base_ok = false;
  if (!base || !base.IsScalar()) {
    problems.push_back("base: required, the base scenario's file (relative to the sweep file, or absolute)");
  } else {
    fs::path b = base.Scalar();
    if (b.is_relative()) b = fs::path(path).parent_path() / b;
    spec.base = b.lexically_normal();
    try {
      spec.base_text = read_text(spec.base);
      base_ok = true;
    } catch (const std::exception& e) {
      problems.push_back("base = " + base.Scalar() + ": " + e.what());
    }
    // The base's own bases merged in once: every run loads the text, and the identity covers them.
    if (base_ok) {
      try {
        spec.base_text = resolve_scenario_bases(spec.base_text, spec.base.string());
      } catch (const ScenarioError& e) {
        base_ok = false;
        for (const auto& p : e.problems()) problems.push_back("base " + spec.base.string() + ": " + p);
      }
    }
    if (base_ok) {
      const std::size_t before = problems.size();
      int arm = -1;
      problems_of("base " + spec.base.string() + ": ", spec, {}, problems, arm);
      spec.urdf_dof = std::max(arm, 0);
      base_ok = problems.size() == before;
    }
  }

  // A varied element (arm.masses[0]) of a list the base leaves at its default gets the list from
  // the resolved base first, so that the override has an element to set; nothing else changes
  // (a default derived from the varied value, such as the inertia from the mass, still follows it).
  auto fill_for = [&](const std::string& key) {
    const auto open = key.rfind('[');
    if (!base_ok || open == std::string::npos || key.back() != ']') return;
    const std::string list = key.substr(0, open);
    YAML::Node node = YAML::Load(spec.base_text);
    nlohmann::ordered_json resolved = scenario_to_json(load_sweep_scenario(spec, {}));
    std::stringstream steps(list);
    std::string step;
    bool present = true;
    while (std::getline(steps, step, '.')) {
      if (present) {
        if (node.IsMap() && node[step]) {
          node.reset(node[step]);
        } else {
          present = false;
        }
      }
      if (!resolved.is_object() || !resolved.contains(step)) return;  // not a key: the override reports it
      resolved = nlohmann::ordered_json(resolved[step]);
    }
    if (present || !resolved.is_array()) return;
    const std::string fill = list + "=" + resolved.dump();
    if (std::find(spec.fills.begin(), spec.fills.end(), fill) == spec.fills.end()) spec.fills.push_back(fill);
  };
  auto with_fills = [&](const std::string& assignment) {
    std::vector<std::string> o = spec.fills;
    o.push_back(assignment);
    return o;
  };

  // seed, runs, certify
  if (const YAML::Node s = root["seed"]) {
    if (!whole(s, spec.seed)) problems.push_back("seed = " + yaml_text(s) + ": must be a whole number >= 0");
  }
  if (const YAML::Node r = root["runs"]) {
    std::uint64_t n = 0;
    if (!whole(r, n) || n < 1) {
      problems.push_back("runs = " + yaml_text(r) + ": must be a whole number >= 1");
    } else {
      spec.runs_per_point = static_cast<std::size_t>(n);
    }
  }
  if (const YAML::Node c = root["certify"]) {
    if (!c.IsScalar() || (c.Scalar() != "true" && c.Scalar() != "false")) {
      problems.push_back("certify = " + yaml_text(c) + ": must be true or false");
    } else {
      spec.certify = c.Scalar() == "true";
    }
  }

  // grid
  std::set<std::string> keys;
  if (const YAML::Node g = root["grid"]) {
    if (!g.IsMap()) {
      problems.push_back("grid = " + yaml_text(g) + ": must be a map from key paths to lists of values");
    } else {
      for (const auto& kv : g) {
        const auto name = key_name(kv.first, "grid", problems);
        if (!name) continue;
        const std::string& key = *name;
        if (!keys.insert(key).second) problems.push_back("grid." + key + ": given twice");
        if (!kv.second.IsSequence() || kv.second.size() == 0) {
          problems.push_back("grid." + key + " = " + yaml_text(kv.second) + ": must be a non-empty list of values");
          continue;
        }
        SweepGridKey gk{key, {}};
        for (std::size_t i = 0; i < kv.second.size(); ++i) {
          gk.values.push_back(yaml_text(kv.second[i]));
          if (base_ok) {
            if (i == 0) fill_for(key);
            problems_of("grid." + key + "[" + std::to_string(i) + "] = " + gk.values.back() + ": ", spec,
                        with_fills(key + "=" + gk.values.back()), problems, spec.urdf_dof);
          }
        }
        spec.grid.push_back(std::move(gk));
      }
    }
  }

  // random
  if (const YAML::Node r = root["random"]) {
    if (!r.IsMap()) {
      problems.push_back("random = " + yaml_text(r) + ": must be a map from key paths to distributions");
    } else {
      for (const auto& kv : r) {
        const auto named = key_name(kv.first, "random", problems);
        if (!named) continue;
        const std::string& key = *named;
        const std::string where = "random." + key;
        if (!keys.insert(key).second) problems.push_back(where + ": varied twice (in grid and random, or twice)");
        const YAML::Node d = kv.second;
        if (!d.IsMap() || d.size() != 1) {
          problems.push_back(where + " = " + yaml_text(d) +
                             ": must be one of {uniform: [lo, hi]}, {normal: [mean, sd]}, {log_uniform: [lo, hi]}");
          continue;
        }
        const auto distribution = key_name(d.begin()->first, where, problems);
        if (!distribution) continue;
        const std::string& name = *distribution;
        const YAML::Node args = d.begin()->second;
        SweepRandomKey rk{key, SweepDistribution::uniform, 0, 0};
        if (name == "uniform") {
          rk.distribution = SweepDistribution::uniform;
        } else if (name == "normal") {
          rk.distribution = SweepDistribution::normal;
        } else if (name == "log_uniform") {
          rk.distribution = SweepDistribution::log_uniform;
        } else {
          problems.push_back(where + "." + name + ": unknown distribution (uniform, normal, log_uniform)");
          continue;
        }
        const std::string at = where + "." + name + " = " + yaml_text(args);
        if (!args.IsSequence() || args.size() != 2 || !number(args[0], rk.a) || !number(args[1], rk.b) ||
            !std::isfinite(rk.a) || !std::isfinite(rk.b)) {
          problems.push_back(at + ": must be two finite numbers");
          continue;
        }
        if (rk.distribution == SweepDistribution::uniform && !(rk.a < rk.b)) {
          problems.push_back(at + ": must be [lo, hi] with lo < hi");
          continue;
        }
        if (rk.distribution == SweepDistribution::normal && !(rk.b >= 0)) {
          problems.push_back(at + ": must be [mean, sd] with sd >= 0");
          continue;
        }
        if (rk.distribution == SweepDistribution::log_uniform && !(rk.a > 0 && rk.a < rk.b)) {
          problems.push_back(at + ": must be [lo, hi] with 0 < lo < hi");
          continue;
        }
        if (base_ok) {
          fill_for(key);
          problems_of(where + ": ", spec, with_fills(key + "=" + format_exact(representative(rk))), problems,
                      spec.urdf_dof);
        }
        spec.random.push_back(rk);
      }
    }
  }
  if (spec.random.empty() && spec.runs_per_point != 1) {
    problems.push_back("runs = " + std::to_string(spec.runs_per_point) +
                       ": without a random part every run of a grid point is the same; must be 1");
  }

  // Every grid point, with each random key at the middle of its law, must be a valid scenario.
  if (problems.empty() && !spec.grid.empty()) {
    std::vector<std::string> values;
    for (std::size_t p = 0; p < spec.grid_points(); ++p) {
      values.clear();
      grid_values(spec, p, values);
      for (const auto& rk : spec.random) values.push_back(format_exact(representative(rk)));
      const std::vector<std::string> o = overrides_for(spec, values);
      std::string label = "grid point";
      for (std::size_t k = 0; k < spec.grid.size(); ++k) label += " " + o[k];
      problems_of(label + ": ", spec, o, problems, spec.urdf_dof);
    }
  }
  if (!problems.empty()) throw ScenarioError(problems);

  std::uint64_t h = fnv1a(text);
  h = fnv1a(std::string_view("\0", 1), h);
  h = fnv1a(spec.base_text, h);
  spec.identity = hex(h);
  return spec;
}

}  // namespace visforce
