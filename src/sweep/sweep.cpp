#include "visforce/sweep/sweep.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "visforce/analysis/certify.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace fs = std::filesystem;
namespace {

using Problems = std::vector<std::string>;

// --- text ------------------------------------------------------------------------------------

std::string number17(double v) {
  std::string s;
  append_exact(s, v);
  return s;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be read (no such file, or no permission)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180); line breaks
// become spaces so that every row is one line.
void append_field(std::string& out, std::string_view v) {
  const bool quote = v.find_first_of(",\"\n\r") != std::string_view::npos;
  if (!quote) {
    out.append(v);
    return;
  }
  out += '"';
  for (char c : v) {
    if (c == '"') {
      out += "\"\"";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += '"';
}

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

// The value a random key takes while the grid points are validated: the middle of its law.
double representative(const SweepRandomKey& k) {
  switch (k.distribution) {
    case SweepDistribution::uniform:
      return 0.5 * (k.a + k.b);
    case SweepDistribution::normal:
      return k.a;
    case SweepDistribution::log_uniform:
      return std::sqrt(k.a * k.b);
  }
  return k.a;
}

// --- the sweep file --------------------------------------------------------------------------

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

std::vector<std::string> overrides_for(const SweepSpec& spec, const std::vector<std::string>& values) {
  std::vector<std::string> o = spec.fills;
  std::size_t i = 0;
  for (const auto& g : spec.grid) o.push_back(g.key + "=" + values[i++]);
  for (const auto& r : spec.random) o.push_back(r.key + "=" + values[i++]);
  return o;
}

// The grid values of grid point p, the last key fastest.
void grid_values(const SweepSpec& spec, std::size_t point, std::vector<std::string>& out) {
  std::vector<std::size_t> digits(spec.grid.size());
  for (std::size_t k = spec.grid.size(); k-- > 0;) {
    const std::size_t n = spec.grid[k].values.size();
    digits[k] = point % n;
    point /= n;
  }
  for (std::size_t k = 0; k < spec.grid.size(); ++k) out.push_back(spec.grid[k].values[digits[k]]);
}

void problems_of(const std::string& prefix, const std::string& base_text, const std::vector<std::string>& overrides,
                 Problems& problems) {
  try {
    (void)load_scenario_text(base_text, overrides);
  } catch (const ScenarioError& e) {
    for (const auto& p : e.problems()) problems.push_back(prefix + p);
  } catch (const std::exception& e) {
    problems.push_back(prefix + e.what());
  }
}

// The scalar fields of summary.json that a row holds, as paths into it.
const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> names = {
      "final.t",        "final.q[0]",      "final.q[1]",         "final.s[0]",      "final.s[1]",
      "final.xi[0]",    "final.xi[1]",     "max_abs_dq",         "max_abs_tau",     "min_abs_det_J",
      "min_Fx",         "V_initial",       "V_final",            "V_max_increase",  "supply_integral",
      "passivity_residual", "z_energy",    "w_energy",           "empirical_l2_gain", "samples",
      "steps",          "rhs_evaluations", "events"};
  return names;
}

// The certificate's scalars, for each loop.
const std::vector<std::string>& certificate_fields() {
  static const std::vector<std::string> names = {
      "run_status",           "K_min_eig",          "empirical_l2_gain",  "z_energy",
      "w_energy",             "V_initial",          "trajectory_gamma_min", "trajectory_P_min_eig",
      "region_gamma_min",     "region_P_min_eig",   "region_min_abs_det_J", "region_points_not_certifiable"};
  return names;
}

void append_json_scalar(std::string& out, const nlohmann::ordered_json& v) {
  if (v.is_null()) return;
  if (v.is_number_float()) {
    append_exact(out, v.get<double>());
  } else if (v.is_number()) {
    out += v.dump();
  } else if (v.is_boolean()) {
    out += v.get<bool>() ? "true" : "false";
  } else if (v.is_string()) {
    append_field(out, v.get<std::string>());
  }
}

void append_optional(std::string& out, const std::optional<double>& v) {
  if (v) append_exact(out, *v);
}

void append_certificate(std::string& out, const LoopCertificate& c) {
  out += ',';
  out += to_string(c.run_status);
  out += ',';
  append_exact(out, c.K_min_eig);
  out += ',';
  append_optional(out, c.empirical_l2_gain);
  out += ',';
  append_exact(out, c.z_energy);
  out += ',';
  append_exact(out, c.w_energy);
  out += ',';
  append_exact(out, c.V_initial);
  out += ',';
  append_optional(out, c.trajectory.gamma_min());
  out += ',';
  append_optional(out, c.trajectory.P_min_eig);
  out += ',';
  append_optional(out, c.region.gamma_min());
  out += ',';
  append_optional(out, c.region.P_min_eig);
  out += ',';
  append_exact(out, c.region.min_abs_det_J);
  out += ',';
  out += std::to_string(c.region.not_certifiable);
}

std::size_t result_columns(const SweepSpec& spec) {
  return summary_columns().size() + (spec.certify ? 2 * certificate_fields().size() : 0);
}

// --- the journal -----------------------------------------------------------------------------

std::string journal_header(const SweepSpec& spec, const SweepShard& shard) {
  return "# visforce sweep journal " + spec.identity + " shard " + std::to_string(shard.index) + "/" +
         std::to_string(shard.count) + " runs " + std::to_string(spec.run_count()) + "\n";
}

std::string csv_header(const SweepSpec& spec) {
  std::string h;
  for (const auto& c : sweep_columns(spec)) {
    if (!h.empty()) h += ',';
    append_field(h, c);
  }
  return h + "\n";
}

// The index at the start of a row, or false when the line is not a row.
bool row_index(std::string_view line, std::size_t& index) {
  const auto comma = line.find(',');
  if (comma == std::string_view::npos || comma == 0) return false;
  const auto [p, ec] = std::from_chars(line.data(), line.data() + comma, index);
  return ec == std::errc() && p == line.data() + comma;
}

void write_all(int fd, std::string_view s, const fs::path& path) {
  while (!s.empty()) {
    const ssize_t n = ::write(fd, s.data(), s.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write " + path.string());
    }
    s.remove_prefix(static_cast<std::size_t>(n));
  }
}

// Opens (creating or checking) DIR/sweep.journal, reads back the finished rows of this shard and
// drops a partly written last line. Returns the descriptor, open for appending.
int open_journal(const fs::path& path, const std::string& header, const SweepSpec& spec, const SweepShard& shard,
                 std::map<std::size_t, std::string>& done) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path.string());
  std::string text;
  {
    char buf[1 << 16];
    ssize_t n;
    while ((n = ::pread(fd, buf, sizeof buf, static_cast<off_t>(text.size()))) > 0) text.append(buf, n);
    if (n < 0) throw std::runtime_error("cannot read " + path.string());
  }
  if (text.empty()) {
    write_all(fd, header, path);
    return fd;
  }
  if (text.compare(0, header.size(), header) != 0) {
    ::close(fd);
    throw std::invalid_argument(path.string() +
                                " belongs to another sweep (a different sweep file, base scenario or shard): "
                                "remove the folder or choose another --out");
  }
  std::size_t pos = header.size(), complete = header.size();
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a row cut short by a kill: run it again
    const std::string_view line(text.data() + pos, nl - pos);
    std::size_t index = 0;
    if (row_index(line, index) && index < spec.run_count() && shard.contains(index)) {
      done.emplace(index, std::string(line) + "\n");
    }
    pos = nl + 1;
    complete = pos;
  }
  if (complete < text.size() && ::ftruncate(fd, static_cast<off_t>(complete)) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot truncate " + path.string());
  }
  return fd;
}

