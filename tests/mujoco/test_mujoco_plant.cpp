// The closed loop on the MuJoCo plant: the paper's scenarios against the analytic plant, contact
// lost on a unilateral wall, MuJoCo's warnings as events, the estimated loop's observer, and the
// command line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using namespace visforce;
namespace fs = std::filesystem;

std::string scenario_path(const std::string& name) { return VISFORCE_SOURCE_DIR "/scenarios/" + name + ".yaml"; }

// A fresh, empty working folder for one test, removed afterwards; the test runs inside it so that
// any file MuJoCo writes into the working directory would be seen.
class InTemporaryFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    old_ = fs::current_path();
    dir_ = fs::temp_directory_path() /
           ("visforce_mujoco_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::current_path(dir_);
  }
  void TearDown() override {
    fs::current_path(old_);
    fs::remove_all(dir_);
  }
  void expect_no_mujoco_log() const { EXPECT_FALSE(fs::exists(dir_ / "MUJOCO_LOG.TXT")) << "MuJoCo wrote its log"; }
  fs::path dir_, old_;
};

// --- the paper's scenarios on both plants -----------------------------------------------------

struct PaperCase {
  const char* name;
  // Bounds on the differences between the plants over the whole run, about twice what this version
  // measures (docs/mujoco-plant.md gives the figures and their causes).
  double max_dq;  // [rad]
  double max_ds1; // [N]
  double max_ds2; // [px]
};

class PaperOnMujoco : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperOnMujoco, ConvergesAndStaysCloseToTheAnalyticPlant) {
  const PaperCase& c = GetParam();
  const Scenario sc = load_scenario_file(scenario_path(c.name), {"simulation.plant=mujoco"});
  const MujocoRun run = run_on_mujoco(sc);
  const SimulationResult& r = run.result;
  ASSERT_EQ(r.samples.size(), output_sample_count(sc.simulation));
  // F_dx = 18 N keeps the tip pressed on the wall: MuJoCo's unilateral contact is never lost, so
  // the bilateral analytic wall is a fair comparison, and no event is raised.
  EXPECT_EQ(r.status, RunStatus::ok);
  for (const Event& e : r.events) ADD_FAILURE() << e.t << ": " << to_string(e.kind) << ": " << e.detail;
  EXPECT_EQ(run.analytic.status, RunStatus::ok);

  // Converged: s and ξ at the end are at the rounding level of the equilibrium (the analytic plant
  // reaches 1e-11); 1e-6 N, 1e-4 px and 1e-6 rad/s fail any run that has not settled.
  const LoopSample& f = r.samples.back();
  EXPECT_LT(std::abs(f.s[0]), 1e-6);
  EXPECT_LT(std::abs(f.s[1]), 1e-4);
  EXPECT_LT(f.xi.cwiseAbs().maxCoeff(), 1e-6);
  // Still in contact at the end, pushing with F_dx.
  EXPECT_NEAR(f.F[0], sc.controller.desired_force, 1e-6);

  const PlantDifference dif = compare_runs(r, run.analytic);
  EXPECT_EQ(dif.samples, r.samples.size());
  EXPECT_LT(dif.max_abs_dq, c.max_dq);
  EXPECT_LT(dif.max_abs_ds[0], c.max_ds1);
  EXPECT_LT(dif.max_abs_ds[1], c.max_ds2);
  // Both settle at the same equilibrium: the differences vanish by the end.
  EXPECT_LT(dif.final_abs_dq, 1e-8);

  // summary.json reports the same differences.
  const auto& cmp = run.summary.at("comparison_with_analytic");
  EXPECT_DOUBLE_EQ(cmp.at("max_abs_dq").get<double>(), dif.max_abs_dq);
  EXPECT_DOUBLE_EQ(cmp.at("max_abs_ds")[0].get<double>(), dif.max_abs_ds[0]);
  EXPECT_EQ(run.summary.at("plant"), "mujoco");
  EXPECT_EQ(run.summary.at("status"), "ok");
  std::cout << c.name << ": max |dq| = " << dif.max_abs_dq << " rad, max |ds| = (" << dif.max_abs_ds[0] << " N, "
            << dif.max_abs_ds[1] << " px), max |dp_wc| = " << dif.max_abs_dp_wc << " m\n";
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperOnMujoco,
                         ::testing::Values(PaperCase{"paper_stability", 0.15, 3.5, 70.0},
                                           PaperCase{"paper_l2_gain_a", 2e-5, 0.01, 0.012},
                                           PaperCase{"paper_l2_gain_b", 2e-5, 0.01, 0.013}),
                         [](const auto& info) { return std::string(info.param.name); });

