// Scenario files (issue section 3): strict validation and defaults, tested through
// load_scenario_text / load_scenario_file. The --set overrides are in test_overrides.cpp, the
// resolved YAML's round trip in test_scenario_dump.cpp.
#include <gtest/gtest.h>

#include <numbers>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::load_scenario_file;
using visforce::load_scenario_text;
using visforce::Scenario;
using visforce::ScenarioError;
using namespace visforce::test;

// --- the bases are valid ---------------------------------------------------------------------

TEST(ScenarioLoad, FullBaseIsValidAndReadsEveryKey) {
  const Scenario sc = load_scenario_text(kFull);
  EXPECT_EQ(sc.name, "full_test");
  EXPECT_EQ(sc.plant.arm.inertia[1], 0.0075);
  EXPECT_EQ(sc.plant.camera.image_size.value_or(std::array<double, 2>{0, 0})[0], 640.0);
  EXPECT_EQ(sc.plant.wall.stiffness[0], 200.0);
  EXPECT_EQ(sc.plant.target.position[1], 0.145);
  EXPECT_TRUE(sc.has_disturbance);
  EXPECT_EQ(sc.plant.disturbance.force[1], -0.3);
  EXPECT_EQ(sc.plant.disturbance.interval[0], 1.0);
  EXPECT_EQ(sc.plant.disturbance.interval[1], 1.5);
  EXPECT_EQ(sc.controller.K_Fc[0], 10.0);
  EXPECT_EQ(sc.q0[0], 1.5707963267948966);
  EXPECT_EQ(sc.simulation.step, 1e-4);
  EXPECT_EQ(sc.weights.eps_s[1], 0.01);
  ASSERT_TRUE(sc.gamma.has_value());
  EXPECT_EQ(*sc.gamma, 5.54);
}

TEST(ScenarioLoad, MinimalBaseIsValid) { EXPECT_NO_THROW(load_scenario_text(kMinimal)); }

TEST(ScenarioLoad, EveryShippedScenarioIsValid) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    if (names_spatial_task(e.path().string())) continue;  // three-dimensional: test_scenario_spatial.cpp
    ++n;
    EXPECT_NO_THROW(load_scenario_file(e.path().string())) << e.path();
  }
  EXPECT_GE(n, 3);  // the three paper scenarios of issue section 4
}

// --- one bad input per line ------------------------------------------------------------------

struct BadCase {
  const char* description;
  const char* find;     // text of kFull to replace ("" for none)
  const char* replace;  // its replacement
  std::vector<std::string> overrides;
  const char* key;      // the key path the message must name (with the value, where there is one)
  const char* rule;     // the rule the same message must state
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.description; }

class ScenarioBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioBadInput, IsRejectedNamingTheKeyAndTheRule) {
  const BadCase& c = GetParam();
  const std::string yaml = mutate(kFull, c.find, c.replace);
  const auto problems = problems_of(yaml, c.overrides);
  EXPECT_TRUE(has_problem(problems, c.key, c.rule))
      << "no message names \"" << c.key << "\" with \"" << c.rule << "\"; got:\n" << joined(problems);
}