nlohmann::ordered_json sweep_meta(const SweepSpec& spec, const SweepShard& shard, std::size_t rows) {
  return {{"identity", spec.identity},
          {"sweep", spec.file.string()},
          {"base", spec.base.string()},
          {"runs", spec.run_count()},
          {"shard", {shard.index, shard.count}},
          {"rows", rows},
          {"columns", sweep_columns(spec)}};
}

}  // namespace

// --- SweepSpec -------------------------------------------------------------------------------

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
    const std::string k = kv.first.as<std::string>();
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
    if (base_ok) {
      const std::size_t before = problems.size();
      problems_of("base " + spec.base.string() + ": ", spec.base_text, {}, problems);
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
    nlohmann::ordered_json resolved = scenario_to_json(load_scenario_text(spec.base_text));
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
        const std::string key = kv.first.as<std::string>();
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
            problems_of("grid." + key + "[" + std::to_string(i) + "] = " + gk.values.back() + ": ", spec.base_text,
                        with_fills(key + "=" + gk.values.back()), problems);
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
        const std::string key = kv.first.as<std::string>();
        const std::string where = "random." + key;
        if (!keys.insert(key).second) problems.push_back(where + ": varied twice (in grid and random, or twice)");
        const YAML::Node d = kv.second;
        if (!d.IsMap() || d.size() != 1) {
          problems.push_back(where + " = " + yaml_text(d) +
                             ": must be one of {uniform: [lo, hi]}, {normal: [mean, sd]}, {log_uniform: [lo, hi]}");
          continue;
        }
        const std::string name = d.begin()->first.as<std::string>();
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
          problems_of(where + ": ", spec.base_text, with_fills(key + "=" + number17(representative(rk))), problems);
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
      for (const auto& rk : spec.random) values.push_back(number17(representative(rk)));
      const std::vector<std::string> o = overrides_for(spec, values);
      std::string label = "grid point";
      for (std::size_t k = 0; k < spec.grid.size(); ++k) label += " " + o[k];
      problems_of(label + ": ", spec.base_text, o, problems);
    }
  }
  if (!problems.empty()) throw ScenarioError(problems);

  std::uint64_t h = fnv1a(text);
  h = fnv1a(std::string_view("\0", 1), h);
  h = fnv1a(spec.base_text, h);
  spec.identity = hex(h);
  return spec;
}

