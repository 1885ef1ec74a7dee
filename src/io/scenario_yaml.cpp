// Scenario files: strict reading of the YAML tree, overrides, and the resolved tree.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <cctype>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

using Problems = std::vector<std::string>;

// The node as the user wrote it, in one line, for messages.
std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

// One map of the file: reads its keys, remembers which were read, and reports the rest as unknown.
class Section {
 public:
  Section(const YAML::Node& node, std::string path, Problems& problems, bool required = true)
      : node_(node), path_(std::move(path)), problems_(problems) {
    if (!node_.IsDefined() || node_.IsNull()) {
      present_ = false;
      if (required) problems_.push_back(path_ + ": missing (required section)");
    } else if (!node_.IsMap()) {
      present_ = false;
      problems_.push_back((path_.empty() ? std::string("(top level)") : path_) + " = " + show(node_) +
                          ": must be a map of keys");
    }
  }

  bool present() const { return present_; }
  const std::string& path() const { return path_; }
  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  bool has(const std::string& key) const { return present_ && node_[key].IsDefined() && !node_[key].IsNull(); }

  YAML::Node get(const std::string& key) {
    read_.insert(key);
    if (!present_) return YAML::Node();
    return node_[key];
  }

  void problem(const std::string& key, const std::string& value, const std::string& rule) {
    problems_.push_back(key_path(key) + " = " + value + ": " + rule);
  }
  void missing(const std::string& key, const std::string& why = "required") {
    problems_.push_back(key_path(key) + ": missing (" + why + ")");
  }

  // Number at `key`; nullopt (with a problem) when present but not a finite number.
  std::optional<double> number(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    return to_number(n, key_path(key));
  }
  double number(const std::string& key, double fallback) { return number(key).value_or(fallback); }
  std::optional<double> required_number(const std::string& key) {
    if (!has(key)) {
      get(key);
      if (present_) missing(key);
      return std::nullopt;
    }
    return number(key);
  }

  std::optional<std::array<double, 2>> pair(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    if (!n.IsSequence() || n.size() != 2) {
      problem(key, show(n), "must be a list of 2 numbers");
      return std::nullopt;
    }
    std::array<double, 2> out{};
    bool ok = true;
    for (std::size_t i = 0; i < 2; ++i) {
      const auto v = to_number(n[i], key_path(key) + "[" + std::to_string(i) + "]");
      if (v) out[i] = *v; else ok = false;
    }
    return ok ? std::optional(out) : std::nullopt;
  }
  std::optional<std::array<double, 2>> required_pair(const std::string& key) {
    if (!has(key)) {
      get(key);
      if (present_) missing(key);
      return std::nullopt;
    }
    return pair(key);
  }

  std::optional<std::string> string(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n.IsDefined() || n.IsNull()) return std::nullopt;
    if (!n.IsScalar()) {
      problem(key, show(n), "must be a string");
      return std::nullopt;
    }
    return n.Scalar();
  }

  // One of `choices`; `fallback` when absent; nullopt (with a problem) when not a choice.
  std::optional<std::string> choice(const std::string& key, std::initializer_list<const char*> choices,
                                    const char* fallback) {
    const auto s = string(key);
    if (!s) return has(key) ? std::nullopt : std::optional<std::string>(fallback);
    for (const char* c : choices) {
      if (*s == c) return s;
    }
    std::string list;
    for (const char* c : choices) list += (list.empty() ? "" : " | ") + std::string(c);
    problem(key, *s, "must be one of " + list);
    return std::nullopt;
  }

  // Keys present in the map that nobody read: typos must never fall back to a default.
  void finish() {
    if (!present_) return;
    std::string expected;
    for (const auto& k : read_) expected += (expected.empty() ? "" : ", ") + k;
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      // yaml-cpp keeps duplicate keys and lookups see only the first: the other would be ignored.
      if (!seen.insert(k).second) {
        problems_.push_back(key_path(k) + ": given more than once (each key may appear only once)");
        continue;
      }
      if (!read_.count(k)) {
        problems_.push_back(key_path(k) + ": unknown key (expected one of: " + expected + ")");
      }
    }
  }

 private:
  std::optional<double> to_number(const YAML::Node& n, const std::string& where) {
    double v = 0;
    // A quoted scalar ("10") is a string in YAML, even when its text reads as a number.
    if (n.IsScalar() && n.Tag() == "!") {
      problems_.push_back(where + " = \"" + n.Scalar() + "\": must be a number, not a quoted string");
      return std::nullopt;
    }
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !parses_as_number(n.Scalar())) {
      problems_.push_back(where + " = " + show(n) + ": must be a number");
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      problems_.push_back(where + " = " + show(n) + ": must be finite");
      return std::nullopt;
    }
    return v;
  }
  // yaml-cpp also reads .nan/.inf spellings; anything else must be a plain decimal number:
  // [+-] (digits [. digits] | . digits) [(e|E) [+-] digits].
  static bool parses_as_number(const std::string& s) {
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

  YAML::Node node_;
  std::string path_;
  Problems& problems_;
  bool present_ = true;
  std::set<std::string> read_;
};