const BadCase kBadCases[] = {
    // missing required keys and sections
    {"missing_name", "name: full_test\n", "", {}, "name", "missing (required)"},
    {"missing_wall_stiffness", "  stiffness: [200.0, 0.0]\n", "", {}, "wall.stiffness", "missing"},
    {"missing_wall_rest_point", "  rest_point: [0.3, 0.0]\n", "", {}, "wall.rest_point", "missing"},
    {"missing_controller_K_p", "  K_p: [1.0, 0.1]\n", "", {}, "controller.K_p", "missing"},
    {"missing_desired_force", "  desired_force: 18.0\n", "", {}, "controller.desired_force", "missing"},
    {"missing_initial_q", "  q: [1.5707963267948966, -1.5707963267948966]\n", "", {}, "initial.q", "missing"},
    {"missing_duration", "  duration: 10.0\n", "", {}, "simulation.duration", "missing"},
    {"missing_target_position", "  position: [0.3, 0.145]\n", "", {}, "target.position", "missing"},
    {"missing_wall_section", "wall:\n  stiffness: [200.0, 0.0]\n  rest_point: [0.3, 0.0]\n  contact: bilateral\n", "", {}, "wall", "missing (required section)"},
    {"missing_disturbance_force", "  force: [0.5, -0.3]\n", "", {}, "disturbance.force", "missing"},
    // wrong types
    {"string_for_number", "  duration: 10.0\n", "  duration: ten\n", {}, "simulation.duration = ten", "must be a number"},
    {"quoted_number", "  duration: 10.0\n", "  duration: \"10\"\n", {}, "simulation.duration", "must be a number"},
    {"bool_for_number", "  gravity: 0.0\n", "  gravity: true\n", {}, "arm.gravity = true", "must be a number"},
    {"hex_for_number", "  focal_length: 1000.0\n", "  focal_length: 0x3e8\n", {}, "camera.focal_length = 0x3e8", "must be a number"},
    {"scalar_for_pair", "  masses: [1.0, 1.0]\n", "  masses: 1.0\n", {}, "arm.masses = 1.0", "must be a list of 2 numbers"},
    {"list_of_3", "  lengths: [0.3, 0.3]\n", "  lengths: [0.3, 0.3, 0.3]\n", {}, "arm.lengths", "must be a list of 2 numbers"},
    {"list_of_1", "  dq: [0.0, 0.0]\n", "  dq: [0.0]\n", {}, "initial.dq", "must be a list of 2 numbers"},
    {"string_in_pair", "  K_p: [1.0, 0.1]\n", "  K_p: [one, 0.1]\n", {}, "controller.K_p[0] = one", "must be a number"},
    {"list_for_number", "  desired_force: 18.0\n", "  desired_force: [18.0]\n", {}, "controller.desired_force", "must be a number"},
    {"section_not_map", "camera:\n  focal_length: 1000.0\n  depth: 0.5\n  image_size: [640, 480]\n", "camera: 5\n", {}, "camera = 5", "must be a map"},
    {"list_for_name", "name: full_test\n", "name: [a, b]\n", {}, "name", "must be a string"},
    {"name_not_a_folder", "name: full_test\n", "name: ../up\n", {}, "name = ../up", "output folder"},
    // unknown keys: a typo never falls back to a default
    {"unknown_top_level", "name: full_test\n", "name: full_test\ncolour: red\n", {}, "colour", "unknown key"},
    {"typo_arm_mass", "  masses: [1.0, 1.0]\n", "  mass: [1.0, 1.0]\n", {}, "arm.mass", "unknown key"},
    {"typo_controller_Kp", "  K_p: [1.0, 0.1]\n", "  K_p: [1.0, 0.1]\n  Kp: [1.0, 0.1]\n", {}, "controller.Kp", "unknown key"},
    {"key_not_a_name", "  rtol: 1.0e-9\n", "  rtol: 1.0e-9\n  ? [a, b]\n  : 1\n", {}, "simulation: the key [a, b]", "is not a name"},
    {"typo_simulation_key", "  rtol: 1.0e-9\n", "  r_tol: 1.0e-9\n", {}, "simulation.r_tol", "unknown key"},
    {"duplicate_key", "  masses: [1.0, 1.0]\n", "  masses: [1.0, 1.0]\n  masses: [2.0, 2.0]\n", {}, "arm.masses", "more than once"},
    // non-positive physical parameters
    {"zero_length", "  lengths: [0.3, 0.3]\n", "  lengths: [0.0, 0.3]\n", {}, "arm.lengths[0] = 0", "must be > 0"},
    {"negative_mass", "  masses: [1.0, 1.0]\n", "  masses: [1.0, -1.0]\n", {}, "arm.masses[1] = -1", "must be > 0"},
    {"zero_inertia", "  inertia: [0.0075, 0.0075]\n", "  inertia: [0.0, 0.0075]\n", {}, "arm.inertia[0] = 0", "must be > 0"},
    {"negative_gravity", "  gravity: 0.0\n", "  gravity: -9.81\n", {}, "arm.gravity = -9.81", "must be >= 0"},
    {"zero_focal_length", "  focal_length: 1000.0\n", "  focal_length: 0\n", {}, "camera.focal_length = 0", "must be > 0"},
    {"negative_depth", "  depth: 0.5\n", "  depth: -0.5\n", {}, "camera.depth = -0.5", "must be > 0"},
    {"zero_image_side", "  image_size: [640, 480]\n", "  image_size: [640, 0]\n", {}, "camera.image_size[1] = 0", "must be > 0"},
    {"zero_k_ex", "  stiffness: [200.0, 0.0]\n", "  stiffness: [0.0, 0.0]\n", {}, "wall.stiffness[0] = 0", "must be > 0"},
    {"negative_k_ey", "  stiffness: [200.0, 0.0]\n", "  stiffness: [200.0, -1.0]\n", {}, "wall.stiffness[1] = -1", "must be >= 0"},
    {"zero_K_xi", "  K_xi: [0.1, 0.1]\n", "  K_xi: [0.1, 0.0]\n", {}, "controller.K_xi[1] = 0", "must be > 0"},
    {"negative_K_p", "  K_p: [1.0, 0.1]\n", "  K_p: [-1.0, 0.1]\n", {}, "controller.K_p[0] = -1", "must be > 0"},
    {"zero_K_Fc", "  K_Fc: [10.0, 0.1]\n", "  K_Fc: [10.0, 0]\n", {}, "controller.K_Fc[1] = 0", "must be > 0"},
    {"zero_eps_xi", "  eps_xi: [2.0, 2.0]\n", "  eps_xi: [0.0, 2.0]\n", {}, "analysis.eps_xi[0] = 0", "must be > 0"},
    {"negative_eps_s", "  eps_s: [0.25, 0.01]\n", "  eps_s: [0.25, -0.01]\n", {}, "analysis.eps_s[1] = -0.01", "must be > 0"},
    {"zero_gamma", "  gamma: 5.54\n", "  gamma: 0\n", {}, "analysis.gamma = 0", "must be > 0"},
    {"com_beyond_link", "  com: [0.15, 0.15]\n", "  com: [0.5, 0.15]\n", {}, "arm.com[0] = 0.5", "must lie in [0, lengths[0] = 0.3]"},
    {"negative_com", "  com: [0.15, 0.15]\n", "  com: [0.15, -0.01]\n", {}, "arm.com[1] = -0.01", "must lie in [0"},
    // NaN and Inf
    {"nan_mass", "  masses: [1.0, 1.0]\n", "  masses: [1.0, .nan]\n", {}, "arm.masses[1] = .nan", "must be finite"},
    {"NaN_force", "  desired_force: 18.0\n", "  desired_force: .NaN\n", {}, "controller.desired_force = .NaN", "must be finite"},
    {"inf_duration", "  duration: 10.0\n", "  duration: .inf\n", {}, "simulation.duration = .inf", "must be finite"},
    {"minus_inf_rest_point", "  rest_point: [0.3, 0.0]\n", "  rest_point: [-.inf, 0.0]\n", {}, "wall.rest_point[0] = -.inf", "must be finite"},
    {"overflowing_number", "  depth: 0.5\n", "  depth: 1e400\n", {}, "camera.depth = 1e400", "out of range"},
    {"overflowing_number_in_pair", "  K_p: [1.0, 0.1]\n", "  K_p: [1.0, -1e400]\n", {}, "controller.K_p[1] = -1e400", "out of range"},
    {"fractional_image_side", "  image_size: [640, 480]\n", "  image_size: [640.5, 480]\n", {}, "camera.image_size[0] = 640.5", "must be a whole number of pixels"},
    // simulation settings
    {"zero_duration", "  duration: 10.0\n", "  duration: 0\n", {}, "simulation.duration = 0", "must be > 0"},
    {"negative_duration", "  duration: 10.0\n", "  duration: -1\n", {}, "simulation.duration = -1", "must be > 0"},
    {"zero_output_rate", "  output_rate: 1000\n", "  output_rate: 0\n", {}, "simulation.output_rate = 0", "must be > 0"},
    {"negative_output_rate", "  output_rate: 1000\n", "  output_rate: -100\n", {}, "simulation.output_rate = -100", "must be > 0"},
    {"rtol_not_below_one", "  rtol: 1.0e-9\n", "  rtol: 1.5\n", {}, "simulation.rtol = 1.5", "must be in (0, 1)"},
    {"zero_atol", "  atol: 1.0e-12\n", "  atol: 0\n", {}, "simulation.atol = 0", "must be > 0"},
    {"zero_step", "  step: 1.0e-4\n", "  step: 0\n", {}, "simulation.step = 0", "must be > 0"},
    {"zero_singular_det", "", "", {"analysis.singular_det=0"}, "analysis.singular_det = 0", "must be > 0"},
    {"negative_singular_det", "", "", {"analysis.singular_det=-0.001"}, "analysis.singular_det = -0.001", "must be > 0"},
    // analysis.region.min_det defaults to analysis.singular_det: the default is judged as a value given.
    {"negative_singular_det_as_min_det", "", "", {"analysis.singular_det=-0.001"}, "analysis.region.min_det = -0.001",
     "must be >= 0"},
    // enumerations
    {"integrator_euler", "  integrator: dopri5\n", "  integrator: euler\n", {}, "simulation.integrator = euler", "must be one of dopri5 | rk4"},
    {"contact_sticky", "  contact: bilateral\n", "  contact: sticky\n", {}, "wall.contact = sticky", "must be one of bilateral | unilateral"},
    {"motion_circle", "  motion: static\n", "  motion: circle\n", {}, "target.motion = circle", "must be one of static | line | sine"},
    {"target_velocity_maybe", "  target_velocity: known\n", "  target_velocity: maybe\n", {}, "controller.target_velocity = maybe", "must be one of known | unknown"},
    // target motion and intervals
    {"line_interval_reversed", "  motion: static\n", "  motion: line\n  velocity: [0.0, 0.05]\n  interval: [2.0, 1.0]\n", {}, "target.interval = [2, 1]", "must satisfy 0 <= t0 < t1"},
    {"line_interval_empty", "  motion: static\n", "  motion: line\n  velocity: [0.0, 0.05]\n  interval: [1.0, 1.0]\n", {}, "target.interval = [1, 1]", "must satisfy 0 <= t0 < t1"},
    {"disturbance_interval_reversed", "  interval: [1.0, 1.5]\n", "  interval: [1.5, 1.0]\n", {}, "disturbance.interval = [1.5, 1]", "must satisfy 0 <= t0 < t1"},
    {"disturbance_interval_negative", "  interval: [1.0, 1.5]\n", "  interval: [-1.0, 1.5]\n", {}, "disturbance.interval = [-1, 1.5]", "must satisfy 0 <= t0 < t1"},
    {"line_without_velocity", "  motion: static\n", "  motion: line\n", {}, "target.velocity", "missing"},
    {"velocity_with_static", "  motion: static\n", "  motion: static\n  velocity: [0.0, 0.05]\n", {}, "target.velocity", "only allowed with motion: line"},
    {"interval_with_static", "  motion: static\n", "  motion: static\n  interval: [0.0, 1.0]\n", {}, "target.interval", "only allowed with motion: line"},
    {"amplitude_with_line", "  motion: static\n", "  motion: line\n  velocity: [0.0, 0.05]\n  amplitude: [0.0, 0.01]\n", {}, "target.amplitude", "only allowed with motion: sine"},
    {"sine_zero_frequency", "  motion: static\n", "  motion: sine\n  amplitude: [0.0, 0.01]\n  frequency: 0\n", {}, "target.frequency = 0", "must be > 0"},
    {"sine_without_frequency", "  motion: static\n", "  motion: sine\n  amplitude: [0.0, 0.01]\n", {}, "target.frequency", "missing"},
    // the path target and its segments
    {"path_without_segments", "  motion: static\n", "  motion: path\n", {}, "target.segments", "missing (required with motion: path)"},
    {"path_empty_segments", "  motion: static\n", "  motion: path\n  segments: []\n", {}, "target.segments", "must be a list of one or more segments"},
    {"path_segments_a_map", "  motion: static\n", "  motion: path\n  segments: {motion: line}\n", {}, "target.segments", "must be a list of one or more segments"},
    {"start_with_static", "  motion: static\n", "  motion: static\n  start: 1.0\n", {}, "target.start", "only allowed with motion: path"},
    {"path_negative_start", "  motion: static\n", "  motion: path\n  start: -1\n  segments: [{motion: static, duration: 1}]\n", {}, "target.start = -1", "must be >= 0"},
    {"segment_without_motion", "  motion: static\n", "  motion: path\n  segments: [{duration: 1}]\n", {}, "target.segments[0].motion", "missing"},
    {"segment_unknown_motion", "  motion: static\n", "  motion: path\n  segments: [{motion: spiral, duration: 1}]\n", {}, "target.segments[0].motion = spiral", "must be one of static | line | circle"},
    {"segment_zero_duration", "  motion: static\n", "  motion: path\n  segments: [{motion: static, duration: 1}, {motion: line, velocity: [0, 1], duration: 0}]\n", {}, "target.segments[1].duration = 0", "must be > 0"},
    {"segment_line_without_velocity", "  motion: static\n", "  motion: path\n  segments: [{motion: line, duration: 1}]\n", {}, "target.segments[0].velocity", "missing"},
    {"segment_line_with_centre", "  motion: static\n", "  motion: path\n  segments: [{motion: line, velocity: [0, 1], duration: 1, centre: [0, 1]}]\n", {}, "target.segments[0].centre", "only allowed with motion: circle"},
    {"segment_circle_zero_centre", "  motion: static\n", "  motion: path\n  segments: [{motion: circle, centre: [0, 0], angular_velocity: 1, turns: 1}]\n", {}, "target.segments[0].centre = [0, 0]", "must not be [0, 0]"},
    {"segment_circle_zero_rate", "  motion: static\n", "  motion: path\n  segments: [{motion: circle, centre: [0, 0.1], angular_velocity: 0, turns: 1}]\n", {}, "target.segments[0].angular_velocity = 0", "must not be 0"},
    {"segment_circle_turns_and_duration", "  motion: static\n", "  motion: path\n  segments: [{motion: circle, centre: [0, 0.1], angular_velocity: 1, turns: 1, duration: 2}]\n", {}, "target.segments[0].duration = 2", "exactly one of duration and turns"},
    {"segment_circle_neither", "  motion: static\n", "  motion: path\n  segments: [{motion: circle, centre: [0, 0.1], angular_velocity: 1}]\n", {}, "target.segments[0].duration", "missing (required: or turns"},
    {"segment_unknown_key", "  motion: static\n", "  motion: path\n  segments: [{motion: static, duration: 1, speed: 2}]\n", {}, "target.segments[0].speed", "unknown key"},
    // Assumption 1 at q(0)
    {"singular_stretched_q0", "  q: [1.5707963267948966, -1.5707963267948966]\n", "  q: [0.5, 0.0]\n", {}, "initial.q = [0.5, 0]", "Assumption 1"},
    {"singular_folded_q0", "  q: [1.5707963267948966, -1.5707963267948966]\n", "  q: [0.5, 3.141592653589793]\n", {}, "initial.q", "det J_p"},
    // malformed YAML
    {"malformed_yaml", "name: full_test\n", "name: [unclosed\n", {}, "not valid YAML", "line"},
    // --set overrides
    {"set_negative_mass", "", "", {"arm.masses[1]=-1"}, "arm.masses[1] = -1", "must be > 0"},
    {"set_bad_type", "", "", {"simulation.duration=abc"}, "simulation.duration = abc", "must be a number"},
    {"set_list_of_1", "", "", {"controller.K_p=[5]"}, "controller.K_p = [5]", "must be a list of 2 numbers"},
    {"set_unknown_key", "", "", {"controller.Kp=[5,2.5]"}, "controller.Kp", "unknown key"},
    {"set_bad_path", "", "", {"arm..masses=1"}, "--set arm..masses", "not a key path"},
    {"set_bad_path_bracket", "", "", {"arm.masses[x]=1"}, "--set arm.masses[x]", "not a key path"},
    {"set_index_out_of_range", "", "", {"arm.masses[2]=1"}, "--set arm.masses[2]", "has no element 2"},
    {"set_index_on_scalar", "", "", {"arm.gravity[0]=1"}, "--set arm.gravity[0]", "has no element 0"},
    {"set_under_a_value", "", "", {"name.first=x"}, "--set name.first", "lies under a value"},
    {"set_without_equals", "", "", {"arm.masses"}, "--set arm.masses", "KEY=VALUE"},
    {"set_bad_yaml", "", "", {"arm.masses=[1,"}, "--set arm.masses", "not valid YAML"},
    // an empty value would read as "absent" and so remove the key
    {"set_empty_value", "", "", {"name="}, "--set name = \"\"", "empty value: must be given"},
    {"set_blank_value", "", "", {"arm.gravity=  "}, "--set arm.gravity = \"  \"", "empty value: must be given"},
    {"set_null_value", "", "", {"controller.K_p=~"}, "--set controller.K_p = \"~\"", "empty value: must be given"},
};

