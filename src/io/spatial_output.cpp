#include "visforce/io/spatial_output.hpp"

#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "io/run_figures.hpp"
#include "io/scenario_json_parts.hpp"
#include "visforce/io/output.hpp"
#include "visforce/version.hpp"

namespace visforce {
namespace {

template <class V>
nlohmann::ordered_json vector_json(const V& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

nlohmann::ordered_json plane_json(const Plane& p) { return {{"normal", vector_json(p.normal)}, {"point", vector_json(p.point)}}; }

}  // namespace

std::vector<std::string> spatial_trajectory_columns(int n, bool sampled, bool estimated) {
  std::vector<std::string> c{"t"};
  io_detail::joint_columns(c, "q", n);
  io_detail::joint_columns(c, "dq", n);
  for (const char* name : {"xt", "yt", "zt", "xc", "yc", "zc", "xo", "yo", "zo", "Fx", "Fy", "Fz", "dx", "dy", "dz", "fx",
                           "fy", "cx", "cy", "h", "phi", "sF", "scx", "scy", "eRx", "eRy", "eRz"}) {
    c.push_back(name);
  }
  io_detail::joint_columns(c, "xi", n);
  io_detail::joint_columns(c, "ud", n);
  io_detail::joint_columns(c, "tau", n);
  for (const char* name : {"V", "uv", "supply_w", "z", "manipulability"}) c.push_back(name);
  if (sampled) {
    for (const char* name : {"sF_used", "scx_used", "scy_used", "eRx_used", "eRy_used", "eRz_used", "frame_age"}) {
      c.push_back(name);
    }
  }
  if (sampled && estimated) {
    for (const char* name : {"xo_hat", "yo_hat", "zo_hat", "vxo_hat", "vyo_hat", "vzo_hat"}) c.push_back(name);
  }
  return c;
}

void spatial_trajectory_row(const SpatialSample& s, std::vector<double>& row, bool sampled, bool estimated) {
  row.clear();
  const auto put = [&](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) row.push_back(v[i]);
  };
  row.push_back(s.t);
  put(s.q);
  put(s.dq);
  put(s.p_tool);
  put(s.p_cam);
  put(s.p_o);
  put(s.F);
  put(s.d);
  put(s.image);
  put(s.virtual_image);
  row.push_back(s.height);
  row.push_back(s.phi);
  put(s.s);
  put(s.xi);
  put(s.u_d);
  put(s.tau);
  for (double v : {s.V, s.uv, s.supply_w, s.z_norm, s.manipulability}) row.push_back(v);
  if (sampled) {
    put(s.s_used);
    row.push_back(s.frame_age);
  }
  if (sampled && estimated) {
    put(s.p_o_hat);
    put(s.v_o_hat);
  }
  for (double& v : row) v += 0.0;  // −0 as 0, as every trajectory.csv prints it
}

std::string spatial_trajectory_csv(const SpatialSimulationResult& r, int n) {
  std::string out;
  const bool sampled = r.sensing.has_value();
  const std::vector<std::string> columns = spatial_trajectory_columns(n, sampled, r.estimated);
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += '\n';
  std::vector<double> row;
  row.reserve(columns.size());
  for (const SpatialSample& s : r.samples) {
    spatial_trajectory_row(s, row, sampled, r.estimated);
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      append_exact(out, row[i]);
    }
    out += '\n';
  }
  return out;
}

nlohmann::ordered_json spatial_run_summary(const SpatialScenario& sc, const SpatialClosedLoop& loop,
                                           const SpatialSimulationResult& r) {
  SpatialLoopWorkspace w = loop.make_workspace();
  SpatialSample fin;
  loop.evaluate(r.final_time, r.final_state, w, fin);
  return spatial_run_summary(sc, loop, r, fin);
}

nlohmann::ordered_json spatial_run_summary(const SpatialScenario& sc, const SpatialClosedLoop& loop,
                                           const SpatialSimulationResult& r, const SpatialSample& fin) {
  using J = nlohmann::ordered_json;
  const int n = loop.dof();
  J j;
  io_detail::put_arm_run_head(j, sc.name, to_string(r.status), kVersion, loop.plant().model());
  // The URDF's effort limits, against which the torques are drawn (null where it gives none).
  J limits = J::array();
  for (const JointLimits& l : loop.plant().model().limits()) limits.push_back(std::isfinite(l.effort) ? J(l.effort) : J());
  j["arm"]["effort_limits"] = limits;
  j["final"] = {{"t", r.final_time}, {"q", vector_json(fin.q)}, {"dq", vector_json(fin.dq)}, {"s", vector_json(fin.s)}, {"phi", fin.phi}};
  const bool empty = r.samples.empty();
  Eigen::VectorXd max_tau = Eigen::VectorXd::Zero(n);
  double max_dq = 0, min_m = INFINITY, min_force = INFINITY, max_rise = 0;
  const Eigen::Vector3d& normal = loop.plant().parameters().wall.normal;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const SpatialSample& s = r.samples[k];
    max_dq = std::max(max_dq, s.dq.cwiseAbs().maxCoeff());
    max_tau = max_tau.cwiseMax(s.tau.cwiseAbs());
    min_m = std::min(min_m, s.manipulability);
    min_force = std::min(min_force, s.F.dot(normal));
    if (k) max_rise = std::max(max_rise, s.V - r.samples[k - 1].V);
  }
  const double V0 = empty ? fin.V : r.samples.front().V;
  j["max_abs_dq"] = max_dq;
  j["max_abs_tau"] = vector_json(max_tau);
  j["min_manipulability"] = empty ? J() : J(min_m);
  j["min_normal_force"] = empty ? J() : J(min_force);
  j["V_initial"] = V0;
  j["V_final"] = fin.V;
  j["V_max_increase"] = max_rise;
  j["supply_integral"] = fin.uv_integral;
  j["supply_w_integral"] = fin.supply_w_integral;
  j["passivity_residual"] = fin.V - V0 - fin.uv_integral - fin.supply_w_integral;
  j["z_energy"] = fin.z_energy;
  j["w_energy"] = fin.w_energy;
  j["empirical_l2_gain"] = fin.w_energy > 0 ? J(std::sqrt(fin.z_energy / fin.w_energy)) : J();
  j["samples"] = r.samples.size();
  j["steps"] = r.steps;
  if (r.sensing) j["sensing"] = io_detail::sensing_summary(*r.sensing, sc.plant_kind, CameraSource::model);
  J events = J::array();
  for (const Event& e : r.events) events.push_back({{"t", e.t}, {"kind", to_string(e.kind)}, {"detail", e.detail}});
  j["events"] = events;
  j["resolved_scenario"] = spatial_scenario_to_json(sc);
  return j;
}