// Rules on values, each adding a problem naming the key and the value.
void require(Section& s, const std::string& key, double v, bool ok, const char* rule) {
  if (!ok) s.problem(key, format_shortest(v), rule);
}
void require_each(Section& s, const std::string& key, const std::array<double, 2>& v,
                  const std::function<bool(double)>& ok, const char* rule) {
  for (int i = 0; i < 2; ++i) {
    if (!ok(v[i])) s.problem(key + "[" + std::to_string(i) + "]", format_shortest(v[i]), rule);
  }
}
const auto positive = [](double v) { return v > 0; };
Vec2 vec(const std::array<double, 2>& a) { return Vec2(a[0], a[1]); }

// --- overrides -------------------------------------------------------------------------------

struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

// One step of a key path: name or name[index], the name an identifier.
std::optional<PathStep> parse_step(const std::string& part) {
  const std::size_t bracket = part.find('[');
  PathStep p{part.substr(0, bracket), std::nullopt};
  const auto ident = [](unsigned char c) { return std::isalnum(c) || c == '_'; };
  if (p.key.empty() || std::isdigit(static_cast<unsigned char>(p.key[0])) ||
      !std::all_of(p.key.begin(), p.key.end(), ident)) {
    return std::nullopt;
  }
  if (bracket == std::string::npos) return p;
  const std::string index = part.substr(bracket + 1);
  if (index.size() < 2 || index.back() != ']' || index.size() > 10) return std::nullopt;
  const std::string number = index.substr(0, index.size() - 1);
  if (!std::all_of(number.begin(), number.end(), [](unsigned char c) { return std::isdigit(c); })) return std::nullopt;
  p.index = std::stoul(number);
  return p;
}

std::optional<std::vector<PathStep>> parse_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    const auto p = parse_step(part);
    if (!p) return std::nullopt;
    steps.push_back(*p);
  }
  if (steps.empty() || path.back() == '.') return std::nullopt;
  return steps;
}

void apply_override(YAML::Node& root, const std::string& assignment, Problems& problems) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    problems.push_back("--set " + assignment + ": must have the form KEY=VALUE");
    return;
  }
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const auto steps = parse_path(key);
  if (!steps) {
    problems.push_back("--set " + key + ": not a key path (e.g. controller.K_p or arm.masses[1])");
    return;
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    problems.push_back("--set " + key + " = " + text + ": not valid YAML (" + e.msg + ")");
    return;
  }
  YAML::Node cur = root;
  for (std::size_t i = 0; i < steps->size(); ++i) {
    const PathStep& st = (*steps)[i];
    const bool last = i + 1 == steps->size();
    if (!cur.IsMap() && !cur.IsNull()) {
      problems.push_back("--set " + key + ": " + st.key + " lies under a value, not a map");
      return;
    }
    if (st.index) {
      YAML::Node seq = cur[st.key];
      if (!seq.IsSequence() || *st.index >= seq.size()) {
        problems.push_back("--set " + key + ": " + st.key + " has no element " + std::to_string(*st.index) +
                           " to set");
        return;
      }
      if (last) {
        seq[*st.index] = value;
        return;
      }
      cur.reset(seq[*st.index]);
    } else {
      if (last) {
        cur[st.key] = value;
        return;
      }
      if (!cur[st.key].IsDefined() || cur[st.key].IsNull()) cur[st.key] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[st.key];
      cur.reset(next);
    }
  }
}

// --- the schema ------------------------------------------------------------------------------

