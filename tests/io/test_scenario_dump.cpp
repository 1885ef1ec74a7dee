// --dump-scenario's text (scenario_to_yaml): reading it back gives the same scenario, and dumping
// that again gives the same bytes, for the shipped scenarios, the texts of test_scenario.cpp and a
// hand-written scenario with every key set to a value other than its default (every_key.yaml).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::load_scenario_file;
using visforce::ScenarioError;
using namespace visforce::test;
using visforce::load_scenario_text;
using visforce::Scenario;
using visforce::scenario_to_yaml;
using visforce::Vec2;
using Pair = std::array<double, 2>;

const std::string kEveryKey = std::string(VISFORCE_SOURCE_DIR) + "/tests/io/every_key.yaml";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The every-key text with the line motion replaced by a sine: the two motions' keys exclude each other.
std::string every_key_sine() {
  std::string text = read_text(kEveryKey);
  const std::string line = "  motion: line\n  position: [0.31, 0.12]\n  velocity: [0.001, 0.02]\n  interval: [0.5, 2.5]\n";
  const auto pos = text.find(line);
  EXPECT_NE(pos, std::string::npos) << "the target block of every_key.yaml changed";
  if (pos != std::string::npos) {
    text.replace(pos, line.size(), "  motion: sine\n  position: [0.31, 0.12]\n  amplitude: [0.002, 0.015]\n  frequency: 0.75\n");
  }
  return text;
}

void expect_dump_is_stable(const Scenario& sc, const std::string& label) {
  const std::string dump = scenario_to_yaml(sc);
  const std::string again = scenario_to_yaml(load_scenario_text(dump));
  EXPECT_EQ(dump, again) << label << ": dump -> load -> dump changed the text";
}

// Every key path of a YAML map, e.g. "analysis.region.q1".
void key_paths(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    out.insert(path);
    if (kv.second.IsMap()) key_paths(kv.second, path, out);
  }
}

TEST(ScenarioDump, ShippedScenariosRoundTripByteForByte) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VISFORCE_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    if (names_spatial_task(e.path().string())) continue;  // three-dimensional: test_scenario_spatial.cpp
    ++n;
    expect_dump_is_stable(load_scenario_file(e.path().string()), e.path().string());
  }
  EXPECT_GE(n, 3);  // the three paper scenarios
}

TEST(ScenarioDump, EveryKeyScenarioRoundTripsByteForByte) {
  expect_dump_is_stable(load_scenario_file(kEveryKey), "every_key.yaml");
  expect_dump_is_stable(load_scenario_text(every_key_sine()), "every_key.yaml with a sine target");
}

// The fixture must stay complete: the dump writes exactly the keys the fixture sets.
TEST(ScenarioDump, EveryKeyFixtureSetsEveryKeyTheDumpWrites) {
  std::set<std::string> fixture, dumped;
  key_paths(YAML::LoadFile(kEveryKey), "", fixture);
  key_paths(YAML::Load(scenario_to_yaml(load_scenario_file(kEveryKey))), "", dumped);
  EXPECT_EQ(fixture, dumped);
}

