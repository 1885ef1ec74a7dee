// A three-dimensional scenario (`task: {space: spatial}`, docs/three-d.md): its sections read as
// strictly as a planar scenario's, every problem collected with its key, value and rule.
#include "visforce/io/spatial_scenario_file.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include "io/scenario_base.hpp"
#include "io/scenario_sections.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/robot/robot_model.hpp"
#endif

namespace visforce {
namespace {

using scenario_io::Default;
using scenario_io::kNoUnit;
using scenario_io::kPositive;
using scenario_io::Problems;
using scenario_io::Rule;
using scenario_io::Section;
using scenario_io::show;

// Directions are normalised; a vector of (almost) no length has no direction.
constexpr double kMinDirectionNorm = 1e-9;

std::optional<Eigen::Vector3d> vector3(Section& s, const std::string& key, const Default& d) {
  const auto v = s.list(key, 3, d);
  if (!v) return std::nullopt;
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

std::optional<Eigen::Vector3d> direction(Section& s, const std::string& key, const Default& d) {
  const std::string rule = s.rule(key, "must not be the zero vector (it is a direction; it is normalised)");
  const auto v = vector3(s, key, d);
  if (!v) return std::nullopt;
  if (!(v->norm() > kMinDirectionNorm)) {
    s.problem(key, show(s.get(key)), rule);
    return std::nullopt;
  }
  return v->normalized();
}

std::optional<Eigen::VectorXd> joints(Section& s, const std::string& key, int n, bool required,
                                      std::initializer_list<Rule> rules = {}) {
  const auto v = s.list(key, static_cast<std::size_t>(n), Default::text(required ? "required" : "zeros"), rules);
  if (!v && required && !s.has(key)) s.missing(key, "required: one entry per joint of arm.urdf");
  if (!v) return std::nullopt;
  return Eigen::Map<const Eigen::VectorXd>(v->data(), static_cast<Eigen::Index>(v->size()));
}

// {xyz, rpy} at `key` of arm, as a URDF <origin>; nullopt when absent.
std::optional<Vector6d> read_offset(Section& arm, const char* key) {
  Section s(arm.get(key), arm.key_path(key), arm.problems(),
            {{"xyz", "m", "the frame's origin in the link's frame"},
             {"rpy", "rad", "roll, pitch, yaw about the link's fixed x, y, z axes"}},
            false);
  if (!s.present()) return std::nullopt;
  Vector6d v = Vector6d::Zero();
  if (auto x = s.list("xyz", 3, Default(std::vector<double>(3, 0.0)))) v.head<3>() = Eigen::Vector3d((*x)[0], (*x)[1], (*x)[2]);
  if (auto r = s.list("rpy", 3, Default(std::vector<double>(3, 0.0)))) v.tail<3>() = Eigen::Vector3d((*r)[0], (*r)[1], (*r)[2]);
  s.finish();
  return v;
}

// URDF's origin: p = xyz, R = R_z(yaw) R_y(pitch) R_x(roll).
Eigen::Isometry3d isometry(const Vector6d& xyz_rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(xyz_rpy[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(xyz_rpy[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(xyz_rpy[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = xyz_rpy.head<3>();
  return T;
}

// arm: the URDF arm, loaded; nullopt (with a problem) when it cannot be.
std::optional<RobotModel> read_arm(Section& top, SpatialScenario& sc, const std::optional<std::filesystem::path>& dir) {
  Section s(top.get("arm"), "arm", top.problems(),
            {{"urdf", kNoUnit, "the arm's URDF file (relative: to the scenario file's folder)"},
             {"base", kNoUnit, "the chain's first link, whose frame is the world frame"},
             {"tip", kNoUnit, "the chain's last link"},
             {"tool", kNoUnit, "the link of the tool frame, where the wall pushes"},
             {"camera", kNoUnit, "the link of the camera's optical frame (z along the optical axis)"},
             {"gravity", "m/s^2", "g along -Z_w, or [g_x, g_y, g_z] in the base frame"},
             {"tool_offset", kNoUnit, "the tool frame from the tool's link: {xyz [m], rpy [rad]}, as a URDF origin"},
             {"camera_offset", kNoUnit, "the optical frame from the camera's link: {xyz [m], rpy [rad]}, as a URDF origin"}});
  std::optional<RobotModel> model;
  const auto urdf = s.string("urdf", Default::required());
  if (!urdf && !s.has("urdf")) s.missing("urdf", "required: the three-dimensional task runs on an arm from URDF");
  if (urdf) {
    auto robot = scenario_io::read_robot_description(s, *urdf, dir, Eigen::Vector3d(0, 0, -1),
                                                     "must be >= 0 (it acts along -Z_w)");
    const std::size_t before = s.problems().size();
    sc.tool_offset = read_offset(s, "tool_offset");
    sc.camera_offset = read_offset(s, "camera_offset");
    if (robot && s.problems().size() == before) {
      if (sc.tool_offset) robot->tool_offset = isometry(*sc.tool_offset);
      if (sc.camera_offset) robot->camera_offset = isometry(*sc.camera_offset);
      try {
        model = RobotModel::from_urdf(*robot);
        sc.robot = model->description();
      } catch (const std::invalid_argument& e) {
        scenario_io::report_urdf_problem(s, *robot, e);
      }
    }
  }
  s.finish();
  return model;
}

// task: the wall, the target's plane, the camera's desired orientation and the set points. image_x
// and reference_depth default to the camera's at q(0), which is read later: the flags say which.
struct TaskDefaults {
  bool image_x = true, reference_depth = true;
  Eigen::Vector3d image_x_given = Eigen::Vector3d::Zero();
};

TaskDefaults read_task(Section& top, SpatialScenario& sc) {
  TaskDefaults d;
  Section s(top.get("task"), "task", top.problems(),
            {{"space", kNoUnit, "spatial: the three-dimensional task of docs/three-d.md"},
             {"wall", kNoUnit, "the compliant, frictionless wall: a plane of any orientation"},
             {"target_plane", kNoUnit, "the plane the target moves in (default: the wall's)"},
             {"image_x", kNoUnit, "x_d, the virtual image's x axis, projected onto the target plane"},
             {"focal_length", "px", "lambda"},
             {"reference_depth", "m", "z_d: the camera's height above the target plane at which s_c is in pixels"},
             {"desired_force", "N", "F_d, the normal force"},
             {"desired_image", "px", "c_d, the target's desired virtual image"}});
  WallTaskParameters& p = sc.task;
  const std::string rule = s.rule("space", "must be spatial (a planar scenario has no task section)");
  if (const auto space = s.string("space", Default::required())) {
    if (*space != "spatial") s.problem("space", *space, rule);
  } else if (!s.has("space")) {
    s.missing("space");
  }
  {
    Section w(s.get("wall"), "task.wall", s.problems(),
              {{"normal", kNoUnit, "n: the wall's unit normal in the base frame, out of the wall (normalised)"},
               {"point", "m", "a point of the wall's surface at rest, in the base frame"},
               {"stiffness", "N/m", "k_e along the normal"},
               {"contact", kNoUnit, "bilateral: the spring pulls too; unilateral: F = 0 off the wall"}});
    if (auto n = direction(w, "normal", Default::required())) p.wall.normal = *n;
    if (!w.has("normal")) w.missing("normal");
    if (auto v = vector3(w, "point", Default::required())) p.wall.point = *v;
    if (!w.has("point")) w.missing("point");
    p.stiffness = w.number("stiffness", p.stiffness, {kPositive});
    if (auto c = w.choice("contact", p.contact)) p.contact = *c;
    w.finish();
  }
  p.target_plane = p.wall;
  if (s.has("target_plane")) {
    Section t(s.get("target_plane"), "task.target_plane", s.problems(),
              {{"normal", kNoUnit, "its unit normal in the base frame (normalised)"},
               {"point", "m", "the origin of the target's plane coordinates, in the base frame"}});
    if (auto n = direction(t, "normal", Default::required())) p.target_plane.normal = *n;
    if (!t.has("normal")) t.missing("normal");
    if (auto v = vector3(t, "point", Default::required())) p.target_plane.point = *v;
    if (!t.has("point")) t.missing("point");
    t.finish();
  }
  if (auto x = direction(s, "image_x", Default::text("the camera's x axis at initial.q"))) {
    d.image_x = false;
    d.image_x_given = *x;
  }
  p.focal_length = s.number("focal_length", p.focal_length, {kPositive});
  if (auto z = s.number("reference_depth", Default::text("the camera's height above the target plane at initial.q"),
                        {kPositive})) {
    p.reference_depth = *z;
    d.reference_depth = false;
  }
  p.desired_force = s.number("desired_force", p.desired_force);
  if (auto c = s.pair("desired_image", Vec2(p.desired_image[0], p.desired_image[1]))) {
    p.desired_image = Eigen::Vector2d((*c)[0], (*c)[1]);
  }
  s.finish();
  return d;
}

void read_disturbance(Section& top, SpatialScenario& sc) {
  Section s(top.get("disturbance"), "disturbance", top.problems(),
            {{"force", "N", "d: the force on the tool, in the base frame"},
             {"interval", "s", "[t0, t1), when it acts"},
             {"frequency", "Hz", "0: a constant force; else force sin(2 pi frequency t)"}},
            false);
  if (s.present()) {
    SpatialDisturbance& d = sc.plant.disturbance;
    if (auto f = vector3(s, "force", Default::required())) d.force = *f;
    if (!s.has("force")) s.missing("force");
    scenario_io::read_interval(s, sc.simulation.duration, d.interval);
    d.frequency = s.number("frequency", d.frequency, {{scenario_io::kNonNegative.ok, "must be >= 0 (0: a constant force)"}});
  }
  s.finish();
}

void read_controller(Section& top, SpatialScenario& sc, int n) {
  Section s(top.get("controller"), "controller", top.problems(),
            {{"K_xi", kNoUnit, "the diagonal of K_xi, one entry per joint"},
             {"K_p", kNoUnit, "the diagonal of K_p, one entry per joint"},
             {"k_F", kNoUnit, "K_Fc's force entry"},
             {"K_c", kNoUnit, "K_Fc's two image entries"},
             {"k_R", kNoUnit, "K_Fc's orientation entry"},
             {"target_velocity", kNoUnit,
              "known: s-dot with the target's velocity; unknown: without it; estimated: the observer's (with sensing)"},
             {"image", kNoUnit, "the s_c of the estimated loop: frame, the camera's; predicted, the observer's"},
             {"observer", kNoUnit, "the target observer of target_velocity: estimated"}});
  SpatialControllerParameters& c = sc.controller;
  if (auto v = joints(s, "K_xi", n, true, {kPositive})) c.K_xi = *v;
  if (auto v = joints(s, "K_p", n, true, {kPositive})) c.K_p = *v;
  c.k_F = s.number("k_F", c.k_F, {kPositive});
  if (auto v = s.pair("K_c", Vec2(c.K_c[0], c.K_c[1]), {kPositive})) c.K_c = Eigen::Vector2d((*v)[0], (*v)[1]);
  c.k_R = s.number("k_R", c.k_R, {kPositive});
  const std::string rule = s.rule("target_velocity", "must be known or unknown without sensing (the observer takes the sampled loop's frames)");
  const auto target_velocity = s.choice("target_velocity", c.target_velocity);
  if (target_velocity) {
    c.target_velocity = *target_velocity;
    if (*target_velocity == TargetVelocity::estimated && !top.has("sensing")) s.problem("target_velocity", "estimated", rule);
  }
  if (auto i = s.choice("image", c.image)) c.image = *i;
  scenario_io::read_observer(s, {c.target_velocity, c.image, c.observer}, target_velocity.has_value(), top.has("sensing"),
                             true);
  s.finish();
}

// analysis.region: joints, one [lo, hi] per joint (lo <= hi), and the search's starts.
void read_region(Section& analysis, SpatialScenario& sc, int n) {
  Section s(analysis.get("region"), "analysis.region", analysis.problems(),
            {{"joints", "rad", "one [lo, hi] per joint (default: the runs' ranges widened by 0.1 rad, within the URDF's limits)"},
             {"starts", kNoUnit, "the seeded starts of the search of min eig P over the box"}},
            false);
  s.note("joints", "list of [lo, hi] ranges", Default::text("around the runs"));
  const std::string rule = s.rule("joints", "must be a list of one [lo, hi] range per joint of arm.urdf, lo <= hi");
  if (s.has("joints")) {
    const YAML::Node j = s.get("joints");
    Eigen::VectorXd lo(n), hi(n);
    bool ok = j.IsSequence() && static_cast<int>(j.size()) == n;
    for (int i = 0; ok && i < n; ++i) {
      const YAML::Node r = j[static_cast<std::size_t>(i)];
      ok = r.IsSequence() && r.size() == 2;
      double a = 0, b = 0;
      ok = ok && YAML::convert<double>::decode(r[0], a) && YAML::convert<double>::decode(r[1], b) && std::isfinite(a) &&
           std::isfinite(b) && a <= b;
      if (ok) {
        lo[i] = a;
        hi[i] = b;
      }
    }
    if (ok) {
      sc.region_lower = lo;
      sc.region_upper = hi;
    } else {
      s.problem("joints", show(j), rule);
    }
  }
  sc.region_starts = static_cast<std::size_t>(scenario_io::whole_number(s, "starts", 32, 1, 100000));
  s.finish();
}

void read_analysis(Section& top, SpatialScenario& sc, int n) {
  Section s(top.get("analysis"), "analysis", top.problems(),
            {{"eps_xi", kNoUnit, "the diagonal of eps_xi, one entry per joint (Theorem 2's z)"},
             {"eps_s", kNoUnit, "the diagonal of eps_s: force, image x, image y, orientation x, y, z"},
             {"gamma", kNoUnit, "gamma of Theorem 2"},
             {"region", kNoUnit, "the joint box certify searches"},
             {"margins", kNoUnit, "the map and the ranges of visforce margins (absent: their defaults, not dumped)"}},
            false);
  sc.weights.eps_xi = Eigen::VectorXd::Ones(n);
  if (auto v = joints(s, "eps_xi", n, false, {kPositive})) sc.weights.eps_xi = *v;
  if (auto v = s.list("eps_s", 6, Default(std::vector<double>(6, 1.0)), {kPositive})) {
    sc.weights.eps_s = Eigen::Map<const Vector6d>(v->data());
  }
  if (auto v = s.number("gamma", Default::text("none"), {kPositive})) sc.gamma = *v;
  read_region(s, sc, n);
  Scenario planar;  // the planar reader of analysis.margins: its keys are the same
  scenario_io::read_margins(s, planar);
  sc.margins = planar.margins;
  s.finish();
}

// initial: q(0) and q̇(0); then the task's defaults that are the camera's at q(0), and the task's,
// controller's and loop's own checks.
void read_initial(Section& top, SpatialScenario& sc, const RobotModel& arm, const TaskDefaults& d) {
  Section s(top.get("initial"), "initial", top.problems(),
            {{"q", "rad", "q(0), one entry per joint"}, {"dq", "rad/s", "q-dot(0), one entry per joint"}});
  const int n = arm.dof();
  sc.dq0 = Eigen::VectorXd::Zero(n);
  if (auto v = joints(s, "dq", n, false)) sc.dq0 = *v;
  const auto q = joints(s, "q", n, true);
  if (q) sc.q0 = *q;
  s.finish();
  if (!q) return;
  RobotData data = arm.make_data();
  const FramePose camera = arm.frame_pose(RobotFrame::camera, sc.q0, data);
  WallTaskParameters& p = sc.task;
  const Eigen::Vector3d z_d = -p.target_plane.normal;
  const Eigen::Vector3d a = d.image_x ? Eigen::Vector3d(camera.R.col(0)) : d.image_x_given;
  const Eigen::Vector3d x = a - a.dot(z_d) * z_d;
  // x_d within 1e-3 rad of the normal has no reliable direction in the plane.
  if (!(x.norm() > 1e-3)) {
    top.problems().push_back(d.image_x ? "task.image_x: the camera's x axis at initial.q is along the target plane's normal; give image_x"
                                       : "task.image_x = " + show(top.get("task")["image_x"]) +
                                             ": must not be along the target plane's normal");
    return;
  }
  p.R_d.col(0) = x.normalized();
  p.R_d.col(1) = z_d.cross(p.R_d.col(0));
  p.R_d.col(2) = z_d;
  if (d.reference_depth) {
    const double h = p.target_plane.normal.dot(camera.p - p.target_plane.point);
    if (!(h > 0)) {
      top.problems().push_back("task.reference_depth: the camera at initial.q is " + format_shortest(h) +
                               " m above the target plane, must be above it (> 0) for a default; give reference_depth");
      return;
    }
    p.reference_depth = h;
  }
}

// camera: source and image_size. λ is task.focal_length; the lens is a pinhole.
void read_camera(Section& top, SpatialScenario& sc) {
  Section s(top.get("camera"), "camera", top.problems(),
            {{"source", kNoUnit, "model: the task's image; rendered: MuJoCo's picture from the flange camera, the disc found in it"},
             {"image_size", "px", "the rendered picture's width and height"}},
            false);
  if (auto v = s.choice("source", sc.camera_source)) sc.camera_source = *v;
  const std::string whole = s.rule("image_size", "must be a whole number of pixels in [16, 4096]");
  if (auto v = s.pair("image_size", Default(sc.image_size))) {
    for (int i = 0; i < 2; ++i) {
      const double side = (*v)[static_cast<std::size_t>(i)];
      if (!(side >= 16 && side <= 4096 && side == std::floor(side))) {
        s.problem("image_size[" + std::to_string(i) + "]", format_shortest(side), whole);
      }
    }
    sc.image_size = *v;
  }
  const std::string needs = s.rule("source", "rendered: needs sensing (frames are rendered at the camera's rate)");
  if (sc.camera_source == CameraSource::rendered && !top.has("sensing")) s.problem("source", "rendered", needs);
  s.finish();
}

SpatialScenario parse(const YAML::Node& root, Problems& problems, bool has_base,
                      const std::optional<std::filesystem::path>& directory) {
  SpatialScenario sc;
  Section top(root, "", problems,
              {{"name", kNoUnit, "the scenario's name: the default output folder is out/<name>"},
               {"arm", kNoUnit, "the arm from URDF"},
               {"task", kNoUnit, "the three-dimensional wall task"},
               {"target", kNoUnit, "the target's motion in the target plane's coordinates"},
               {"disturbance", kNoUnit, "a force d on the tool"},
               {"controller", kNoUnit, "the law's gains"},
               {"initial", kNoUnit, "the initial state"},
               {"simulation", kNoUnit, "how the run is integrated and written"},
               {"sensing", kNoUnit, "the loop as it runs on hardware: control rate, camera, force sensor, torque limits"},
               {"camera", kNoUnit, "where the frames come from: the model's image, or rendered by MuJoCo"},
               {"analysis", kNoUnit, "the output weights and gamma of Theorem 2"}});
  scenario_io::read_name(top, sc.name, has_base);
  const std::optional<RobotModel> arm = read_arm(top, sc, directory);
  const TaskDefaults defaults = read_task(top, sc);
  // The planar readers of simulation and target read into a planar scenario: their keys are the same.
  Scenario planar;
  scenario_io::read_simulation(top, planar);
  sc.simulation = planar.simulation;
  sc.plant_kind = planar.plant_kind;
  sc.mujoco = planar.mujoco;
  scenario_io::read_target(top, planar);
  sc.plant.target = planar.plant.target;
  sc.target_radius = planar.vision.appearance.radius;
  // The disc of the three-dimensional scene is red (spatial_target_appearance()): a colour given
  // would change nothing.
  const YAML::Node target = root.IsMap() ? root["target"] : YAML::Node();
  const YAML::Node appearance = target.IsDefined() && target.IsMap() ? target["appearance"] : YAML::Node();
  if (appearance.IsDefined() && appearance.IsMap() && appearance["colour"].IsDefined()) {
    problems.push_back("target.appearance.colour = " + scenario_io::show(appearance["colour"]) +
                       ": not in three dimensions (the disc is red, 0.9 0.1 0.1)");
  }
  read_disturbance(top, sc);
  if (arm) {
    read_controller(top, sc, arm->dof());
    read_analysis(top, sc, arm->dof());
    read_initial(top, sc, *arm, defaults);
    // The planar reader of sensing, with the arm's joints for torque_limit.
    planar.urdf_arm.emplace();
    planar.urdf_arm->robot = sc.robot;
    planar.urdf_arm->dof = arm->dof();
    scenario_io::read_sensing(top, planar);
    sc.sensing = planar.sensing;
    if (sc.sensing) sc.torque_limit = planar.urdf_arm->torque_limit;
  }
  read_camera(top, sc);
  top.finish();
  if (arm && problems.empty()) {
    try {
      (void)make_spatial_loop(sc);
    } catch (const std::invalid_argument& e) {
      problems.push_back(e.what());
    }
  }
  return sc;
}

}  // namespace

SpatialScenario load_spatial_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = scenario_io::read_file_text(path);
  bool has_base = false;
  const scenario_io::BaseOrigin origin = scenario_io::file_origin(path);
  const YAML::Node root = scenario_io::merged_tree([&] { return YAML::Load(text); }, origin, overrides, has_base);
  Problems problems;
  SpatialScenario sc = parse(root, problems, has_base, origin.directory);
  if (!problems.empty()) throw ScenarioError(problems);
  return sc;
}

SpatialScenario load_spatial_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides) {
  bool has_base = false;
  const scenario_io::BaseOrigin origin{"the scenario text", std::nullopt, std::nullopt};
  const YAML::Node root = scenario_io::merged_tree([&] { return YAML::Load(yaml); }, origin, overrides, has_base);
  Problems problems;
  SpatialScenario sc = parse(root, problems, has_base, origin.directory);
  if (!problems.empty()) throw ScenarioError(problems);
  return sc;
}

}  // namespace visforce