// --- draws -----------------------------------------------------------------------------------

namespace {
std::mt19937_64 seeded(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return std::mt19937_64(seq);
}
}  // namespace

SweepRandom::SweepRandom(std::uint64_t seed, std::uint64_t index) : generator_(seeded(seed, index)) {}

double SweepRandom::uniform01() {
  // The top 53 bits: every double in [0, 1) on the grid 2^-53, equally likely.
  return static_cast<double>(generator_() >> 11) * 0x1p-53;
}

double SweepRandom::draw(SweepDistribution d, double a, double b) {
  switch (d) {
    case SweepDistribution::uniform:
      return a + (b - a) * uniform01();
    case SweepDistribution::normal: {
      // Box–Muller from two uniforms; u1 in (0, 1] so that the logarithm is finite.
      const double u1 = 1.0 - uniform01(), u2 = uniform01();
      return a + b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    case SweepDistribution::log_uniform: {
      const double la = std::log(a), lb = std::log(b);
      return std::exp(la + (lb - la) * uniform01());
    }
  }
  return a;
}

std::vector<std::string> sweep_run_values(const SweepSpec& spec, std::size_t index) {
  std::vector<std::string> values;
  values.reserve(spec.grid.size() + spec.random.size());
  grid_values(spec, index / spec.runs_per_point, values);
  SweepRandom rng(spec.seed, index);
  for (const auto& rk : spec.random) values.push_back(number17(rng.draw(rk.distribution, rk.a, rk.b)));
  return values;
}

std::vector<std::string> sweep_columns(const SweepSpec& spec) {
  std::vector<std::string> c = {"index"};
  for (const auto& g : spec.grid) c.push_back(g.key);
  for (const auto& r : spec.random) c.push_back(r.key);
  c.push_back("status");
  for (const auto& s : summary_columns()) c.push_back(s);
  if (spec.certify) {
    for (const char* loop : {"known", "unknown"}) {
      for (const auto& f : certificate_fields()) c.push_back(std::string("certificate.") + loop + "." + f);
    }
  }
  c.push_back("message");
  return c;
}

std::string sweep_row(const SweepSpec& spec, std::size_t index) {
  std::string row = std::to_string(index);
  const std::vector<std::string> values = sweep_run_values(spec, index);
  for (const auto& v : values) {
    row += ',';
    append_field(row, v);
  }
  std::string status, message, results;
  try {
    const Scenario sc = load_scenario_text(spec.base_text, overrides_for(spec, values));
    const ClosedLoop loop = make_closed_loop(sc);
    const SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
    const nlohmann::ordered_json j = run_summary(sc, loop, r);
    status = to_string(r.status);
    const auto& fin = j["final"];
    const nlohmann::ordered_json finals[] = {fin["t"], fin["q"][0], fin["q"][1], fin["s"][0],
                                              fin["s"][1], fin["xi"][0], fin["xi"][1]};
    for (const auto& v : finals) {
      results += ',';
      append_json_scalar(results, v);
    }
    for (std::size_t k = std::size(finals); k + 1 < summary_columns().size(); ++k) {
      results += ',';
      append_json_scalar(results, j[summary_columns()[k]]);
    }
    results += ',';
    results += std::to_string(r.events.size());
    for (const Event& e : r.events) {
      if (!message.empty()) message += "; ";
      message += "t = " + number17(e.t) + " s: " + to_string(e.kind) + ": " + e.detail;
    }
    if (spec.certify) {
      const Certificate c = certify(sc, false);
      append_certificate(results, c.known);
      append_certificate(results, c.unknown);
    }
  } catch (const ScenarioError& e) {
    status = "invalid";
    results.clear();
    for (const auto& p : e.problems()) message += (message.empty() ? "" : "; ") + p;
  } catch (const std::exception& e) {
    status = "error";
    results.clear();
    message = e.what();
  }
  row += ',';
  row += status;
  if (results.empty()) results = std::string(result_columns(spec), ',');
  row += results;
  row += ',';
  append_field(row, message);
  row += '\n';
  return row;
}

SweepShard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  SweepShard s;
  auto parse = [](std::string_view v, std::size_t& out) {
    const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    return !v.empty() && ec == std::errc() && p == v.data() + v.size();
  };
  if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), s.index) ||
      !parse(std::string_view(text).substr(slash + 1), s.count) || s.count < 1 || s.index < 1 || s.index > s.count) {
    throw std::invalid_argument("--shard " + text + ": must be I/N with 1 <= I <= N, e.g. 2/3");
  }
  return s;
}