// The continuous loop with target_velocity: estimated on MuJoCo: the observer's frames are the
// exact image and the encoders at t_j = j / observer.rate, each a step end, so its estimate is the
// analytic plant's.
class EstimatedOnMujoco : public ::testing::TestWithParam<const char*> {};

TEST_P(EstimatedOnMujoco, ObserverTakesTheFramesAtTheirTimes) {
  const Scenario sc = load_scenario_file(scenario_path("paper_l2_gain_a"),
                                         {"simulation.plant=mujoco", "controller.target_velocity=estimated",
                                          std::string("controller.image=") + GetParam()});
  const MujocoRun run = run_on_mujoco(sc);
  const SimulationResult &mj = run.result, &an = run.analytic;
  ASSERT_EQ(mj.status, RunStatus::ok);
  ASSERT_EQ(an.status, RunStatus::ok);
  ASSERT_TRUE(mj.observer.has_value());
  ASSERT_TRUE(an.observer.has_value());
  EXPECT_FALSE(mj.sensing.has_value());
  // Frames at j / 30 s for j / 30 <= 5 s: j = 0 … 150.
  EXPECT_EQ(mj.observer->updates, 151u);
  EXPECT_EQ(an.observer->updates, 151u);
  // A frame measures p_wc(q) + R(θ) f / scale, the image inverted with the controller's kinematics
  // at MuJoCo's q: the exact target position up to the difference of the two kinematic chains,
  // rounding here (test_mujoco_model.cpp bounds it at 1e-9 m over random states). So both observers
  // hold the same estimate to 1e-10 m and 1e-8 m/s (a velocity is of the order of position
  // differences over the frame period: 1e-10 m · 30 /s = 3e-9 m/s). A frame taken at the first step end after t_j
  // instead would be off by |ṗ_wo| δ >= 0.05 m/s · 3.3e-5 s = 1.7e-6 m for two frames in three.
  const PlantDifference dif = compare_runs(mj, an);
  EXPECT_LT(dif.max_dp_wo_hat, 1e-10);
  EXPECT_LT(dif.max_ddp_wo_hat, 1e-8);
  // The same estimate against the same target, integrated exactly over either partition
  // (Gauss–Legendre of degree 9 on a piecewise linear target and a linear estimate): rounding.
  EXPECT_NEAR(mj.observer->velocity_error_energy, an.observer->velocity_error_energy,
              1e-9 * an.observer->velocity_error_energy);
  // The L2 gain: the differences of the continuous comparison (contact softness, Euler under the
  // held torque: 1.4 % with the known loop, docs/mujoco-plant.md); 3 % leaves a factor 2.
  const double g_mj = std::sqrt(mj.final_state[kZEnergy] / mj.final_state[kWEnergy]);
  const double g_an = std::sqrt(an.final_state[kZEnergy] / an.final_state[kWEnergy]);
  EXPECT_NEAR(g_mj, g_an, 0.03 * g_an);
  // One step more per frame off the 1e-4 s grid: frames at multiples of 0.1 s lie on it (50 of
  // the 150 after t = 0), the other 100 add a step each.
  EXPECT_EQ(mj.steps, 50000u + 100u);

  EXPECT_EQ(run.summary.at("observer").at("updates"), 151);
  EXPECT_EQ(run.summary.at("comparison_with_analytic").at("analytic_observer").at("updates"), 151);
  std::cout << GetParam() << ": L2 gain " << g_mj << " (MuJoCo), " << g_an << " (analytic); max |dp_wo_hat| "
            << dif.max_dp_wo_hat << " m, max |ddp_wo_hat| " << dif.max_ddp_wo_hat << " m/s\n";
}

