// --dump-scenario's text (scenario_to_yaml): reading it back gives the same scenario, and dumping
// that again gives the same bytes, for the shipped scenarios and for a hand-written scenario with
// every key set to a value other than its default (tests/io/every_key.yaml).
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::load_scenario_file;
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
  EXPECT_EQ(*p.camera.image_size, (Pair{640, 480}));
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
}

TEST(ScenarioDump, SineTargetReadsBack) {
  const Scenario sc = load_scenario_text(scenario_to_yaml(load_scenario_text(every_key_sine())));
  EXPECT_EQ(sc.plant.target.kind, visforce::TargetMotionKind::sine);
  EXPECT_EQ(sc.plant.target.amplitude, Vec2(0.002, 0.015));
  EXPECT_EQ(sc.plant.target.frequency, 0.75);
}

}  // namespace