// --- running ---------------------------------------------------------------------------------

SweepProgress run_sweep(const SweepSpec& spec, const SweepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(o.out);
  const fs::path journal = o.out / "sweep.journal";
  std::map<std::size_t, std::string> done;
  const int fd = open_journal(journal, journal_header(spec, o.shard), spec, o.shard, done);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};

  std::vector<std::size_t> pending;
  std::size_t total = 0;
  for (std::size_t i = 0; i < spec.run_count(); ++i) {
    if (!o.shard.contains(i)) continue;
    ++total;
    if (!done.count(i)) pending.push_back(i);
  }
  SweepProgress progress{done.size(), total, done.size(), 0.0};
  std::vector<std::string> rows(pending.size());
  std::mutex mutex;
  std::exception_ptr failure;
  auto last_sync = start;

  auto body = [&](std::size_t k) {
    rows[k] = sweep_row(spec, pending[k]);
    const std::lock_guard lock(mutex);
    if (failure) return;
    try {
      // One write per row into a file opened for appending: a kill leaves at most the last row
      // cut short, which the next start drops and runs again.
      write_all(fd, rows[k], journal);
      const auto now = std::chrono::steady_clock::now();
      if (now - last_sync > std::chrono::seconds(2)) {
        ::fdatasync(fd);
        last_sync = now;
      }
      ++progress.done;
      progress.elapsed = std::chrono::duration<double>(now - start).count();
      if (o.progress) o.progress(progress);
    } catch (...) {
      failure = std::current_exception();
    }
  };
  const int threads = o.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(o.threads);
  // --threads N means N, also above the core count (the default pool has one thread per core).
  std::optional<tbb::global_control> limit;
  if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, o.threads);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pending.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) body(k);
                      },
                      tbb::simple_partitioner());
  });
  if (failure) std::rethrow_exception(failure);
  ::fdatasync(fd);

  for (std::size_t k = 0; k < pending.size(); ++k) done.emplace(pending[k], std::move(rows[k]));
  std::string csv = csv_header(spec);
  for (const auto& [index, row] : done) csv += row;
  write_file_atomically(o.out / "sweep.csv", csv);
  write_file_atomically(o.out / "sweep.json", sweep_meta(spec, o.shard, done.size()).dump(2) + "\n");
  progress.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return progress;
}