INSTANTIATE_TEST_SUITE_P(Images, EstimatedOnMujoco, ::testing::Values("frame", "predicted"),
                         [](const auto& info) { return std::string(info.param); });

// The differences come from the plant, not from the comparison: with a smaller MuJoCo time step the
// L2-gain run moves closer to the analytic one (the controller's sample-and-hold shrinks).
TEST(PaperOnMujoco, SmallerTimeStepMovesCloser) {
  auto max_dq = [](const char* step) {
    const Scenario sc = load_scenario_file(scenario_path("paper_l2_gain_b"),
                                           {"simulation.plant=mujoco", std::string("simulation.mujoco_timestep=") + step,
                                            "simulation.duration=1"});
    const MujocoRun run = run_on_mujoco(sc);
    return compare_runs(run.result, run.analytic).max_abs_dq;
  };
  const double coarse = max_dq("4e-4"), fine = max_dq("1e-4");
  EXPECT_LT(fine, 0.7 * coarse) << "coarse " << coarse << ", fine " << fine;
}

// --- contact lost on a unilateral wall ---------------------------------------------------------

// From 18 N in contact, a desired force of -5 N asks the arm to pull on the wall, which a unilateral
// wall cannot do: the controller backs off until the tip leaves the surface. Both plants report
// contact_lost, within 2 ms of each other (events are found on the 1 kHz output grid, so 1 ms is
// the resolution; the plants differ by MuJoCo's contact softness and the held torque).
TEST(MujocoUnilateral, BothPlantsLoseContactAtNearlyTheSameTime) {
  const Scenario sc = load_scenario_file(scenario_path("paper_l2_gain_b"),
                                         {"simulation.plant=mujoco", "wall.contact=unilateral",
                                          "controller.desired_force=-5", "simulation.duration=1.5"});
  const MujocoRun run = run_on_mujoco(sc);
  const double t_mj = first_contact_lost(run.result), t_an = first_contact_lost(run.analytic);
  ASSERT_GT(t_mj, 0.0) << "MuJoCo plant: no contact_lost";
  ASSERT_GT(t_an, 0.0) << "analytic plant: no contact_lost";
  EXPECT_NEAR(t_mj, t_an, 2e-3);
  EXPECT_EQ(run.result.status, RunStatus::assumption_violated);
  EXPECT_EQ(run.summary.at("comparison_with_analytic").at("contact_lost_t").get<double>(), t_mj);
  std::cout << "contact lost at t = " << t_mj << " s (MuJoCo), " << t_an << " s (analytic)\n";
  // Out of contact, MuJoCo's force is exactly zero.
  for (const LoopSample& s : run.result.samples) {
    if (!s.in_contact) {
      EXPECT_EQ(s.F[0], 0.0) << "t = " << s.t;
    }
  }
}

// --- MuJoCo's warnings ---------------------------------------------------------------------------

// A disturbance of 1e12 N gives an acceleration beyond MuJoCo's limit: mj_step warns and resets the
// state. The run must fail with that reset as an event, never go on from the reset state, and
// MuJoCo must not write its log file.
TEST_F(InTemporaryFolder, StateResetIsAnErrorAndTheWarningAnEvent) {
  const std::string yaml = R"(name: reset
wall: {stiffness: [200.0, 0.0], rest_point: [0.39, 0.0]}
target: {position: [0.3, 0.3]}
disturbance: {force: [1.0e12, 0.0], interval: [0.01, 0.02]}
controller: {desired_force: 18.0, K_xi: [5, 5], K_p: [5, 2.5], K_Fc: [5, 0.4]}
initial: {q: [1.5707963267948966, -1.5707963267948966]}
simulation: {duration: 0.05, plant: mujoco}
)";
  const Scenario sc = load_scenario_text(yaml);
  MujocoRunInfo info;
  const SimulationResult r = simulate_mujoco(sc, &info);
  EXPECT_EQ(r.status, RunStatus::failed);
  EXPECT_TRUE(info.state_reset);
  bool reset = false, warning = false;
  for (const Event& e : r.events) {
    if (e.kind == EventKind::mujoco_state_reset) {
      reset = true;
      EXPECT_NEAR(e.t, 0.01, 1e-3);
    }
    if (e.kind == EventKind::mujoco_warning) {
      warning = true;
      EXPECT_NE(e.detail.find("QACC"), std::string::npos) << e.detail;
    }
  }
  EXPECT_TRUE(reset);
  EXPECT_TRUE(warning);
  // The samples stop before the reset: none comes from the reset state.
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LE(r.samples.back().t, 0.0105);
  for (const LoopSample& s : r.samples) EXPECT_NEAR(s.q[0], std::numbers::pi / 2, 0.1);
  expect_no_mujoco_log();
}