// A whole number in [lo, hi] at `key`, or `fallback` when absent.
int whole_number(Section& s, const std::string& key, int fallback, int lo, int hi) {
  const auto v = s.number(key);
  if (!v) return fallback;
  if (*v != std::floor(*v) || *v < lo || *v > hi) {
    s.problem(key, format_shortest(*v), "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return fallback;
  }
  return static_cast<int>(*v);
}

// A range [lo, hi] with lo <= hi at `key`.
void read_range(Section& s, const std::string& key, std::array<double, 2>& out, bool positive_lo) {
  if (auto v = s.pair(key)) {
    if ((*v)[0] > (*v)[1]) {
      s.problem(key, std::string("[") + format_shortest((*v)[0]) + ", " + format_shortest((*v)[1]) + "]",
                "is empty: must satisfy lo <= hi");
    } else if (positive_lo && !((*v)[0] > 0)) {
      s.problem(key + "[0]", format_shortest((*v)[0]), "must be > 0");
    }
    out = *v;
  }
}

// analysis.region: the joint-space grid of `certify`. The default spans every q1 and the elbow
// branch of q2(0) (q2 in [-pi, 0] or [0, pi]); its singular ends are left out by min_det.
// Returns whether q2 was given: the default needs q(0), which is read later.
bool read_region(Section s, Scenario& sc) {
  JointRegion& r = sc.region;
  r.min_det = sc.simulation.singular_det;
  read_range(s, "q1", r.q1, false);
  const bool q2_given = s.has("q2");
  read_range(s, "q2", r.q2, false);
  if (auto v = s.pair("n")) {
    for (int i = 0; i < 2; ++i) {
      const double n = (*v)[i];
      if (n != std::floor(n) || n < 1 || n > 100000) {
        s.problem("n[" + std::to_string(i) + "]", format_shortest(n), "must be a whole number of points in [1, 100000]");
      } else {
        r.n[i] = static_cast<int>(n);
      }
    }
    if (static_cast<double>(r.n[0]) * r.n[1] > 1e8) s.problem("n", show(s.get("n")), "more than 1e8 points");
  }
  r.min_det = s.number("min_det", r.min_det);
  require(s, "min_det", r.min_det, r.min_det >= 0, "must be >= 0");
  s.finish();
  return q2_given;
}

// analysis.worst_case: the family of disturbances of the lower-bound search.
void read_worst_case(Section s, WorstCaseOptions& o) {
  read_range(s, "frequency_range", o.frequency_range, true);
  o.frequencies = whole_number(s, "frequencies", o.frequencies, 1, 10000);
  o.target_amplitude = s.number("target_amplitude", o.target_amplitude);
  require(s, "target_amplitude", o.target_amplitude, o.target_amplitude > 0, "must be > 0");
  o.force_amplitude = s.number("force_amplitude", o.force_amplitude);
  require(s, "force_amplitude", o.force_amplitude, o.force_amplitude > 0, "must be > 0");
  o.cycles = s.number("cycles", o.cycles);
  require(s, "cycles", o.cycles, o.cycles > 0, "must be > 0");
  o.min_duration = s.number("min_duration", o.min_duration);
  require(s, "min_duration", o.min_duration, o.min_duration > 0, "must be > 0");
  s.finish();
}

Scenario parse(const YAML::Node& root, Problems& problems) {
  Scenario sc;
  Section top(root, "", problems);
  if (!top.present()) return sc;

  if (const auto name = top.string("name")) {
    const auto allowed = [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '.' || c == '-'; };
    if (name->empty() || !std::isalnum(static_cast<unsigned char>((*name)[0])) ||
        !std::all_of(name->begin(), name->end(), allowed)) {
      top.problem("name", *name, "must be letters, digits, '_', '.' or '-' (it names the output folder)");
    }
    sc.name = *name;
  } else if (!top.has("name")) {
    top.missing("name");
  }

  // arm: optional, with the defaults of conventions.md.
  {
    Section s(top.get("arm"), "arm", problems, false);
    ArmParameters& a = sc.plant.arm;
    if (auto v = s.pair("lengths")) { require_each(s, "lengths", *v, positive, "must be > 0"); a.lengths = *v; }
    if (auto v = s.pair("masses")) { require_each(s, "masses", *v, positive, "must be > 0"); a.masses = *v; }
    a.com = {0.5 * a.lengths[0], 0.5 * a.lengths[1]};
    if (auto v = s.pair("com")) {
      for (int i = 0; i < 2; ++i) {
        if (!((*v)[i] >= 0 && (*v)[i] <= a.lengths[i])) {
          s.problem("com[" + std::to_string(i) + "]", format_shortest((*v)[i]), "must lie in [0, lengths[" +
                    std::to_string(i) + "] = " + format_shortest(a.lengths[i]) + "]");
        }
      }
      a.com = *v;
    }
    a.inertia = {a.masses[0] * a.lengths[0] * a.lengths[0] / 12.0, a.masses[1] * a.lengths[1] * a.lengths[1] / 12.0};
    if (auto v = s.pair("inertia")) { require_each(s, "inertia", *v, positive, "must be > 0"); a.inertia = *v; }
    a.gravity = s.number("gravity", 0.0);
    require(s, "gravity", a.gravity, a.gravity >= 0, "must be >= 0 (it acts along -Y_w)");
    s.finish();
  }

  {
    Section s(top.get("camera"), "camera", problems, false);
    CameraParameters& c = sc.plant.camera;
    c.focal_length = s.number("focal_length", 1000.0);
    require(s, "focal_length", c.focal_length, c.focal_length > 0, "must be > 0");
    c.depth = s.number("depth", 0.5);
    require(s, "depth", c.depth, c.depth > 0, "must be > 0");
    if (auto v = s.pair("image_size")) { require_each(s, "image_size", *v, positive, "must be > 0"); c.image_size = *v; }
    s.finish();
  }

  {
    Section s(top.get("wall"), "wall", problems);
    WallParameters& w = sc.plant.wall;
    if (auto v = s.required_pair("stiffness")) {
      require(s, "stiffness[0]", (*v)[0], (*v)[0] > 0, "must be > 0 (k_ex: the force control needs it)");
      require(s, "stiffness[1]", (*v)[1], (*v)[1] >= 0, "must be >= 0");
      w.stiffness = vec(*v);
    }
    if (auto v = s.required_pair("rest_point")) w.rest_point = vec(*v);
    if (auto c = s.choice("contact", {"bilateral", "unilateral"}, "bilateral")) {
      w.contact = *c == "unilateral" ? ContactModel::unilateral : ContactModel::bilateral;
    }
    s.finish();
  }

  // simulation comes before target and disturbance: their default intervals span the duration.
  {
    Section s(top.get("simulation"), "simulation", problems);
    SimulationOptions& o = sc.simulation;
    if (auto v = s.required_number("duration")) {
      require(s, "duration", *v, *v > 0, "must be > 0");
      o.duration = *v;
    }
    o.output_rate = s.number("output_rate", 1000.0);
    require(s, "output_rate", o.output_rate, o.output_rate > 0, "must be > 0");
    if (o.duration > 0 && o.output_rate > 0 && o.duration * o.output_rate > 1e8) {
      s.problem("output_rate", format_shortest(o.output_rate), "gives more than 1e8 samples over the duration");
    }
    if (auto c = s.choice("integrator", {"dopri5", "rk4"}, "dopri5")) {
      o.integrator = *c == "rk4" ? Integrator::rk4 : Integrator::dopri5;
    }
    o.rtol = s.number("rtol", 1e-9);
    require(s, "rtol", o.rtol, o.rtol > 0 && o.rtol < 1, "must be in (0, 1)");
    o.atol = s.number("atol", 1e-12);
    require(s, "atol", o.atol, o.atol > 0, "must be > 0");
    o.step = s.number("step", 1e-4);
    require(s, "step", o.step, o.step > 0, "must be > 0");
    if (o.integrator == Integrator::rk4 && o.step > 0 && o.duration > 0 && o.duration / o.step > 1e9) {
      s.problem("step", format_shortest(o.step), "needs more than 1e9 steps over the duration");
    }
    if (auto c = s.choice("plant", {"analytic", "mujoco"}, "analytic")) {
      sc.plant_kind = *c == "mujoco" ? SimulationPlant::mujoco : SimulationPlant::analytic;
    }
    MujocoOptions& mj = sc.mujoco;
    mj.timestep = s.number("mujoco_timestep", mj.timestep);
    require(s, "mujoco_timestep", mj.timestep, mj.timestep > 0 && mj.timestep <= 0.01, "must be in (0, 0.01] s");
    if (mj.timestep > 0 && o.duration > 0 && o.duration / mj.timestep > 1e9) {
      s.problem("mujoco_timestep", format_shortest(mj.timestep), "needs more than 1e9 steps over the duration");
    }
    if (auto c = s.choice("mujoco_integrator", {"euler", "rk4"}, "euler")) {
      mj.integrator = *c == "rk4" ? MujocoIntegrator::rk4 : MujocoIntegrator::euler;
    }
    // MuJoCo's frictionless contact pushes along the wall's normal only: it has no tangential spring.
    if (sc.plant_kind == SimulationPlant::mujoco && sc.plant.wall.stiffness[1] != 0.0) {
      s.problem("plant", "mujoco",
                "needs wall.stiffness[1] = 0 (is " + format_shortest(sc.plant.wall.stiffness[1]) +
                    "): MuJoCo's frictionless contact has no tangential stiffness k_ey");
    }
    s.finish();
  }
  const double T = sc.simulation.duration;
  auto read_interval = [&](Section& s, std::array<double, 2>& out) {
    out = {0.0, T};
    if (auto v = s.pair("interval")) {
      const bool ok = (*v)[0] >= 0 && (*v)[1] > (*v)[0];
      if (!ok) s.problem("interval", std::string("[") + format_shortest((*v)[0]) + ", " + format_shortest((*v)[1]) + "]",
                         "must satisfy 0 <= t0 < t1");
      out = *v;
    }
  };

  {
    Section s(top.get("target"), "target", problems);
    TargetMotion& m = sc.plant.target;
    const auto kind = s.choice("motion", {"static", "line", "sine"}, "static");
    if (auto v = s.required_pair("position")) m.position = vec(*v);
    const std::string k = kind.value_or("");
    m.kind = k == "line" ? TargetMotionKind::line : k == "sine" ? TargetMotionKind::sine : TargetMotionKind::static_target;
    auto only_for = [&](const char* key, const char* motion) {
      if (!s.has(key)) return;
      const YAML::Node n = s.get(key);  // read: a known key, never reported as unknown
      if (k != motion && kind) s.problem(key, show(n), std::string("only allowed with motion: ") + motion);
    };
    if (k == "line") {
      if (auto v = s.required_pair("velocity")) m.velocity = vec(*v);
      read_interval(s, m.interval);
    } else {
      only_for("velocity", "line");
      only_for("interval", "line");
    }
    if (k == "sine") {
      if (auto v = s.required_pair("amplitude")) m.amplitude = vec(*v);
      if (auto v = s.required_number("frequency")) {
        require(s, "frequency", *v, *v > 0, "must be > 0");
        m.frequency = *v;
      }
    } else {
      only_for("amplitude", "sine");
      only_for("frequency", "sine");
    }
    s.finish();
  }

  {
    Section s(top.get("disturbance"), "disturbance", problems, false);
    if (s.present()) {
      sc.has_disturbance = true;
      if (auto v = s.required_pair("force")) sc.plant.disturbance.force = vec(*v);
      read_interval(s, sc.plant.disturbance.interval);
      sc.plant.disturbance.frequency = s.number("frequency", 0.0);
      require(s, "frequency", sc.plant.disturbance.frequency, sc.plant.disturbance.frequency >= 0,
              "must be >= 0 (0: a constant force)");
    }
    s.finish();
  }

  {
    Section s(top.get("controller"), "controller", problems);
    ControllerParameters& c = sc.controller;
    if (auto v = s.required_number("desired_force")) c.desired_force = *v;
    c.desired_image = s.number("desired_image", 0.0);
    const char* gains[] = {"K_xi", "K_p", "K_Fc"};
    Vec2* targets[] = {&c.K_xi, &c.K_p, &c.K_Fc};
    for (int i = 0; i < 3; ++i) {
      if (auto v = s.required_pair(gains[i])) {
        require_each(s, gains[i], *v, positive, "must be > 0");
        *targets[i] = vec(*v);
      }
    }
    if (auto t = s.choice("target_velocity", {"known", "unknown"}, "known")) {
      c.target_velocity = *t == "unknown" ? TargetVelocity::unknown : TargetVelocity::known;
    }
    s.finish();
  }

  bool region_q2_given = false;
  {
    Section s(top.get("analysis"), "analysis", problems, false);
    if (auto v = s.pair("eps_xi")) { require_each(s, "eps_xi", *v, positive, "must be > 0"); sc.weights.eps_xi = vec(*v); }
    if (auto v = s.pair("eps_s")) { require_each(s, "eps_s", *v, positive, "must be > 0"); sc.weights.eps_s = vec(*v); }
    if (auto v = s.number("gamma")) {
      require(s, "gamma", *v, *v > 0, "must be > 0");
      sc.gamma = *v;
    }
    sc.simulation.singular_det = s.number("singular_det", 1e-3);
    require(s, "singular_det", sc.simulation.singular_det, sc.simulation.singular_det >= 0, "must be >= 0");
    region_q2_given = read_region(Section(s.get("region"), s.key_path("region"), problems, false), sc);
    read_worst_case(Section(s.get("worst_case"), s.key_path("worst_case"), problems, false), sc.worst_case);
    s.finish();
  }

  {
    Section s(top.get("initial"), "initial", problems);
    if (auto v = s.required_pair("q")) {
      sc.q0 = vec(*v);
      const ArmParameters& a = sc.plant.arm;
      const double det = a.lengths[0] * a.lengths[1] * std::sin(sc.q0[1]);
      if (std::abs(det) < sc.simulation.singular_det) {
        s.problem("q", std::string("[") + format_shortest((*v)[0]) + ", " + format_shortest((*v)[1]) + "]",
                  "J_p is singular there (|det J_p| = l1 l2 |sin q2| = " + format_shortest(std::abs(det)) + " m^2 < " +
                      format_shortest(sc.simulation.singular_det) +
                      "): Assumption 1 needs q2 away from 0 and pi, the arm must not start stretched or folded");
      }
    }
    if (auto v = s.pair("dq")) sc.dq0 = vec(*v);
    s.finish();
  }
  top.finish();
  if (!region_q2_given) {
    sc.region.q2 = sc.q0[1] >= 0 ? std::array<double, 2>{0.0, 3.141592653589793}
                                 : std::array<double, 2>{-3.141592653589793, 0.0};
  }

  // The controller's own model starts as a copy of the plant's.
  sc.controller.arm = sc.plant.arm;
  sc.controller.k_ex = sc.plant.wall.stiffness[0];
  sc.controller.camera = sc.plant.camera;
  sc.controller.target = sc.plant.target;
  return sc;
}

Scenario load(const std::function<YAML::Node()>& read, const std::vector<std::string>& overrides) {
  Problems problems;
  YAML::Node root;
  try {
    root = read();
  } catch (const YAML::Exception& e) {
    throw ScenarioError({"not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")"});
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : overrides) apply_override(root, o, problems);
  if (!problems.empty()) throw ScenarioError(problems);
  Scenario sc = parse(root, problems);
  if (!problems.empty()) throw ScenarioError(problems);
  return sc;
}

// --- the resolved tree in YAML ---------------------------------------------------------------

void emit(YAML::Emitter& e, const nlohmann::ordered_json& j) {
  if (j.is_object()) {
    e << YAML::BeginMap;
    for (const auto& [k, v] : j.items()) {
      e << YAML::Key << k << YAML::Value;
      emit(e, v);
    }
    e << YAML::EndMap;
  } else if (j.is_array()) {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : j) emit(e, v);
    e << YAML::EndSeq;
  } else if (j.is_number_float()) {
    e << format_shortest(j.get<double>());
  } else if (j.is_number()) {
    e << j.dump();
  } else if (j.is_string()) {
    e << j.get<std::string>();
  } else if (j.is_boolean()) {
    e << (j.get<bool>() ? "true" : "false");
  } else {
    e << YAML::Null;
  }
}

}  // namespace

ScenarioError::ScenarioError(std::vector<std::string> problems)
    : std::runtime_error(problems.empty() ? "invalid scenario" : problems.front()), problems_(std::move(problems)) {}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw ScenarioError({path + ": cannot be read (no such file, or no permission)"});
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  return load([&] { return YAML::Load(text); }, overrides);
}

Scenario load_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides) {
  return load([&] { return YAML::Load(yaml); }, overrides);
}

std::string scenario_to_yaml(const Scenario& sc) {
  YAML::Emitter e;
  emit(e, scenario_to_json(sc));
  return std::string(e.c_str()) + "\n";
}

}  // namespace visforce