std::string case_name(const ::testing::TestParamInfo<BadCase>& info) {
  std::string s = info.param.description;
  for (char& ch : s) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return s;
}

INSTANTIATE_TEST_SUITE_P(Table, ScenarioBadInput, ::testing::ValuesIn(kBadCases), case_name);

// --- several errors at once ------------------------------------------------------------------

TEST(ScenarioErrors, AllProblemsOfAFileAreReportedTogether) {
  std::string yaml = kFull;
  yaml = mutate(yaml, "  masses: [1.0, 1.0]\n", "  masses: [1.0, -1.0]\n");
  yaml = mutate(yaml, "  focal_length: 1000.0\n", "  focal_length: 0\n");
  yaml = mutate(yaml, "  K_p: [1.0, 0.1]\n", "");
  yaml = mutate(yaml, "  integrator: dopri5\n", "  integrator: euler\n");
  yaml = mutate(yaml, "  gamma: 5.54\n", "  gamma: 5.54\n  gama: 1\n");
  const auto problems = problems_of(yaml);
  EXPECT_TRUE(has_problem(problems, "arm.masses[1] = -1", "must be > 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "camera.focal_length = 0", "must be > 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.K_p", "missing")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "simulation.integrator = euler", "must be one of")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "analysis.gama", "unknown key")) << joined(problems);
  // Exactly these five: no duplicates, and no follow-on errors from the bad values.
  EXPECT_EQ(problems.size(), 5u) << joined(problems);
}

// A path's segments chain from the target's position; a circle's turns are its duration, which the
// dump writes and reads back.
TEST(ScenarioTarget, APathsCircleTurnsAreItsDurationAndTheDumpReadsBack) {
  const std::string yaml = mutate(kFull, "  motion: static\n",
                                  "  motion: path\n  start: 0.5\n  segments:\n"
                                  "    - {motion: line, velocity: [0.0, 0.04], duration: 2.0}\n"
                                  "    - {motion: circle, centre: [0.03, 0.0], angular_velocity: -1.25, turns: 2}\n");
  const Scenario sc = load_scenario_text(yaml);
  const TargetMotion& m = sc.plant.target;
  ASSERT_EQ(m.kind, TargetMotionKind::path);
  ASSERT_EQ(m.segments.size(), 2u);
  EXPECT_EQ(m.segments[1].duration, 4.0 * std::numbers::pi / 1.25);
  EXPECT_EQ(m.segments[1].start_time, 2.5);
  EXPECT_EQ(m.segments[1].start_position, m.position + Vec2(0.0, 0.08));
  const Scenario again = load_scenario_text(scenario_to_yaml(sc));
  ASSERT_EQ(again.plant.target.segments.size(), 2u);
  for (double t : {0.0, 0.7, 2.5, 3.3, 9.0, 20.0}) {
    EXPECT_EQ(again.plant.target.position_at(t), m.position_at(t)) << t;
    EXPECT_EQ(again.plant.target.velocity_at(t), m.velocity_at(t)) << t;
  }
}

// The list of an unknown key's message is the section's whole format, whatever was read: with a
// static target the line's and the sine's keys are still allowed names (with their motion).
TEST(ScenarioErrors, UnknownKeyListsEveryKeyOfTheSection) {
  const auto problems = problems_of(mutate(kFull, "  motion: static\n", "  motion: static\n  speed: [0, 1]\n"));
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "target.speed",
                          "unknown key (expected one of: motion, position, velocity, interval, amplitude, frequency, start, segments, "
                          "appearance)"))
      << joined(problems);
}