// load(dump(s)) against the values written in every_key.yaml; each also differs from the default
// (a default-constructed Scenario), so that a key the reader ignored could not pass.
TEST(ScenarioDump, EveryKeyReadsBackFieldByField) {
  const Scenario sc = load_scenario_text(scenario_to_yaml(load_scenario_file(kEveryKey)));
  const Scenario def;
  // Every value of the fixture is a short decimal, printed and read back exactly: no tolerance.
  auto pair = [&](const Pair& got, const Pair& want, const Pair& dflt, const char* key) {
    EXPECT_EQ(got, want) << key;
    EXPECT_NE(want, dflt) << key << " is its default in the fixture";
  };
  auto vec = [&](const Vec2& got, const Pair& want, const Vec2& dflt, const char* key) {
    pair(Pair{got[0], got[1]}, want, Pair{dflt[0], dflt[1]}, key);
  };
  auto num = [&](double got, double want, double dflt, const char* key) {
    EXPECT_EQ(got, want) << key;
    EXPECT_NE(want, dflt) << key << " is its default in the fixture";
  };
  const auto& p = sc.plant;
  const auto& d = def.plant;
  EXPECT_EQ(sc.name, "every_key");
  pair(p.arm.lengths, {0.35, 0.25}, d.arm.lengths, "arm.lengths");
  pair(p.arm.masses, {1.5, 0.75}, d.arm.masses, "arm.masses");
  pair(p.arm.com, {0.2, 0.1}, d.arm.com, "arm.com");
  pair(p.arm.inertia, {0.01, 0.004}, d.arm.inertia, "arm.inertia");
  num(p.arm.gravity, 9.81, d.arm.gravity, "arm.gravity");
  num(p.camera.focal_length, 800, d.camera.focal_length, "camera.focal_length");
  num(p.camera.depth, 0.6, d.camera.depth, "camera.depth");
  ASSERT_TRUE(p.camera.image_size.has_value());
  EXPECT_FALSE(d.camera.image_size.has_value());
  EXPECT_EQ(*p.camera.image_size, (Pair{800, 600}));
  EXPECT_NE(*p.camera.image_size, visforce::kDefaultRenderedImageSize);
  EXPECT_EQ(sc.vision.source, visforce::CameraSource::rendered);
  EXPECT_NE(def.vision.source, visforce::CameraSource::rendered);
  EXPECT_EQ(sc.vision.distortion, (visforce::LensDistortion{-0.25, 0.08, 0.001, -0.0005, 0.002}));
  EXPECT_NE(sc.vision.distortion, def.vision.distortion);
  ASSERT_TRUE(sc.vision.assumed_distortion.has_value());
  EXPECT_FALSE(def.vision.assumed_distortion.has_value());
  EXPECT_EQ(*sc.vision.assumed_distortion, (visforce::LensDistortion{-0.2, 0.05, 0, 0, 0}));
  num(sc.vision.appearance.radius, 0.0125, def.vision.appearance.radius, "target.appearance.radius");
  EXPECT_EQ(sc.vision.appearance.colour, (std::array<double, 3>{0.2, 0.8, 0.4}));
  EXPECT_NE(sc.vision.appearance.colour, def.vision.appearance.colour);
  vec(p.wall.stiffness, {250, 0}, d.wall.stiffness, "wall.stiffness");
  vec(p.wall.rest_point, {0.32, 0.05}, d.wall.rest_point, "wall.rest_point");
  EXPECT_EQ(p.wall.contact, visforce::ContactModel::unilateral);
  EXPECT_NE(d.wall.contact, visforce::ContactModel::unilateral);
  EXPECT_EQ(p.target.kind, visforce::TargetMotionKind::line);
  EXPECT_NE(d.target.kind, visforce::TargetMotionKind::line);
  vec(p.target.position, {0.31, 0.12}, d.target.position, "target.position");
  vec(p.target.velocity, {0.001, 0.02}, d.target.velocity, "target.velocity");
  pair(p.target.interval, {0.5, 2.5}, d.target.interval, "target.interval");
  EXPECT_TRUE(sc.has_disturbance);
  EXPECT_FALSE(def.has_disturbance);
  vec(p.disturbance.force, {0.4, -0.2}, d.disturbance.force, "disturbance.force");
  pair(p.disturbance.interval, {1, 1.75}, d.disturbance.interval, "disturbance.interval");
  num(p.disturbance.frequency, 2.5, d.disturbance.frequency, "disturbance.frequency");
  const auto& c = sc.controller;
  const auto& dc = def.controller;
  num(c.desired_force, 12.5, dc.desired_force, "controller.desired_force");
  num(c.desired_image, 3, dc.desired_image, "controller.desired_image");
  vec(c.K_xi, {0.2, 0.3}, dc.K_xi, "controller.K_xi");
  vec(c.K_p, {2, 0.05}, dc.K_p, "controller.K_p");
  vec(c.K_Fc, {8, 0.2}, dc.K_Fc, "controller.K_Fc");
  EXPECT_EQ(c.target_velocity, visforce::TargetVelocity::unknown);
  EXPECT_NE(dc.target_velocity, visforce::TargetVelocity::unknown);
  vec(sc.q0, {1.2, -1.4}, def.q0, "initial.q");
  vec(sc.dq0, {0.1, -0.05}, def.dq0, "initial.dq");
  const auto& o = sc.simulation;
  const auto& dopt = def.simulation;
  num(o.duration, 3.5, dopt.duration, "simulation.duration");
  num(o.output_rate, 200, dopt.output_rate, "simulation.output_rate");
  EXPECT_EQ(o.integrator, visforce::Integrator::rk4);
  EXPECT_NE(dopt.integrator, visforce::Integrator::rk4);
  num(o.rtol, 1e-7, dopt.rtol, "simulation.rtol");
  num(o.atol, 1e-10, dopt.atol, "simulation.atol");
  num(o.step, 5e-5, dopt.step, "simulation.step");
  EXPECT_EQ(sc.plant_kind, visforce::SimulationPlant::mujoco);
  EXPECT_NE(def.plant_kind, visforce::SimulationPlant::mujoco);
  num(sc.mujoco.timestep, 2e-4, def.mujoco.timestep, "simulation.mujoco_timestep");
  EXPECT_EQ(sc.mujoco.integrator, visforce::MujocoIntegrator::rk4);
  EXPECT_NE(def.mujoco.integrator, visforce::MujocoIntegrator::rk4);
  vec(sc.weights.eps_xi, {1.5, 2}, def.weights.eps_xi, "analysis.eps_xi");
  vec(sc.weights.eps_s, {0.5, 0.02}, def.weights.eps_s, "analysis.eps_s");
  ASSERT_TRUE(sc.gamma.has_value());
  EXPECT_FALSE(def.gamma.has_value());
  EXPECT_EQ(*sc.gamma, 4.25);
  num(o.singular_det, 0.002, dopt.singular_det, "analysis.singular_det");
  pair(sc.region.q1, {-1, 2}, def.region.q1, "analysis.region.q1");
  pair(sc.region.q2, {-2.5, -0.5}, def.region.q2, "analysis.region.q2");
  EXPECT_EQ(sc.region.n, (std::array<int, 2>{21, 11}));
  EXPECT_NE(def.region.n, (std::array<int, 2>{21, 11}));
  num(sc.region.min_det, 0.005, def.region.min_det, "analysis.region.min_det");
  const auto& w = sc.worst_case;
  const auto& dw = def.worst_case;
  pair(w.frequency_range, {0.05, 20}, dw.frequency_range, "analysis.worst_case.frequency_range");
  EXPECT_EQ(w.frequencies, 12);
  EXPECT_NE(dw.frequencies, 12);
  num(w.target_amplitude, 0.004, dw.target_amplitude, "analysis.worst_case.target_amplitude");
  num(w.force_amplitude, 0.3, dw.force_amplitude, "analysis.worst_case.force_amplitude");
  num(w.cycles, 4, dw.cycles, "analysis.worst_case.cycles");
  num(w.min_duration, 1.5, dw.min_duration, "analysis.worst_case.min_duration");
  // sensing: absent by default, so each value is checked against SensingOptions' own defaults.
  ASSERT_TRUE(sc.sensing.has_value());
  EXPECT_FALSE(def.sensing.has_value());
  const visforce::SensingOptions& sn = *sc.sensing;
  const visforce::SensingOptions ds;
  num(sn.control_rate, 500, ds.control_rate, "sensing.control_rate");
  num(sn.camera.rate, 60, ds.camera.rate, "sensing.camera.rate");
  num(sn.camera.latency, 0.02, ds.camera.latency, "sensing.camera.latency");
  num(sn.camera.noise, 0.75, ds.camera.noise, "sensing.camera.noise");
  num(sn.camera.quantization, 0.5, ds.camera.quantization, "sensing.camera.quantization");
  num(sn.camera.dropout, 0.05, ds.camera.dropout, "sensing.camera.dropout");
  num(sn.force_sensor.latency, 0.004, ds.force_sensor.latency, "sensing.force_sensor.latency");
  num(sn.force_sensor.noise, 0.25, ds.force_sensor.noise, "sensing.force_sensor.noise");
  num(sn.force_sensor.cutoff, 40, ds.force_sensor.cutoff, "sensing.force_sensor.cutoff");
  vec(sn.torque_limit, {12, INFINITY}, ds.torque_limit, "sensing.torque_limit");
  EXPECT_EQ(sn.seed, 42u);
  EXPECT_NE(ds.seed, 42u);
  num(sn.divergence_rate, 750, ds.divergence_rate, "sensing.divergence_rate");
}

