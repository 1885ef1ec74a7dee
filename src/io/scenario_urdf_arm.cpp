// arm: {urdf: ...}: a planar arm from URDF (the chain layer), and the keys that then have one entry
// per joint (controller.K_xi, K_p, initial.q, dq, analysis.eps_xi).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "io/scenario_sections.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/planar_chain.hpp"
#include "visforce/robot/robot_model.hpp"
#endif

namespace visforce::scenario_io {
namespace {

#if VISFORCE_HAS_URDF
// The key of arm a RobotModel message is about: "<file>: tip link 'x' is not in the URDF ..." names tip.
std::string key_of(const std::string& message) {
  for (const char* key : {"base", "tip", "tool", "camera"}) {
    if (message.find(": " + std::string(key) + " link '") != std::string::npos) return key;
  }
  if (message.find(": camera frame ") != std::string::npos) return "camera";
  return "urdf";
}
#endif

}  // namespace

std::optional<RobotDescription> read_robot_description(Section& s, const std::filesystem::path& urdf,
                                                       const std::optional<std::filesystem::path>& directory,
                                                       const Eigen::Vector3d& down, const char* down_rule) {
  const std::size_t before = s.problems().size();
  RobotDescription r;
  // A relative path is the scenario file's folder's (the current folder's for a scenario text).
  std::filesystem::path path = urdf;
  if (path.is_relative()) path = directory.value_or(std::filesystem::current_path()) / path;
  r.urdf = std::filesystem::absolute(path).lexically_normal();
  const auto link = [&](const char* key, bool required) {
    const auto v = s.string(key, Default::text(required ? "required with urdf" : "the tip"));
    if (!v && required && !s.has(key)) s.missing(key, "required with arm.urdf");
    return v.value_or("");
  };
  r.base = link("base", true);
  r.tip = link("tip", true);
  r.tool = link("tool", false);
  r.camera = link("camera", false);
  // gravity: its magnitude along `down`, or the vector in Σ_w.
  if (s.has("gravity") && s.get("gravity").IsSequence()) {
    if (auto g = s.list("gravity", 3, Default::text("0"))) r.gravity = Eigen::Vector3d((*g)[0], (*g)[1], (*g)[2]);
  } else {
    // 0.0 - g: +0 for no gravity, never -0.
    const double g = s.number("gravity", 0.0, {{kNonNegative.ok, down_rule}});
    for (int i = 0; i < 3; ++i) r.gravity[i] = down[i] == 0 ? 0.0 : (down[i] < 0 ? 0.0 - g : g);
  }
  if (s.problems().size() != before) return std::nullopt;
  return r;
}

void report_urdf_problem(Section& s, const RobotDescription& r, const std::invalid_argument& e) {
  // The model's message starts with the file, which the key's value shows already.
  std::string what = e.what();
#if VISFORCE_HAS_URDF
  const std::string file = r.urdf.string() + ": ";
  if (what.rfind(file, 0) == 0) what = what.substr(file.size());
  const std::string key = key_of(e.what());
#else
  const std::string key = "urdf";
#endif
  s.problem(key, key == "urdf" || !s.has(key) ? r.urdf.string() : s.get(key).as<std::string>(), what);
}

void read_urdf_arm(Section& s, Scenario& sc, const std::filesystem::path& urdf,
                   const std::optional<std::filesystem::path>& directory) {
  for (const char* key : {"lengths", "masses", "com", "inertia"}) {
    if (s.has(key)) s.problem(key, show(s.get(key)), "not with arm.urdf: the URDF gives the arm's links and inertia");
  }
  const std::size_t before = s.problems().size();
  UrdfArm u;
  const auto robot = read_robot_description(s, urdf, directory, Eigen::Vector3d(0, -1, 0),
                                            "must be >= 0 (it acts along -Y_w)");
  if (!robot || s.problems().size() != before) return;
  u.robot = *robot;
#if VISFORCE_HAS_URDF
  try {
    const PlanarChain chain(RobotModel::from_urdf(u.robot));
    u.dof = chain.dof();
    u.region_lower.resize(u.dof);
    u.region_upper.resize(u.dof);
    for (int i = 0; i < u.dof; ++i) {
      const JointLimits& l = chain.model().limits()[static_cast<std::size_t>(i)];
      u.region_lower[i] = std::isfinite(l.lower) ? l.lower : -M_PI;
      u.region_upper[i] = std::isfinite(l.upper) ? l.upper : M_PI;
    }
    // The names the model resolved (an unnamed frame is the tip's).
    u.robot = chain.model().description();
  } catch (const std::invalid_argument& e) {
    report_urdf_problem(s, u.robot, e);
    return;
  }
#else
  s.problem("urdf", u.robot.urdf.string(),
            "this visforce was built without the robot layer (CMake's VISFORCE_WITH_URDF=ON builds it)");
  return;
#endif
  sc.urdf_arm = std::move(u);
}

std::optional<Eigen::VectorXd> joint_list(Section& s, const std::string& key, const UrdfArm& arm, bool required,
                                          std::initializer_list<Rule> rules, bool allow_infinity) {
  const auto v = s.list(key, static_cast<std::size_t>(arm.dof), Default::text("one per joint of arm.urdf"), rules,
                        allow_infinity);
  if (!v && required && !s.has(key)) s.missing(key, "required: one entry per joint of arm.urdf");
  if (!v) return std::nullopt;
  return Eigen::Map<const Eigen::VectorXd>(v->data(), static_cast<Eigen::Index>(v->size()));
}

void read_urdf_initial(Section& s, Scenario& sc) {
  UrdfArm& u = *sc.urdf_arm;
  u.dq0 = Eigen::VectorXd::Zero(u.dof);
  if (auto v = joint_list(s, "dq", u, false)) u.dq0 = *v;
  const auto q = joint_list(s, "q", u, true);
  if (!q) return;
  u.q0 = *q;
#if VISFORCE_HAS_URDF
  // Assumption 1 on a chain: J_y of full row rank, measured by √det(J_y J_yᵀ) (|det J_p| on two joints).
  const PlanarChain chain(RobotModel::from_urdf(u.robot));
  PlanarChainData d = chain.make_data();
  chain.kinematics(u.q0, d);
  const double m = std::sqrt(std::max(0.0, (d.J_y * d.J_y.transpose()).determinant()));
  if (m < sc.simulation.singular_det) {
    s.problem("q", show(s.get("q")),
              "the task Jacobian J_y is singular there (sqrt det(J_y J_y^T) = " + format_shortest(m) + " m^2 < " +
                  format_shortest(sc.simulation.singular_det) + "): Assumption 1 needs J_y of full rank");
  }
#endif
}

void read_urdf_torque_limit(Section& s, Scenario& sc) {
  UrdfArm& u = *sc.urdf_arm;
  u.torque_limit = Eigen::VectorXd::Constant(u.dof, std::numeric_limits<double>::infinity());
  if (s.has("torque_limit") && s.get("torque_limit").IsScalar() && s.get("torque_limit").Scalar() == "urdf") {
    (void)s.string("torque_limit", Default::text("no limit"));
#if VISFORCE_HAS_URDF
    const RobotModel model = RobotModel::from_urdf(u.robot);
    const std::vector<JointLimits>& limits = model.limits();
    for (int i = 0; i < u.dof; ++i) {
      const double e = limits[static_cast<std::size_t>(i)].effort;
      if (e > 0) u.torque_limit[i] = e;
    }
#endif
    return;
  }
  if (auto v = joint_list(s, "torque_limit", u, false, {kPositive}, true)) u.torque_limit = *v;
}

void read_urdf_region(Section& s, Scenario& sc) {
  // Their rules are checked only with arm.urdf, which the schema's own reading has not: they are said
  // in the keys' descriptions, not recorded as the schema's rules.
  const std::string ranges = "must be a list of one [lo, hi] range per joint of arm.urdf, lo <= hi";
  const std::string whole = "must be a whole number in [1, 10000000]";
  s.note("joints", "list of [lo, hi] ranges", Default::text("the URDF's joint limits (continuous: [-pi, pi])"));
  s.note("samples", "whole number", Default::text("4096"));
  if (!sc.urdf_arm) {
    for (const char* key : {"joints", "samples"}) {
      if (s.has(key)) s.problem(key, show(s.get(key)), "needs arm.urdf: the two-link arm's region is q1, q2 and n");
    }
    return;
  }
  UrdfArm& u = *sc.urdf_arm;
  if (s.has("joints")) {
    const YAML::Node node = s.get("joints");
    bool ok = node.IsSequence() && node.size() == static_cast<std::size_t>(u.dof);
    Eigen::VectorXd lo(u.dof), hi(u.dof);
    for (std::size_t i = 0; ok && i < node.size(); ++i) {
      ok = node[i].IsSequence() && node[i].size() == 2;
      for (std::size_t k = 0; ok && k < 2; ++k) {
        try {
          (k ? hi : lo)[static_cast<Eigen::Index>(i)] = node[i][k].as<double>();
        } catch (const YAML::Exception&) {
          ok = false;
        }
      }
      ok = ok && std::isfinite(lo[static_cast<Eigen::Index>(i)]) && std::isfinite(hi[static_cast<Eigen::Index>(i)]) &&
           lo[static_cast<Eigen::Index>(i)] <= hi[static_cast<Eigen::Index>(i)];
    }
    if (ok) {
      u.region_lower = lo;
      u.region_upper = hi;
    } else {
      s.problem("joints", show(node), ranges);
    }
  }
  if (auto n = s.number("samples", Default::text("4096"))) {
    if (*n != std::floor(*n) || *n < 1 || *n > 1e7) {
      s.problem("samples", format_shortest(*n), whole);
    } else {
      u.region_samples = static_cast<std::size_t>(*n);
    }
  }
}

}  // namespace visforce::scenario_io