TEST(ScenarioErrors, EmptyFileReportsEveryRequiredSection) {
  const auto problems = problems_of("");
  for (const char* key : {"name", "wall", "target", "controller", "initial", "simulation"}) {
    EXPECT_TRUE(has_problem(problems, key, "missing")) << key << "\n" << joined(problems);
  }
}

TEST(ScenarioErrors, TopLevelNotAMapIsReported) {
  const auto problems = problems_of("- a\n- b\n");
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_NE(problems[0].find("must be a map"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("top level"), std::string::npos) << problems[0];
}

TEST(ScenarioErrors, BadMotionDoesNotMisreportItsKnownKeys) {
  // With an invalid motion, velocity and interval are still known keys: the only problem is the
  // motion itself, never "target.velocity: unknown key".
  const std::string yaml =
      mutate(kFull, "  motion: static\n", "  motion: circle\n  velocity: [0.0, 0.05]\n  interval: [0.0, 1.0]\n");
  const auto problems = problems_of(yaml);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "target.motion = circle", "must be one of")) << joined(problems);
}

TEST(ScenarioErrors, SingularInitialPoseExplainsAssumption1) {
  const std::string yaml =
      mutate(kFull, "  q: [1.5707963267948966, -1.5707963267948966]\n", "  q: [0.5, 0.0]\n");
  const auto problems = problems_of(yaml);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  const std::string& p = problems[0];
  for (const char* part : {"initial.q = [0.5, 0]", "J_p is singular", "det J_p", "sin q2", "Assumption 1"}) {
    EXPECT_NE(p.find(part), std::string::npos) << "missing \"" << part << "\" in: " << p;
  }
}