TEST(ScenarioDump, SineTargetReadsBack) {
  const Scenario sc = load_scenario_text(scenario_to_yaml(load_scenario_text(every_key_sine())));
  EXPECT_EQ(sc.plant.target.kind, visforce::TargetMotionKind::sine);
  EXPECT_EQ(sc.plant.target.amplitude, Vec2(0.002, 0.015));
  EXPECT_EQ(sc.plant.target.frequency, 0.75);
}

// --- the resolved YAML round-trips -----------------------------------------------------------

void expect_round_trip(const std::string& label, const Scenario& sc) {
  const std::string dump1 = visforce::scenario_to_yaml(sc);
  Scenario back;
  try {
    back = load_scenario_text(dump1);
  } catch (const ScenarioError& e) {
    ADD_FAILURE() << label << ": the dump does not load:\n" << joined(e.problems()) << dump1;
    return;
  }
  EXPECT_EQ(visforce::scenario_to_yaml(back), dump1) << label;
  // Values equal exactly (the shortest round-trip representation loses nothing).
  EXPECT_EQ(visforce::scenario_to_json(back), visforce::scenario_to_json(sc)) << label;
  EXPECT_EQ(back.name, sc.name) << label;
  EXPECT_EQ(back.plant.arm.lengths, sc.plant.arm.lengths) << label;
  EXPECT_EQ(back.plant.arm.com, sc.plant.arm.com) << label;
  EXPECT_EQ(back.plant.arm.inertia, sc.plant.arm.inertia) << label;
  EXPECT_EQ(back.plant.arm.gravity, sc.plant.arm.gravity) << label;
  EXPECT_EQ(back.plant.camera.image_size, sc.plant.camera.image_size) << label;
  EXPECT_EQ(back.plant.wall.stiffness, sc.plant.wall.stiffness) << label;
  EXPECT_EQ(back.plant.wall.rest_point, sc.plant.wall.rest_point) << label;
  EXPECT_EQ(back.plant.wall.contact, sc.plant.wall.contact) << label;
  EXPECT_EQ(back.plant.target.kind, sc.plant.target.kind) << label;
  EXPECT_EQ(back.plant.target.position, sc.plant.target.position) << label;
  EXPECT_EQ(back.plant.target.velocity, sc.plant.target.velocity) << label;
  EXPECT_EQ(back.plant.target.interval, sc.plant.target.interval) << label;
  EXPECT_EQ(back.plant.target.amplitude, sc.plant.target.amplitude) << label;
  EXPECT_EQ(back.plant.target.frequency, sc.plant.target.frequency) << label;
  EXPECT_EQ(back.has_disturbance, sc.has_disturbance) << label;
  EXPECT_EQ(back.plant.disturbance.force, sc.plant.disturbance.force) << label;
  EXPECT_EQ(back.plant.disturbance.interval, sc.plant.disturbance.interval) << label;
  EXPECT_EQ(back.controller.desired_force, sc.controller.desired_force) << label;
  EXPECT_EQ(back.controller.desired_image, sc.controller.desired_image) << label;
  EXPECT_EQ(back.controller.K_xi, sc.controller.K_xi) << label;
  EXPECT_EQ(back.controller.K_p, sc.controller.K_p) << label;
  EXPECT_EQ(back.controller.K_Fc, sc.controller.K_Fc) << label;
  EXPECT_EQ(back.controller.target_velocity, sc.controller.target_velocity) << label;
  EXPECT_EQ(back.q0, sc.q0) << label;
  EXPECT_EQ(back.dq0, sc.dq0) << label;
  EXPECT_EQ(back.simulation.duration, sc.simulation.duration) << label;
  EXPECT_EQ(back.simulation.output_rate, sc.simulation.output_rate) << label;
  EXPECT_EQ(back.simulation.integrator, sc.simulation.integrator) << label;
  EXPECT_EQ(back.simulation.rtol, sc.simulation.rtol) << label;
  EXPECT_EQ(back.simulation.atol, sc.simulation.atol) << label;
  EXPECT_EQ(back.simulation.step, sc.simulation.step) << label;
  EXPECT_EQ(back.simulation.singular_det, sc.simulation.singular_det) << label;
  EXPECT_EQ(back.weights.eps_xi, sc.weights.eps_xi) << label;
  EXPECT_EQ(back.weights.eps_s, sc.weights.eps_s) << label;
  EXPECT_EQ(back.gamma, sc.gamma) << label;
}

