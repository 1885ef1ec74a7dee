// The command line on bad input: exit 2, a message naming the key, the value and the rule, and
// nothing written; and `visforce validate`.
// Each test works in a fresh temporary folder: the binary runs with work/ as its current
// directory, its stdout and stderr go to files beside work/, so "writes nothing" means that
// work/ holds exactly what the test put there.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// --- bad input: exit 2, a message naming the key on stderr, nothing written ------------------

struct BadInvocation {
  const char* description;
  std::vector<std::string> args;  // "@S/" is replaced by the scenarios folder
  const char* message;            // stderr must contain this
};

void PrintTo(const BadInvocation& b, std::ostream* os) { *os << b.description; }

class CliBadInput : public CliTest, public ::testing::WithParamInterface<BadInvocation> {};

TEST_P(CliBadInput, ExitsTwoNamesTheProblemAndWritesNothing) {
  // Two broken files next to the binary's working directory.
  std::string typo = read_text(scenario_path("paper_stability"));
  const auto pos = typo.find("  masses:");
  ASSERT_NE(pos, std::string::npos);
  typo.replace(pos, 9, "  mass:");
  write_text(work() / "typo.yaml", typo);
  write_text(work() / "malformed.yaml", "name: [unclosed\narm: {\n");
  const auto before = listing();

  std::vector<std::string> args;
  for (std::string a : GetParam().args) {
    if (a.rfind("@S/", 0) == 0) a = (kScenarios / a.substr(3)).string();
    args.push_back(a);
  }
  const CliResult r = run(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << "stderr:\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout:\n" << r.out;
  EXPECT_FALSE(fs::exists(work() / "res"));
  EXPECT_FALSE(fs::exists(work() / "out"));
  EXPECT_EQ(listing(), before);
}

const BadInvocation kBadInvocations[] = {
    {"unknown_key_in_file", {"run", "typo.yaml", "--out", "res"}, "arm.mass: unknown key"},
    {"unknown_key_via_set", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "controller.Kp=[1,1]"}, "controller.Kp: unknown key"},
    {"negative_mass_via_set", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "arm.masses[1]=-1"}, "arm.masses[1] = -1: must be > 0"},
    {"negative_mass_default_out", {"run", "@S/paper_stability.yaml", "--set", "arm.masses[1]=-1"}, "arm.masses[1] = -1"},
    {"set_index_out_of_range", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "arm.masses[2]=1"}, "arm.masses[2]"},
    {"singular_start_via_set", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "initial.q=[0.5,0]"}, "initial.q = [0.5, 0]"},
    {"missing_file", {"run", "nofile.yaml", "--out", "res"}, "nofile.yaml"},
    {"malformed_yaml", {"run", "malformed.yaml", "--out", "res"}, "not valid YAML"},
    {"bad_flag", {"run", "@S/paper_stability.yaml", "--out", "res", "--bogus"}, "--bogus"},
    {"missing_scenario_argument", {"run", "--out", "res"}, "scenario"},
    {"no_subcommand", {}, "subcommand"},
    // CLI11 reads an unknown subcommand as a stray positional and reports the missing subcommand.
    {"unknown_subcommand", {"simulate", "@S/paper_stability.yaml"}, "subcommand"},
    {"dump_of_bad_scenario", {"run", "typo.yaml", "--dump-scenario"}, "arm.mass"},
    {"validate_typo", {"validate", "typo.yaml"}, "arm.mass: unknown key"},
    {"validate_zero_duration", {"validate", "@S/paper_l2_gain_a.yaml", "--set", "simulation.duration=0"}, "simulation.duration = 0: must be > 0"},
    {"fractional_force_latency_via_set",
     {"run", "@S/paper_l2_gain_a.yaml", "--out", "res", "--set", "sensing.control_rate=1000", "--set",
      "sensing.force_sensor.latency=0.0015"},
     "sensing.force_sensor.latency = 0.0015: must be a whole number of control periods"},
    // The rendered camera's frames are the sampled loop's: without `sensing` there is no camera rate.
    {"rendered_without_sensing", {"run", "@S/paper_l2_gain_a.yaml", "--out", "res", "--set", "camera.source=rendered"},
     "camera.source = rendered: needs a `sensing` section"},
    {"rendered_image_too_small", {"run", "@S/vision_30hz.yaml", "--out", "res", "--set", "camera.image_size=[8,8]"},
     "camera.image_size[0] = 8: must be in [16, 4096] px"},