TEST(ScenarioErrors, SingularityThresholdIsAnalysisSingularDet) {
  // q2 = 0.1: |det J_p| = 0.3 * 0.3 * sin 0.1 ≈ 8.99e-3 m^2, above the default 1e-3 and below 1e-2.
  const std::string yaml = mutate(kFull, "  q: [1.5707963267948966, -1.5707963267948966]\n", "  q: [0.5, 0.1]\n");
  EXPECT_NO_THROW(load_scenario_text(yaml));
  const auto problems = problems_of(yaml, {"analysis.singular_det=1e-2"});
  EXPECT_TRUE(has_problem(problems, "initial.q", "Assumption 1")) << joined(problems);
}

TEST(ScenarioErrors, MissingFileNamesThePath) {
  const std::string path = source_dir() + "/scenarios/does_not_exist.yaml";
  try {
    load_scenario_file(path);
    FAIL() << "a missing file was accepted";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_NE(e.problems()[0].find("does_not_exist.yaml"), std::string::npos) << e.problems()[0];
  }
}

TEST(ScenarioErrors, ErrorWhatIsTheFirstProblem) {
  try {
    load_scenario_text(mutate(kFull, "  masses: [1.0, 1.0]\n", "  masses: [1.0, -1.0]\n"));
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_FALSE(e.problems().empty());
    EXPECT_EQ(std::string(e.what()), e.problems().front());
  }
}