// MuJoCo's handlers are process-wide. visforce installs its own only while it calls MuJoCo, so a
// host program's handlers are in place before, between and after visforce's calls, and see nothing
// of what visforce collects.
int g_host_warnings = 0;
void host_warning(const char*) { ++g_host_warnings; }
void host_error(const char* message) { throw std::runtime_error(std::string("host: ") + message); }

TEST_F(InTemporaryFolder, HostHandlersAreRestoredAfterEveryCall) {
  void (*const before_warning)(const char*) = mju_user_warning;
  void (*const before_error)(const char*) = mju_user_error;
  mju_user_warning = &host_warning;
  mju_user_error = &host_error;
  g_host_warnings = 0;
  {
    const Scenario sc =
        load_scenario_file(scenario_path("paper_stability"), {"simulation.plant=mujoco", "simulation.duration=0.05"});
    MujocoModel P(sc);
    EXPECT_EQ(mju_user_warning, &host_warning);
    EXPECT_EQ(mju_user_error, &host_error);
    const SimulationResult r = simulate_mujoco(sc, P, PassivityController(sc.controller));
    EXPECT_EQ(r.status, RunStatus::ok);
    EXPECT_EQ(mju_user_warning, &host_warning);
    EXPECT_EQ(mju_user_error, &host_error);
    // Outside visforce's calls a warning goes to the host's handler, not into visforce's list.
    take_mujoco_warnings();
    mj_warning(P.data(), mjWARN_BADCTRL, 0);
    EXPECT_EQ(g_host_warnings, 1);
    EXPECT_TRUE(take_mujoco_warnings().empty());
  }
  mju_user_warning = before_warning;
  mju_user_error = before_error;
  expect_no_mujoco_log();
}

// --- the scenario keys -------------------------------------------------------------------------

TEST(MujocoScenario, KeysAreValidatedAndNamed) {
  auto problems = [](const std::vector<std::string>& sets) {
    try {
      load_scenario_file(scenario_path("paper_stability"), sets);
    } catch (const ScenarioError& e) {
      std::string all;
      for (const auto& p : e.problems()) all += p + "\n";
      return all;
    }
    return std::string();
  };
  EXPECT_NE(problems({"simulation.plant=mujocoo"}).find("simulation.plant = mujocoo: must be one of analytic | mujoco"),
            std::string::npos);
  EXPECT_NE(problems({"simulation.mujoco_timestep=0"}).find("simulation.mujoco_timestep = 0: must be in (0, 0.01] s"),
            std::string::npos);
  EXPECT_NE(problems({"simulation.mujoco_integrator=implicit"})
                .find("simulation.mujoco_integrator = implicit: must be one of euler | rk4"),
            std::string::npos);
  EXPECT_NE(problems({"simulation.mujoco_step=1e-4"}).find("simulation.mujoco_step: unknown key"), std::string::npos);
  // k_ey is allowed on the analytic plant only.
  EXPECT_EQ(problems({"wall.stiffness=[200, 5]"}), "");
  EXPECT_NE(problems({"wall.stiffness=[200, 5]", "simulation.plant=mujoco"}).find("needs wall.stiffness[1] = 0"),
            std::string::npos);
}