TEST(ScenarioRoundTrip, FullAndMinimal) {
  expect_round_trip("full", load_scenario_text(kFull));
  expect_round_trip("minimal", load_scenario_text(kMinimal));
}

TEST(ScenarioRoundTrip, ShippedScenarios) {
  for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    if (names_spatial_task(e.path().string())) continue;  // three-dimensional: test_scenario_spatial.cpp
    expect_round_trip(e.path().filename().string(), load_scenario_file(e.path().string()));
  }
}

TEST(ScenarioRoundTrip, AwkwardValuesAndEveryVariant) {
  // Values without a short decimal form, tiny and huge magnitudes, and the other enumerations.
  expect_round_trip("awkward", load_scenario_text(kMinimal, {"arm.lengths=[0.30000000000000004, 0.1]",
                                                             "initial.q=[0.3333333333333333, -2.718281828459045]",
                                                             "initial.dq=[-1e-300, 1e+20]",
                                                             "controller.desired_image=-12.5",
                                                             "arm.gravity=9.81",
                                                             "wall.contact=unilateral",
                                                             "controller.target_velocity=unknown",
                                                             "simulation.integrator=rk4",
                                                             "simulation.step=3e-5",
                                                             "camera.image_size=[640,480]",
                                                             "disturbance.force=[0.1,-0.7]",
                                                             "analysis.gamma=2.92"}));
  std::string sine = mutate(kFull, "  motion: static\n", "  motion: sine\n  amplitude: [0.0, 0.02]\n  frequency: 0.5\n");
  expect_round_trip("sine", load_scenario_text(sine));
}

TEST(ScenarioRoundTrip, DumpStatesTheDefaults) {
  const std::string dump = visforce::scenario_to_yaml(load_scenario_text(kMinimal));
  for (const char* line : {"com: [0.2, 0.1]", "focal_length: 1000", "depth: 0.5", "integrator: dopri5",
                           "interval: [0, 3]", "contact: bilateral", "target_velocity: known"}) {
    EXPECT_NE(dump.find(line), std::string::npos) << "missing \"" << line << "\" in:\n" << dump;
  }
}

}  // namespace