// --- merging ---------------------------------------------------------------------------------

void merge_sweeps(const std::vector<fs::path>& dirs, const fs::path& out) {
  if (dirs.empty()) throw std::invalid_argument("sweep-merge: give the folders of the shards");
  std::map<std::size_t, std::string> rows;
  std::map<std::size_t, fs::path> shards;
  nlohmann::ordered_json first;
  std::string header;
  for (const fs::path& dir : dirs) {
    nlohmann::ordered_json meta;
    try {
      meta = nlohmann::ordered_json::parse(read_text(dir / "sweep.json"));
    } catch (const std::exception& e) {
      throw std::invalid_argument(dir.string() + ": not a finished sweep (no readable sweep.json): " + e.what());
    }
    if (first.is_null()) first = meta;
    if (meta.value("identity", "") != first.value("identity", "") || meta["runs"] != first["runs"] ||
        meta["shard"][1] != first["shard"][1] || meta["columns"] != first["columns"]) {
      throw std::invalid_argument(dir.string() + ": a shard of another sweep than " + dirs.front().string());
    }
    const std::size_t index = meta["shard"][0].get<std::size_t>();
    if (!shards.emplace(index, dir).second) {
      throw std::invalid_argument(dir.string() + ": shard " + std::to_string(index) + " given twice (also " +
                                  shards[index].string() + ")");
    }
    const std::string csv = read_text(dir / "sweep.csv");
    const auto nl = csv.find('\n');
    if (nl == std::string::npos) throw std::invalid_argument((dir / "sweep.csv").string() + ": no header");
    const std::string h = csv.substr(0, nl + 1);
    if (header.empty()) header = h;
    if (h != header) throw std::invalid_argument((dir / "sweep.csv").string() + ": its columns differ");
    std::size_t pos = nl + 1, count = 0;
    while (pos < csv.size()) {
      const auto e = csv.find('\n', pos);
      if (e == std::string::npos) throw std::invalid_argument((dir / "sweep.csv").string() + ": a row is cut short");
      const std::string_view line(csv.data() + pos, e - pos);
      std::size_t run = 0;
      if (!row_index(line, run)) throw std::invalid_argument((dir / "sweep.csv").string() + ": a row has no index");
      if (!rows.emplace(run, std::string(line) + "\n").second) {
        throw std::invalid_argument((dir / "sweep.csv").string() + ": run " + std::to_string(run) + " appears twice");
      }
      ++count;
      pos = e + 1;
    }
    if (count != meta["rows"].get<std::size_t>()) {
      throw std::invalid_argument((dir / "sweep.csv").string() + ": does not match its sweep.json");
    }
  }
  const std::size_t n = first["shard"][1].get<std::size_t>(), runs = first["runs"].get<std::size_t>();
  for (std::size_t i = 1; i <= n; ++i) {
    if (!shards.count(i)) {
      throw std::invalid_argument("sweep-merge: shard " + std::to_string(i) + "/" + std::to_string(n) + " is missing");
    }
  }
  if (rows.size() != runs) {
    throw std::invalid_argument("sweep-merge: the shards hold " + std::to_string(rows.size()) + " of " +
                                std::to_string(runs) + " runs");
  }
  std::string csv = header;
  for (const auto& [index, row] : rows) csv += row;
  fs::create_directories(out);
  write_file_atomically(out / "sweep.csv", csv);
  nlohmann::ordered_json meta = first;
  meta["shard"] = {1, 1};
  meta["rows"] = rows.size();
  write_file_atomically(out / "sweep.json", meta.dump(2) + "\n");
}

}  // namespace visforce