// --- defaults --------------------------------------------------------------------------------

TEST(ScenarioDefaults, AreFilledIn) {
  const Scenario sc = load_scenario_text(kMinimal);
  const auto& a = sc.plant.arm;
  // com = l / 2 and inertia = m l^2 / 12 of the file's lengths and masses (not the built-ins).
  EXPECT_DOUBLE_EQ(a.com[0], 0.2);
  EXPECT_DOUBLE_EQ(a.com[1], 0.1);
  EXPECT_DOUBLE_EQ(a.inertia[0], 2.0 * 0.4 * 0.4 / 12.0);
  EXPECT_DOUBLE_EQ(a.inertia[1], 3.0 * 0.2 * 0.2 / 12.0);
  EXPECT_EQ(a.gravity, 0.0);
  EXPECT_EQ(sc.plant.camera.focal_length, 1000.0);
  EXPECT_EQ(sc.plant.camera.depth, 0.5);
  EXPECT_FALSE(sc.plant.camera.image_size.has_value());
  EXPECT_EQ(sc.plant.wall.contact, visforce::ContactModel::bilateral);
  // The line's interval defaults to [0, duration].
  EXPECT_EQ(sc.plant.target.interval[0], 0.0);
  EXPECT_EQ(sc.plant.target.interval[1], 3.0);
  EXPECT_FALSE(sc.has_disturbance);
  EXPECT_EQ(sc.controller.desired_image, 0.0);
  EXPECT_EQ(sc.controller.target_velocity, visforce::TargetVelocity::known);
  EXPECT_EQ(sc.dq0, visforce::Vec2(0.0, 0.0));
  EXPECT_EQ(sc.simulation.integrator, visforce::Integrator::dopri5);
  EXPECT_EQ(sc.simulation.rtol, 1e-9);
  EXPECT_EQ(sc.simulation.atol, 1e-12);
  EXPECT_EQ(sc.simulation.output_rate, 1000.0);
  EXPECT_EQ(sc.weights.eps_xi, visforce::Vec2(1.0, 1.0));
  EXPECT_EQ(sc.weights.eps_s, visforce::Vec2(1.0, 1.0));
  EXPECT_FALSE(sc.gamma.has_value());
}