TEST(MujocoScenario, DefaultsAndTheDumpRoundTrips) {
  const Scenario plain = load_scenario_file(scenario_path("paper_stability"));
  EXPECT_EQ(plain.plant_kind, SimulationPlant::analytic);
  EXPECT_EQ(plain.mujoco.timestep, 1e-4);
  EXPECT_EQ(plain.mujoco.integrator, MujocoIntegrator::euler);
  const Scenario sc = load_scenario_file(scenario_path("paper_stability"),
                                         {"simulation.plant=mujoco", "simulation.mujoco_timestep=2.5e-4",
                                          "simulation.mujoco_integrator=rk4"});
  const std::string dump = scenario_to_yaml(sc);
  for (const char* line : {"plant: mujoco", "mujoco_timestep: 0.00025", "mujoco_integrator: rk4"}) {
    EXPECT_NE(dump.find(line), std::string::npos) << line << " missing in:\n" << dump;
  }
  const Scenario back = load_scenario_text(dump);
  EXPECT_EQ(back.plant_kind, SimulationPlant::mujoco);
  EXPECT_EQ(back.mujoco.timestep, 2.5e-4);
  EXPECT_EQ(back.mujoco.integrator, MujocoIntegrator::rk4);
  EXPECT_EQ(scenario_to_yaml(back), dump);
}

// --- the command line ----------------------------------------------------------------------------

TEST_F(InTemporaryFolder, RunWritesTheSameFilesForBothPlants) {
  const std::string sc = scenario_path("paper_l2_gain_b");
  ASSERT_EQ(std::system((std::string(VISFORCE_CLI) + " run " + sc + " --out an --set simulation.duration=0.5 2>/dev/null").c_str()), 0);
  ASSERT_EQ(std::system((std::string(VISFORCE_CLI) + " run " + sc +
                         " --out mj --set simulation.duration=0.5 --set simulation.plant=mujoco 2>/dev/null").c_str()),
            0);
  for (const char* f : {"trajectory.csv", "summary.json"}) {
    ASSERT_TRUE(fs::exists(fs::path("an") / f));
    ASSERT_TRUE(fs::exists(fs::path("mj") / f));
  }
  auto header = [](const fs::path& p) {
    std::ifstream in(p);
    std::string line;
    std::getline(in, line);
    return line;
  };
  EXPECT_EQ(header("mj/trajectory.csv"), header("an/trajectory.csv"));
  std::ifstream in("mj/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s.at("plant"), "mujoco");
  EXPECT_EQ(s.at("resolved_scenario").at("simulation").at("plant"), "mujoco");
  EXPECT_LT(s.at("comparison_with_analytic").at("max_abs_dq").get<double>(), 1e-4);
  EXPECT_EQ(s.at("samples"), 501);
  expect_no_mujoco_log();
}

TEST_F(InTemporaryFolder, ExportMjcfWritesALoadableModel) {
  ASSERT_EQ(std::system((std::string(VISFORCE_CLI) + " export-mjcf " + scenario_path("paper_stability") +
                         " --out model 2>/dev/null").c_str()),
            0);
  char error[1000] = "";
  mjModel* m = mj_loadXML("model/paper_stability.xml", nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->nu, 2);
  mj_deleteModel(m);
  // To standard output with --out -, the same text; a bad scenario exits 2 and names the key.
  EXPECT_EQ(std::system((std::string(VISFORCE_CLI) + " export-mjcf " + scenario_path("paper_stability") +
                         " --out - > out.xml 2>/dev/null").c_str()),
            0);
  EXPECT_GT(fs::file_size("out.xml"), 500u);
  EXPECT_EQ(fs::file_size("out.xml"), fs::file_size("model/paper_stability.xml"));
  const int bad = std::system((std::string(VISFORCE_CLI) + " export-mjcf " + scenario_path("paper_stability") +
                               " --set wall.stiffness=[200,5] --set simulation.plant=mujoco > /dev/null 2> err.txt").c_str());
  EXPECT_EQ(WEXITSTATUS(bad), 2);
  std::ifstream err("err.txt");
  std::stringstream ss;
  ss << err.rdbuf();
  EXPECT_NE(ss.str().find("simulation.plant = mujoco: needs wall.stiffness[1] = 0"), std::string::npos) << ss.str();
  expect_no_mujoco_log();
}

}  // namespace