void write_spatial_run(const SpatialScenario& sc, const SpatialClosedLoop& loop, const SpatialSimulationResult& r,
                       const std::filesystem::path& dir) {
  write_spatial_run(r, loop.dof(), spatial_run_summary(sc, loop, r), dir);
}

void write_spatial_run(const SpatialSimulationResult& r, int n, const nlohmann::ordered_json& summary,
                       const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "trajectory.csv", spatial_trajectory_csv(r, n));
  if (!r.camera_frames.empty()) write_file_atomically(dir / "camera.csv", camera_csv(r.camera_frames, static_cast<std::size_t>(n)));
  write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");
}

nlohmann::ordered_json spatial_scenario_to_json(const SpatialScenario& sc) {
  using J = nlohmann::ordered_json;
  J j;
  j["name"] = sc.name;
  const RobotDescription& r = sc.robot;
  j["arm"] = {{"urdf", r.urdf.string()}, {"base", r.base},      {"tip", r.tip},
              {"tool", r.tool},          {"camera", r.camera}, {"gravity", vector_json(r.gravity)}};
  const auto offset = [](const Vector6d& v) {
    return J{{"xyz", vector_json(Eigen::Vector3d(v.head<3>()))}, {"rpy", vector_json(Eigen::Vector3d(v.tail<3>()))}};
  };
  if (sc.tool_offset) j["arm"]["tool_offset"] = offset(*sc.tool_offset);
  if (sc.camera_offset) j["arm"]["camera_offset"] = offset(*sc.camera_offset);
  const WallTaskParameters& p = sc.task;
  J wall = plane_json(p.wall);
  wall["stiffness"] = p.stiffness;
  wall["contact"] = to_string(p.contact);
  j["task"] = {{"space", "spatial"},
               {"wall", wall},
               {"target_plane", plane_json(p.target_plane)},
               {"image_x", vector_json(Eigen::Vector3d(p.R_d.col(0)))},
               {"focal_length", p.focal_length},
               {"reference_depth", p.reference_depth},
               {"desired_force", p.desired_force},
               {"desired_image", vector_json(p.desired_image)}};
  j["target"] = scenario_io::target_motion_json(sc.plant.target);
  if (sc.target_radius != 0.01) j["target"]["appearance"] = {{"radius", sc.target_radius}};
  const SpatialDisturbance& d = sc.plant.disturbance;
  if (d.force != Eigen::Vector3d::Zero()) {
    j["disturbance"] = {{"force", vector_json(d.force)}, {"interval", {d.interval[0], d.interval[1]}}, {"frequency", d.frequency}};
  }
  const SpatialControllerParameters& c = sc.controller;
  j["controller"] = {{"K_xi", vector_json(c.K_xi)}, {"K_p", vector_json(c.K_p)}, {"k_F", c.k_F},
                     {"K_c", vector_json(c.K_c)},   {"k_R", c.k_R},      {"target_velocity", to_string(c.target_velocity)}};
  if (c.target_velocity == TargetVelocity::estimated) {
    j["controller"]["image"] = to_string(c.image);
    j["controller"]["observer"] = scenario_io::observer_json(c.observer, false);
  }
  j["initial"] = {{"q", vector_json(sc.q0)}, {"dq", vector_json(sc.dq0)}};
  j["simulation"] = scenario_io::simulation_json(sc.simulation, sc.plant_kind, sc.mujoco);
  J analysis = {{"eps_xi", vector_json(sc.weights.eps_xi)}, {"eps_s", vector_json(sc.weights.eps_s)}};
  if (sc.gamma) analysis["gamma"] = *sc.gamma;
  J region = J::object();
  if (sc.region_lower) {
    J joints = J::array();
    for (Eigen::Index i = 0; i < sc.region_lower->size(); ++i) joints.push_back({(*sc.region_lower)[i], (*sc.region_upper)[i]});
    region["joints"] = joints;
  }
  region["starts"] = sc.region_starts;
  analysis["region"] = region;
  if (sc.margins) analysis["margins"] = scenario_io::margins_options_json(*sc.margins);
  j["analysis"] = analysis;
  if (sc.sensing) j["sensing"] = scenario_io::sensing_json(*sc.sensing, sc.torque_limit);
  // Only a rendered camera's: the model camera's dumps stay as they were.
  if (sc.camera_source == CameraSource::rendered) {
    j["camera"] = {{"source", to_string(sc.camera_source)}, {"image_size", {sc.image_size[0], sc.image_size[1]}}};
  }
  return j;
}

}  // namespace visforce