#if !VISFORCE_HAS_MUJOCO
    // A build without the mujoco layer refuses what needs it, naming the key, the value and the option.
    {"mujoco_not_built", {"run", "@S/paper_stability.yaml", "--out", "res", "--set", "simulation.plant=mujoco"},
     "simulation.plant = mujoco: needs visforce built with VISFORCE_WITH_MUJOCO=ON (this build has it OFF)"},
    {"export_mjcf_not_built", {"export-mjcf", "@S/paper_stability.yaml", "--out", "res"},
     "export-mjcf: needs visforce built with VISFORCE_WITH_MUJOCO=ON (this build has it OFF)"},
#endif
#if !VISFORCE_HAS_VISION
    {"rendered_not_built", {"run", "@S/vision_30hz.yaml", "--out", "res"},
     "camera.source = rendered: needs visforce built with VISFORCE_WITH_VISION=ON (this build has it OFF)"},
#endif
    {"validate_missing_file", {"validate", "nofile.yaml"}, "nofile.yaml"},
    {"validate_malformed", {"validate", "malformed.yaml"}, "not valid YAML"},
    // The certificates are of the analytic model: on the MuJoCo plant they are refused, never silently analytic.
    {"certify_on_mujoco", {"certify", "@S/paper_l2_gain_a.yaml", "--out", "res", "--set", "simulation.plant=mujoco"},
     "simulation.plant = mujoco: certify simulates the analytic plant"},
    // The margins are those of the sampled loop, linearised on the analytic model, at a reachable equilibrium.
    {"margins_without_sensing", {"margins", "@S/paper_l2_gain_a.yaml", "--out", "res"}, "sensing: missing"},
    {"margins_on_mujoco", {"margins", "@S/camera_30hz.yaml", "--out", "res", "--set", "simulation.plant=mujoco"},
     "simulation.plant = mujoco: the margins are of the analytic model"},
    {"margins_out_of_reach", {"margins", "@S/camera_30hz.yaml", "--out", "res", "--set", "target.position=[0.3,0.9]"},
     "is out of the arm's reach"},
    {"margins_incommensurate_rates",
     {"margins", "@S/camera_30hz.yaml", "--out", "res", "--set", "sensing.camera.rate=29.97"},
     "no common period of at most 1 s"},
    {"margins_bad_map", {"margins", "@S/camera_30hz.yaml", "--out", "res", "--set", "analysis.margins.n_rates=0"},
     "analysis.margins.n_rates = 0"},
    {"margins_negative_latency",
     {"margins", "@S/camera_30hz.yaml", "--out", "res", "--set", "analysis.margins.latencies=[-0.1,0.1]"},
     "analysis.margins.latencies[0] = -0.1: must be >= 0"},
    // The estimated loop's margins use the observer's steady-state gain, which must exist.
    {"margins_observer_without_steady_state",
     {"margins", "@S/camera_30hz.yaml", "--out", "res", "--set", "controller.target_velocity=estimated", "--set",
      "controller.observer.process_noise=1e-40"},
     "controller.observer.process_noise = 1e-40 against measurement_noise = 5e-05 m: the Kalman gain"},
};

INSTANTIATE_TEST_SUITE_P(Table, CliBadInput, ::testing::ValuesIn(kBadInvocations),
                         [](const ::testing::TestParamInfo<BadInvocation>& info) { return std::string(info.param.description); });

TEST_F(CliTest, EveryProblemIsPrintedOnItsOwnLine) {
  const CliResult r = run({"validate", scenario_path("paper_stability"), "--set", "arm.masses[0]=0", "--set",
                           "camera.depth=-1", "--set", "simulation.integrator=euler"});
  EXPECT_EQ(r.status, 2);
  for (const char* m : {"arm.masses[0] = 0", "camera.depth = -1", "simulation.integrator = euler"}) {
    EXPECT_NE(r.err.find(m), std::string::npos) << m << "\nstderr:\n" << r.err;
  }
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
}

// --- validate --------------------------------------------------------------------------------

TEST_F(CliTest, ValidateAcceptsEveryShippedScenarioAndWritesNothing) {
  std::vector<std::string> names = shipped_scenarios();
  // A URDF arm's scenarios need the robot layer (VISFORCE_WITH_URDF).
  if (VISFORCE_HAS_URDF) {
    const auto urdf = shipped_scenarios(true);
    EXPECT_FALSE(urdf.empty());
    names.insert(names.end(), urdf.begin(), urdf.end());
    const auto spatial = shipped_scenarios(false, true);
    EXPECT_FALSE(spatial.empty());
    names.insert(names.end(), spatial.begin(), spatial.end());
  }
  for (const auto& name : names) {
    const CliResult r = run({"validate", scenario_path(name)});
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(listing().empty());
}

}  // namespace
