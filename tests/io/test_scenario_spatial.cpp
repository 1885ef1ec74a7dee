// A three-dimensional scenario (task: {space: spatial}, docs/three-d.md): the shipped Panda scenario
// resolved (R_d from the wall's normal and image_x, the defaults that are the camera's at q(0)), the
// dump read back to the same scenario, and each refusal naming its key, value and rule.
#include <array>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_texts.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/robot/robot_model.hpp"
#endif

namespace visforce {
namespace {

using test::has_problem;
using test::joined;
using test::source_dir;

const std::string kPanda = source_dir() + "/scenarios/panda_wall.yaml";

TEST(ScenarioSpatial, ThePlanarLoaderRefusesAThreeDimensionalScenarioNamingTask) {
  EXPECT_TRUE(names_spatial_task(kPanda));
  EXPECT_FALSE(names_spatial_task(source_dir() + "/scenarios/paper_stability.yaml"));
  try {
    load_scenario_file(kPanda);
    FAIL() << "a three-dimensional scenario loaded as a planar one";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << joined(e.problems());
    EXPECT_EQ(e.problems()[0].rfind("task: a three-dimensional scenario", 0), 0u) << e.problems()[0];
  }
}

#if VISFORCE_HAS_URDF

// The Panda scenario with `from` replaced by `to`, written to a file of its own (its URDF by its
// absolute path); the file's path.
std::string panda_with(const std::string& from, const std::string& to, const std::string& file) {
  std::ifstream in(kPanda);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = test::mutate(text, "urdf: ../models/panda.urdf", "urdf: " + source_dir() + "/models/panda.urdf");
  text = test::mutate(text, from, to);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / file;
  std::ofstream(path) << text;
  return path.string();
}

std::vector<std::string> spatial_problems(const std::vector<std::string>& sets) {
  try {
    load_spatial_scenario_file(kPanda, sets);
  } catch (const ScenarioError& e) {
    return e.problems();
  }
  return {};
}

TEST(ScenarioSpatial, ThePandaScenarioResolvesItsTaskFromTheWallAndImageX) {
  const SpatialScenario sc = load_spatial_scenario_file(kPanda);
  EXPECT_EQ(sc.name, "panda_wall");
  EXPECT_EQ(sc.robot.urdf, std::filesystem::path(source_dir()) / "models" / "panda.urdf");
  EXPECT_EQ(sc.robot.gravity, Eigen::Vector3d(0, 0, -9.81));  // arm.gravity: 9.81 along −Z_w
  ASSERT_EQ(sc.q0.size(), 7);
  EXPECT_EQ(sc.dq0, Eigen::VectorXd::Zero(7));
  EXPECT_EQ(sc.controller.K_p.size(), 7);
  // The wall's normal −X_w: z_d = +X_w; image_x = Z_w is already in the plane; y_d = z_d × x_d = −Y_w.
  const Eigen::Matrix3d& R = sc.task.R_d;
  EXPECT_EQ(R.col(2), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(R.col(0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(R.col(1), Eigen::Vector3d(0, -1, 0));
  // The target's plane defaults to the wall's.
  EXPECT_EQ(sc.task.target_plane.normal, sc.task.wall.normal);
  EXPECT_EQ(sc.task.target_plane.point, sc.task.wall.point);
  // reference_depth: the camera's height above the wall at q(0), from the robot layer directly.
  const RobotModel arm = RobotModel::from_urdf(sc.robot);
  RobotData d = arm.make_data();
  const FramePose camera = arm.frame_pose(RobotFrame::camera, sc.q0, d);
  EXPECT_DOUBLE_EQ(sc.task.reference_depth, sc.task.wall.normal.dot(camera.p - sc.task.wall.point));
  EXPECT_GT(sc.task.reference_depth, 0.05);
}

TEST(ScenarioSpatial, WithoutImageXTheCamerasXAxisAtQ0IsProjectedOntoThePlane) {
  const std::string file = panda_with("  image_x: [0.0, 0.0, 1.0]\n", "", "visforce_spatial_no_image_x.yaml");
  const SpatialScenario sc = load_spatial_scenario_file(file);
  std::filesystem::remove(file);
  const RobotModel arm = RobotModel::from_urdf(sc.robot);
  RobotData d = arm.make_data();
  const Eigen::Vector3d x = arm.frame_pose(RobotFrame::camera, sc.q0, d).R.col(0);
  const Eigen::Matrix3d& R = sc.task.R_d;
  // A rotation to rounding (1e-15 per entry), its x axis in the plane and in the half-space of the camera's.
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_LT(std::abs(R.col(0).dot(sc.task.wall.normal)), 1e-15);
  EXPECT_GT(R.col(0).dot(x), 0.99);  // q(0)'s camera is 0.07 rad off the wall's normal
}

TEST(ScenarioSpatial, TheDumpReadsBackToTheSameScenario) {
  const SpatialScenario sc = load_spatial_scenario_file(kPanda, {"disturbance={force: [1, 2, 3]}"});
  const nlohmann::ordered_json tree = spatial_scenario_to_json(sc);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "visforce_spatial_dump.yaml";
  std::ofstream(file) << scenario_yaml_of(tree);
  const SpatialScenario back = load_spatial_scenario_file(file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(spatial_scenario_to_json(back), tree);
  EXPECT_EQ(back.task.R_d, sc.task.R_d);
  EXPECT_EQ(back.plant.disturbance.force, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(back.plant.disturbance.interval[1], sc.simulation.duration);
}

// The planar sensing section, its torque_limit one per joint or the URDF's effort limits; the dump
// writes it and reads back to the same scenario.
TEST(ScenarioSpatial, ReadsTheSensingSectionWithOneTorqueLimitPerJoint) {
  const SpatialScenario urdf = load_spatial_scenario_file(
      kPanda, {"sensing={control_rate: 500, camera: {rate: 30, latency: 0.02, noise: 0.5}, torque_limit: urdf}"});
  ASSERT_TRUE(urdf.sensing);
  EXPECT_EQ(urdf.sensing->control_rate, 500.0);
  EXPECT_EQ(urdf.sensing->camera.latency, 0.02);
  // models/panda.urdf's effort limits (its <limit effort>): 87 N m on joints 1-4, 12 N m on 5-7.
  EXPECT_EQ(urdf.torque_limit, (Eigen::VectorXd(7) << 87, 87, 87, 87, 12, 12, 12).finished());
  const SpatialScenario given = load_spatial_scenario_file(kPanda, {"sensing={torque_limit: [1, 2, 3, 4, 5, 6, .inf]}"});
  EXPECT_EQ(given.torque_limit[6], INFINITY);
  EXPECT_FALSE(load_spatial_scenario_file(kPanda).sensing);
  const nlohmann::ordered_json tree = spatial_scenario_to_json(urdf);
  EXPECT_EQ(tree["sensing"]["torque_limit"].size(), 7u);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "visforce_spatial_sensing_dump.yaml";
  std::ofstream(file) << scenario_yaml_of(tree);
  const SpatialScenario back = load_spatial_scenario_file(file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(spatial_scenario_to_json(back), tree);
  EXPECT_EQ(back.torque_limit, urdf.torque_limit);
}

// The estimated loop with sensing: its observer section is the planar one's but for depth and rate;
// the dump writes it with the image source and reads back to the same scenario.
TEST(ScenarioSpatial, ReadsTheEstimatedLoopsObserverAndDumpsIt) {
  const SpatialScenario sc = load_spatial_scenario_file(
      kPanda, {"sensing={camera: {rate: 30, latency: 0.033}}", "controller.target_velocity=estimated",
               "controller.image=predicted", "controller.observer={model: ca, process_noise: 0.02}"});
  EXPECT_EQ(sc.controller.target_velocity, TargetVelocity::estimated);
  EXPECT_EQ(sc.controller.image, ImageSource::predicted);
  EXPECT_EQ(sc.controller.observer.model, MotionModel::ca);
  EXPECT_EQ(sc.controller.observer.process_noise, 0.02);
  const nlohmann::ordered_json tree = spatial_scenario_to_json(sc);
  EXPECT_EQ(tree["controller"]["image"], "predicted");
  EXPECT_FALSE(tree["controller"]["observer"].contains("rate"));
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "visforce_spatial_observer_dump.yaml";
  std::ofstream(file) << scenario_yaml_of(tree);
  const SpatialScenario back = load_spatial_scenario_file(file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(spatial_scenario_to_json(back), tree);
  // The known loop's dump has neither.
  EXPECT_FALSE(spatial_scenario_to_json(load_spatial_scenario_file(kPanda))["controller"].contains("observer"));
}

// The rendered camera's section and the disc's radius: read, dumped only when they are not the
// defaults, and read back to the same scenario.
TEST(ScenarioSpatial, ReadsTheRenderedCameraAndDumpsIt) {
  const SpatialScenario sc = load_spatial_scenario_file(
      kPanda, {"sensing={camera: {rate: 30}}", "camera={source: rendered, image_size: [800, 600]}"});
  EXPECT_EQ(sc.camera_source, CameraSource::rendered);
  EXPECT_EQ(sc.image_size, (std::array<double, 2>{800, 600}));
  EXPECT_EQ(sc.target_radius, 0.004) << "panda_wall's disc";
  const nlohmann::ordered_json tree = spatial_scenario_to_json(sc);
  EXPECT_EQ(tree["camera"]["source"], "rendered");
  EXPECT_EQ(tree["target"]["appearance"]["radius"], 0.004);
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "visforce_spatial_camera_dump.yaml";
  std::ofstream(file) << scenario_yaml_of(tree);
  const SpatialScenario back = load_spatial_scenario_file(file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(spatial_scenario_to_json(back), tree);
  EXPECT_FALSE(spatial_scenario_to_json(load_spatial_scenario_file(kPanda)).contains("camera"));
}

TEST(ScenarioSpatial, EachRefusalNamesItsKeyValueAndRule) {
  struct Case {
    std::string set, key, rule;
  };
  const std::vector<Case> cases{
      {"task.space=planar", "task.space = planar", "must be spatial"},
      {"task.wall.normal=[0,0,0]", "task.wall.normal", "must not be the zero vector"},
      {"task.wall.stiffness=-1", "task.wall.stiffness = -1", "must be > 0"},
      {"task.wall.contact=sticky", "task.wall.contact = sticky", "must be one of"},
      {"task.image_x=[-1,0,0]", "task.image_x", "must not be along the target plane's normal"},
      {"task.reference_depth=0", "task.reference_depth = 0", "must be > 0"},
      {"task.colour=1", "task.colour", "unknown key"},
      {"controller.K_xi=[1,2]", "controller.K_xi", "7"},
      {"controller.k_R=0", "controller.k_R = 0", "must be > 0"},
      {"controller.target_velocity=estimated", "controller.target_velocity = estimated",
       "must be known or unknown without sensing"},
      {"controller.image=predicted", "controller.image = predicted", "needs controller.target_velocity = estimated"},
      {"camera.source=rendered", "camera.source = rendered", "needs sensing"},
      {"camera.source=painted", "camera.source = painted", "must be one of model | rendered"},
      {"camera.image_size=[8, 480]", "camera.image_size[0] = 8", "whole number of pixels in [16, 4096]"},
      {"camera.focal_length=500", "camera.focal_length", "unknown key"},
      {"target.appearance={colour: [0, 1, 0]}", "target.appearance.colour", "not in three dimensions"},
      {"target.appearance={radius: 0}", "target.appearance.radius = 0", "must be > 0"},
      {"controller.observer={depth: 0.1}", "controller.observer.depth = 0.1", "the target plane is known"},
      {"controller.observer={rate: 30}", "controller.observer.rate = 30", "sensing.camera.rate"},
      {"controller.observer={model: cv, initial_acceleration_std: 5}", "controller.observer.initial_acceleration_std",
       "applies to model ca only"},
      {"simulation.mujoco_timestep=0", "simulation.mujoco_timestep = 0", "must be in (0, 0.01] s"},
      {"arm.tip=panda_link99", "arm.tip = panda_link99", "panda_link99"},
      {"arm.gravity=-1", "arm.gravity = -1", "-Z_w"},
      {"initial.q=[0,0]", "initial.q", "7"},
      {"analysis.eps_s=[1,1]", "analysis.eps_s", "6"},
      {"disturbance.force=[1,2]", "disturbance.force", "3"},
      {"analysis.region.joints=[[0,1]]", "analysis.region.joints", "one [lo, hi] range per joint"},
      {"analysis.region.starts=0", "analysis.region.starts = 0", "whole number"},
      {"arm.camera_offset={xyz: [1, 2]}", "arm.camera_offset.xyz", "3"},
      {"arm.tool_offset={up: 1}", "arm.tool_offset.up", "unknown key"},
      {"sensing={torque_limit: [1, 2]}", "sensing.torque_limit", "7"},
      {"sensing={control_rate: 0}", "sensing.control_rate = 0", "must be finite and > 0"},
      {"sensing={camera: {dropout: 1}}", "sensing.camera.dropout = 1", "must be in [0, 1)"},
  };
  for (const Case& c : cases) {
    const auto p = spatial_problems({c.set});
    EXPECT_TRUE(has_problem(p, c.key, c.rule)) << c.set << ": " << joined(p);
  }
  // On MuJoCo the control period must be a whole number of steps.
  const auto p = spatial_problems({"simulation.plant=mujoco", "sensing={control_rate: 300}"});
  EXPECT_TRUE(has_problem(p, "simulation.mujoco_timestep", "must divide the control period")) << joined(p);
  const std::string file = panda_with("  space: spatial\n", "", "visforce_spatial_no_space.yaml");
  std::vector<std::string> missing;
  try {
    load_spatial_scenario_file(file);
  } catch (const ScenarioError& e) {
    missing = e.problems();
  }
  std::filesystem::remove(file);
  EXPECT_TRUE(has_problem(missing, "task.space", "required")) << joined(missing);
}

#endif

}  // namespace
}  // namespace visforce