TEST(ScenarioDefaults, ControllerModelIsACopyOfThePlant) {
  const Scenario sc = load_scenario_text(kMinimal);
  EXPECT_EQ(sc.controller.arm.lengths, sc.plant.arm.lengths);
  EXPECT_EQ(sc.controller.arm.masses, sc.plant.arm.masses);
  EXPECT_EQ(sc.controller.arm.com, sc.plant.arm.com);
  EXPECT_EQ(sc.controller.arm.inertia, sc.plant.arm.inertia);
  EXPECT_EQ(sc.controller.k_ex, 150.0);
  EXPECT_EQ(sc.controller.camera.focal_length, sc.plant.camera.focal_length);
  EXPECT_EQ(sc.controller.camera.depth, sc.plant.camera.depth);
  EXPECT_EQ(sc.controller.target.velocity, sc.plant.target.velocity);
}

TEST(ScenarioDefaults, DisturbanceIntervalSpansTheDuration) {
  const Scenario sc = load_scenario_text(kMinimal + "disturbance:\n  force: [1.0, 0.0]\n");
  EXPECT_TRUE(sc.has_disturbance);
  EXPECT_EQ(sc.plant.disturbance.interval[0], 0.0);
  EXPECT_EQ(sc.plant.disturbance.interval[1], 3.0);
}

}  // namespace
