// arm: {urdf: ...}: a planar URDF arm in a scenario: the path relative to the scenario file, the keys
// that then have one entry per joint, the dump's round trip, and every refusal naming its key.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_texts.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

using test::has_problem;
using test::joined;
using test::mutate;
using test::problems_of;
using test::source_dir;

const std::string kThreeLink = source_dir() + "/scenarios/three_link_planar.yaml";

std::string three_link_text() {
  std::ifstream in(kThreeLink);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The scenario text is read against the current folder: name the model by its absolute path.
  return mutate(text, "urdf: ../models/three_link_planar.urdf", "urdf: " + source_dir() + "/models/three_link_planar.urdf");
}

#if VISFORCE_HAS_URDF

TEST(ScenarioUrdfArm, RelativePathIsTheScenarioFilesFolders) {
  const Scenario sc = load_scenario_file(kThreeLink);
  ASSERT_TRUE(sc.urdf_arm);
  const UrdfArm& u = *sc.urdf_arm;
  EXPECT_EQ(u.robot.urdf, std::filesystem::path(source_dir()) / "models" / "three_link_planar.urdf");
  EXPECT_EQ(u.dof, 3);
  EXPECT_EQ(u.robot.tip, "link3");
  EXPECT_EQ(u.robot.camera, "camera_optical");
  EXPECT_EQ(u.robot.gravity, Eigen::Vector3d(0, -9.81, 0));  // arm.gravity: 9.81 along −Y_w
  EXPECT_EQ(u.K_xi, Eigen::Vector3d(0.1, 0.1, 0.1));
  EXPECT_EQ(u.K_p, Eigen::Vector3d(1.0, 0.5, 0.2));
  EXPECT_EQ(u.q0, Eigen::Vector3d(0.2, 1.0, -1.1));
  EXPECT_EQ(u.dq0, Eigen::Vector3d::Zero());
  EXPECT_EQ(u.eps_xi, Eigen::Vector3d::Ones());  // analysis.eps_xi's default, one per joint
}

TEST(ScenarioUrdfArm, GravityAsAVectorAndFramesDefaultToTheTip) {
  std::string text = mutate(three_link_text(), "gravity: 9.81", "gravity: [0, 0, -9.81]");
  text = mutate(text, "  tool: tool\n  camera: camera_optical\n", "");
  // Without named frames both are the tip's (link3): its z is +Z_w, not a camera looking at the plane.
  EXPECT_TRUE(has_problem(problems_of(text), "arm.camera = ", "optical axis is (0, 0, 1)")) << joined(problems_of(text));
  const Scenario sc = load_scenario_text(mutate(text, "tip: link3", "tip: link3\n  camera: camera_optical"));
  EXPECT_EQ(sc.urdf_arm->robot.gravity, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ(sc.urdf_arm->robot.tool, "link3");
}

TEST(ScenarioUrdfArm, TheDumpReadsBackToTheSameScenario) {
  const Scenario sc = load_scenario_file(kThreeLink);
  const std::string dump = scenario_to_yaml(sc);
  EXPECT_NE(dump.find("urdf: " + source_dir() + "/models/three_link_planar.urdf"), std::string::npos) << dump;
  EXPECT_NE(dump.find("K_xi: [0.1, 0.1, 0.1]"), std::string::npos) << dump;
  EXPECT_NE(dump.find("q: [0.2, 1, -1.1]"), std::string::npos) << dump;
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(dump)), dump);
}

