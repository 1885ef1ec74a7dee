#include "visforce/io/scenario_file.hpp"

#include "io/scenario_json_parts.hpp"

#include <cmath>

namespace visforce {
namespace {

nlohmann::ordered_json pair(const Vec2& v) { return {v[0], v[1]}; }
nlohmann::ordered_json pair(const std::array<double, 2>& v) { return {v[0], v[1]}; }
template <std::size_t N>
nlohmann::ordered_json list(const std::array<double, N>& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const double x : v) out.push_back(x);
  return out;
}

// A vector of any size (a URDF arm's per-joint entries, gravity in Σ_w).
template <class V>
nlohmann::ordered_json vector(const V& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

namespace scenario_io {

nlohmann::ordered_json target_motion_json(const TargetMotion& m) {
  nlohmann::ordered_json target = {{"motion", to_string(m.kind)}, {"position", pair(m.position)}};
  if (m.kind == TargetMotionKind::line) {
    target["velocity"] = pair(m.velocity);
    target["interval"] = pair(m.interval);
  } else if (m.kind == TargetMotionKind::sine) {
    target["amplitude"] = pair(m.amplitude);
    target["frequency"] = m.frequency;
  } else if (m.kind == TargetMotionKind::path) {
    target["start"] = m.start;
    nlohmann::ordered_json segments = nlohmann::ordered_json::array();
    for (const PathSegment& p : m.segments) {
      nlohmann::ordered_json seg = {{"motion", to_string(p.kind)}, {"duration", p.duration}};
      if (p.kind == PathSegmentKind::line) seg["velocity"] = pair(p.velocity);
      if (p.kind == PathSegmentKind::circle) {
        seg["centre"] = pair(p.centre);
        seg["angular_velocity"] = p.angular_velocity;
      }
      segments.push_back(seg);
    }
    target["segments"] = segments;
  }
  return target;
}

nlohmann::ordered_json observer_json(const ObserverParameters& ob, bool with_rate) {
  nlohmann::ordered_json observer = {{"model", to_string(ob.model)}, {"process_noise", process_noise_of(ob)}};
  if (ob.measurement_noise) observer["measurement_noise"] = *ob.measurement_noise;
  if (ob.depth) observer["depth"] = *ob.depth;
  observer["initial_velocity_std"] = ob.initial_velocity_std;
  // Each only where it acts: the reader refuses them elsewhere.
  if (ob.model == MotionModel::ca) observer["initial_acceleration_std"] = ob.initial_acceleration_std;
  if (with_rate) observer["rate"] = ob.rate;
  return observer;
}

nlohmann::ordered_json simulation_json(const SimulationOptions& o, SimulationPlant plant, const MujocoOptions& mujoco) {
  return {{"duration", o.duration},
          {"output_rate", o.output_rate},
          {"integrator", to_string(o.integrator)},
          {"rtol", o.rtol},
          {"atol", o.atol},
          {"step", o.step},
          {"plant", to_string(plant)},
          {"mujoco_timestep", mujoco.timestep},
          {"mujoco_integrator", to_string(mujoco.integrator)}};
}

nlohmann::ordered_json margins_options_json(const MarginsOptions& m) {
  return {{"rates", {m.rates[0], m.rates[1]}},
          {"n_rates", m.n_rates},
          {"latencies", {m.latencies[0], m.latencies[1]}},
          {"n_latencies", m.n_latencies},
          {"max_latency", m.max_latency},
          {"control_rates", m.control_rates}};
}

nlohmann::ordered_json sensing_json(const SensingOptions& s, const Eigen::VectorXd& torque_limit) {
  using J = nlohmann::ordered_json;
  // .inf as a string: JSON has no infinity, and "inf" reads back as .inf from YAML too.
  const auto limit = [](double v) { return std::isinf(v) ? J(".inf") : J(v); };
  J limits = J::array();
  for (Eigen::Index i = 0; i < torque_limit.size(); ++i) limits.push_back(limit(torque_limit[i]));
  return {{"control_rate", s.control_rate},
          {"camera",
           {{"rate", s.camera.rate},
            {"latency", s.camera.latency},
            {"noise", s.camera.noise},
            {"quantization", s.camera.quantization},
            {"dropout", s.camera.dropout}}},
          {"force_sensor", {{"latency", s.force_sensor.latency}, {"noise", s.force_sensor.noise}, {"cutoff", s.force_sensor.cutoff}}},
          {"torque_limit", limits},
          {"seed", s.seed},
          {"divergence_rate", s.divergence_rate}};
}

}  // namespace scenario_io

nlohmann::ordered_json scenario_to_json(const Scenario& sc) {
  using J = nlohmann::ordered_json;
  const PlantParameters& p = sc.plant;
  J j;
  j["name"] = sc.name;
  const UrdfArm* urdf = sc.urdf_arm ? &*sc.urdf_arm : nullptr;
  if (urdf) {
    const RobotDescription& r = urdf->robot;
    j["arm"] = {{"urdf", r.urdf.string()}, {"base", r.base},      {"tip", r.tip},
                {"tool", r.tool},          {"camera", r.camera}, {"gravity", vector(r.gravity)}};
  } else {
    j["arm"] = {{"lengths", pair(p.arm.lengths)},
                {"masses", pair(p.arm.masses)},
                {"com", pair(p.arm.com)},
                {"inertia", pair(p.arm.inertia)},
                {"gravity", p.arm.gravity}};
  }
  J camera = {{"focal_length", p.camera.focal_length}, {"depth", p.camera.depth}};
  if (p.camera.image_size) camera["image_size"] = pair(*p.camera.image_size);
  // The rendered camera's keys only where they act: a model camera's dump stays as it was.
  const bool rendered = sc.vision.source == CameraSource::rendered;
  if (rendered) {
    camera["source"] = to_string(sc.vision.source);
    camera["distortion"] = list(sc.vision.distortion);
    if (sc.vision.assumed_distortion) camera["assumed_distortion"] = list(*sc.vision.assumed_distortion);
  }
  j["camera"] = camera;
  j["wall"] = {{"stiffness", pair(p.wall.stiffness)},
               {"rest_point", pair(p.wall.rest_point)},
               {"contact", to_string(p.wall.contact)}};
  J target = scenario_io::target_motion_json(p.target);
  if (rendered) {
    target["appearance"] = {{"radius", sc.vision.appearance.radius}, {"colour", list(sc.vision.appearance.colour)}};
  }
  j["target"] = target;
  if (sc.has_disturbance) {
    j["disturbance"] = {{"force", pair(p.disturbance.force)},
                        {"interval", pair(p.disturbance.interval)},
                        {"frequency", p.disturbance.frequency}};
  }
  const ControllerParameters& c = sc.controller;
  j["controller"] = {{"desired_force", c.desired_force},
                     {"desired_image", c.desired_image},
                     {"K_xi", urdf ? vector(urdf->K_xi) : pair(c.K_xi)},
                     {"K_p", urdf ? vector(urdf->K_p) : pair(c.K_p)},
                     {"K_Fc", pair(c.K_Fc)},
                     {"target_velocity", to_string(c.target_velocity)}};
  // Only the estimated loop has these: the other loops' dumps stay as they were.
  if (c.target_velocity == TargetVelocity::estimated) {
    j["controller"]["image"] = to_string(c.image);
    j["controller"]["observer"] = scenario_io::observer_json(c.observer, !sc.sensing);
  }
  j["initial"] = urdf ? J{{"q", vector(urdf->q0)}, {"dq", vector(urdf->dq0)}}
                      : J{{"q", pair(sc.q0)}, {"dq", pair(sc.dq0)}};
  const SimulationOptions& o = sc.simulation;
  j["simulation"] = scenario_io::simulation_json(o, sc.plant_kind, sc.mujoco);
  J analysis = {{"eps_xi", urdf ? vector(urdf->eps_xi) : pair(sc.weights.eps_xi)}, {"eps_s", pair(sc.weights.eps_s)}};
  if (sc.gamma) analysis["gamma"] = *sc.gamma;
  if (sc.rho_max) analysis["rho_max"] = *sc.rho_max;
  analysis["singular_det"] = o.singular_det;
  if (urdf) {
    J joints = J::array();
    for (int i = 0; i < urdf->dof; ++i) joints.push_back({urdf->region_lower[i], urdf->region_upper[i]});
    analysis["region"] = {{"joints", joints}, {"samples", urdf->region_samples}, {"min_det", sc.region.min_det}};
  } else {
    analysis["region"] = {{"q1", pair(sc.region.q1)},
                          {"q2", pair(sc.region.q2)},
                          {"n", {sc.region.n[0], sc.region.n[1]}},
                          {"min_det", sc.region.min_det}};
  }
  const WorstCaseOptions& w = sc.worst_case;
  analysis["worst_case"] = {{"frequency_range", pair(w.frequency_range)},
                            {"frequencies", w.frequencies},
                            {"target_amplitude", w.target_amplitude},
                            {"force_amplitude", w.force_amplitude},
                            {"cycles", w.cycles},
                            {"min_duration", w.min_duration}};
  if (sc.margins) analysis["margins"] = scenario_io::margins_options_json(*sc.margins);
  j["analysis"] = analysis;
  if (sc.sensing) {
    const Vec2& pair_limit = sc.sensing->torque_limit;
    j["sensing"] = scenario_io::sensing_json(
        *sc.sensing, urdf ? urdf->torque_limit : Eigen::VectorXd(Eigen::Vector2d(pair_limit[0], pair_limit[1])));
  }
  return j;
}

}  // namespace visforce