TEST(ScenarioUrdfArm, EveryRefusalNamesItsKey) {
  const std::string t = three_link_text();
  const std::string models = source_dir() + "/models/";
  const struct {
    std::string find, replace, key, rule;
  } cases[] = {
      {"three_link_planar.urdf\n  base", "no_such.urdf\n  base", "arm.urdf = " + models + "no_such.urdf", "cannot read the URDF file"},
      {"tip: link3", "tip: link9", "arm.tip = link9", "tip link 'link9' is not in the URDF"},
      {"base: base_link", "base: tool", "arm.base = tool", "is not an ancestor of tip link 'link3'"},
      {"tool: tool", "tool: nowhere", "arm.tool = nowhere", "tool link 'nowhere' is not in the URDF"},
      {"K_xi: [0.1, 0.1, 0.1]", "K_xi: [0.1, 0.1]", "controller.K_xi = [0.1, 0.1]", "must be a list of 3 numbers"},
      {"K_p: [1.0, 0.5, 0.2]", "K_p: [1.0, -0.5, 0.2]", "controller.K_p", "must be > 0"},
      {"  K_xi: [0.1, 0.1, 0.1]\n", "", "controller.K_xi", "required: one entry per joint of arm.urdf"},
      {"q: [0.2, 1.0, -1.1]", "q: [0.2, 1.0]", "initial.q = [0.2, 1.0]", "must be a list of 3 numbers"},
      // Stretched along X_w: the tool cannot move along the wall's normal, J_y loses rank.
      {"q: [0.2, 1.0, -1.1]", "q: [0, 0, 0]", "initial.q = [0, 0, 0]", "the task Jacobian J_y is singular there"},
      {"gravity: 9.81", "gravity: -9.81", "arm.gravity = -9.81", "must be >= 0"},
      {"  base: base_link\n", "  lengths: [0.3, 0.3]\n  base: base_link\n", "arm.lengths = [0.3, 0.3]",
       "not with arm.urdf"},
      {"simulation:", "sensing: {torque_limit: [30, 15]}\nsimulation:", "sensing.torque_limit = [30, 15]",
       "must be a list of 3 numbers"},
      {"simulation:", "sensing: {torque_limit: [30, 0, 5]}\nsimulation:", "sensing.torque_limit", "must be > 0"},
      {"simulation:", "sensing: {torque_limit: effort}\nsimulation:", "sensing.torque_limit = effort",
       "must be a list of 3 numbers"},
      // The rendered camera's own rules hold on a URDF arm as on the two-link one.
      {"  depth: 0.5\n", "  depth: 0.5\n  source: rendered\n", "camera.source = rendered", "needs a `sensing` section"},
      {"  depth: 0.5\n", "  depth: 0.5\n  source: rendered\n  image_size: [8, 480]\nsensing: {}\n",
       "camera.image_size[0] = 8", "must be in [16, 4096] px with camera.source: rendered"},
      {"  output_rate: 1000\n", "  output_rate: 1000\nanalysis:\n  region: {q1: [0, 1]}\n", "analysis.region.q1",
       "not with arm.urdf: its region is analysis.region.joints"},
      {"  output_rate: 1000\n", "  output_rate: 1000\nanalysis:\n  region: {joints: [[0, 1], [1, 0], [0, 1]]}\n",
       "analysis.region.joints", "one [lo, hi] range per joint of arm.urdf, lo <= hi"},
      {"  output_rate: 1000\n", "  output_rate: 1000\nanalysis:\n  region: {joints: [[0, 1], [0, 1]]}\n",
       "analysis.region.joints", "one [lo, hi] range per joint"},
      {"  output_rate: 1000\n", "  output_rate: 1000\nanalysis:\n  region: {samples: 2.5}\n",
       "analysis.region.samples = 2.5", "must be a whole number"},
  };
  for (const auto& c : cases) {
    const auto problems = problems_of(mutate(t, c.find, c.replace));
    EXPECT_TRUE(has_problem(problems, c.key, c.rule)) << c.key << " / " << c.rule << ":\n" << joined(problems);
  }
  // Either plant runs a URDF arm: MuJoCo's compiles the same URDF (docs/mujoco-plant.md).
  EXPECT_EQ(load_scenario_text(mutate(t, "  output_rate: 1000\n", "  output_rate: 1000\n  plant: mujoco\n")).plant_kind,
            SimulationPlant::mujoco);
  // Its sampled loop too.
  EXPECT_TRUE(load_scenario_text(mutate(t, "  output_rate: 1000\n", "  output_rate: 1000\n  plant: mujoco\nsensing: {}\n"))
                  .sensing);
  // And the rendered camera, on either plant: the scene is the chain's MJCF (docs/vision.md).
  for (const char* plant : {"analytic", "mujoco"}) {
    const Scenario rendered = load_scenario_text(
        mutate(mutate(t, "  depth: 0.5\n", "  depth: 0.5\n  source: rendered\n"), "  output_rate: 1000\n",
               "  output_rate: 1000\n  plant: " + std::string(plant) + "\nsensing: {}\n"));
    EXPECT_EQ(rendered.vision.source, CameraSource::rendered) << plant;
    EXPECT_EQ(rendered.plant.camera.image_size, kDefaultRenderedImageSize) << plant;
  }
  // A non-planar arm: the Panda's second joint turns about Y_w.
  std::string panda = mutate(t, "three_link_planar.urdf\n  base", "panda.urdf\n  base");
  panda = mutate(mutate(panda, "base: base_link", "base: panda_link0"), "tip: link3", "tip: panda_link8");
  panda = mutate(mutate(panda, "tool: tool", "tool: panda_tool"), "camera: camera_optical", "camera: panda_camera");
  EXPECT_TRUE(has_problem(problems_of(panda), "arm.urdf = " + models + "panda.urdf",
                          "joint panda_joint2 moves the tool out of the X_w-Y_w plane"))
      << joined(problems_of(panda));
}


TEST(ScenarioUrdfArm, TorqueLimitsArePerJointOrTheUrdfsEffortLimits) {
  const std::string t = three_link_text();
  const auto limit = [&](const std::string& sensing) {
    const Scenario sc = load_scenario_text(mutate(t, "simulation:", "sensing: " + sensing + "\nsimulation:"));
    EXPECT_TRUE(sc.sensing);
    return sc.urdf_arm->torque_limit;
  };
  EXPECT_EQ(limit("{control_rate: 500}"), Eigen::Vector3d::Constant(INFINITY));
  EXPECT_EQ(limit("{torque_limit: [40, .inf, 2]}"), Eigen::Vector3d(40, INFINITY, 2));
  // models/three_link_planar.urdf's <limit effort="30">, "15", "5".
  EXPECT_EQ(limit("{torque_limit: urdf}"), Eigen::Vector3d(30, 15, 5));
  // The dump gives the limits it resolved, and reads back to them.
  const Scenario sc = load_scenario_text(mutate(t, "simulation:", "sensing: {torque_limit: [40, .inf, 2]}\nsimulation:"));
  const std::string dump = scenario_to_yaml(sc);
  EXPECT_NE(dump.find("torque_limit: [40, .inf, 2]"), std::string::npos) << dump;
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(dump)), dump);
}

TEST(ScenarioUrdfArm, TheRegionIsTheJointLimitsUnlessGiven) {
  const Scenario sc = load_scenario_file(kThreeLink);
  // The three joints' limits in models/three_link_planar.urdf: ±170°, ±150° and ±150°.
  EXPECT_NEAR(sc.urdf_arm->region_lower[0], -2.9671, 1e-4);
  EXPECT_NEAR(sc.urdf_arm->region_upper[1], 2.6180, 1e-4);
  EXPECT_EQ(sc.urdf_arm->region_samples, 4096u);
  const Scenario l2 = load_scenario_file(source_dir() + "/scenarios/three_link_l2_gain.yaml");
  EXPECT_EQ(l2.urdf_arm->region_lower, Eigen::Vector3d(1.43, -1.68, -0.1));
  EXPECT_EQ(l2.urdf_arm->region_upper, Eigen::Vector3d(1.68, -1.19, 0.16));
  EXPECT_EQ(scenario_to_yaml(load_scenario_text(scenario_to_yaml(l2))), scenario_to_yaml(l2));
}

#endif

TEST(ScenarioUrdfArm, LinksNeedAUrdf) {
  const std::string text = mutate(test::kMinimal, "arm:\n", "arm:\n  tip: link3\n");
  EXPECT_TRUE(has_problem(problems_of(text), "arm.tip = link3", "needs arm.urdf")) << joined(problems_of(text));
  const std::string region = test::kMinimal + "analysis:\n  region: {samples: 100}\n";
  EXPECT_TRUE(has_problem(problems_of(region), "analysis.region.samples = 100", "needs arm.urdf"))
      << joined(problems_of(region));
}

}  // namespace
}  // namespace visforce
