// The MuJoCo plant's model against the closed-form arm (1)-(3), (5) and the wall (8): M(q), C q̇ + g,
// J_p, the forward dynamics, the contact force, and the exported MJCF.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <unistd.h>

#include <mujoco/mujoco.h>

#include "visforce/core/arm.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using namespace visforce;
namespace fs = std::filesystem;

const std::string kScenario = VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml";

// An arm with no symmetry to hide a swapped index: unequal lengths, masses, centres and inertias.
Scenario asymmetric_arm(double gravity) {
  return load_scenario_file(kScenario, {"arm.lengths=[0.35, 0.25]", "arm.masses=[1.3, 0.7]", "arm.com=[0.2, 0.1]",
                                        "arm.inertia=[0.011, 0.004]", "arm.gravity=" + std::to_string(gravity),
                                        "simulation.plant=mujoco"});
}

struct RandomState {
  Vec2 q, dq;
};

RandomState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), rate(-5.0, 5.0);
  return {Vec2(angle(rng), angle(rng)), Vec2(rate(rng), rate(rng))};
}

class MujocoDynamics : public ::testing::TestWithParam<double> {};

// M(q) from mj_fullM and C(q, q̇) q̇ + g(q) from qfrc_bias at 200 seeded random states. Both sides
// compute the same exact expressions in a different order: they agree to rounding (~1e-15), so
// 1e-9 leaves room only for rounding, not for a wrong parameter (a 1e-6 change in a mass fails).
TEST_P(MujocoDynamics, MassMatrixAndBiasEqualTheClosedForm) {
  const Scenario sc = asymmetric_arm(GetParam());
  MujocoModel P(sc);
  const TwoLinkArm arm(sc.plant.arm);
  std::mt19937 rng(20240605);
  for (int i = 0; i < 200; ++i) {
    const RandomState x = random_state(rng);
    P.set_state(x.q, x.dq);
    mj_forward(P.model(), P.data());
    const Mat2 M = arm.mass_matrix(x.q);
    const Vec2 bias = arm.coriolis(x.q, x.dq) * x.dq + arm.gravity(x.q);
    const Mat2 M_mj = P.mass_matrix();
    const Vec2 bias_mj(P.data()->qfrc_bias[0], P.data()->qfrc_bias[1]);
    EXPECT_LT((M_mj - M).cwiseAbs().maxCoeff(), 1e-9) << "state " << i << "\nM_mj =\n" << M_mj << "\nM =\n" << M;
    EXPECT_LT((bias_mj - bias).cwiseAbs().maxCoeff(), 1e-9) << "state " << i << ": " << bias_mj.transpose()
                                                            << " vs " << bias.transpose();
  }
}

// J_p from mj_jacSite at the end-effector site, and the site's pose, against (2), (5).
TEST_P(MujocoDynamics, JacobianAndEndEffectorEqualTheClosedForm) {
  const Scenario sc = asymmetric_arm(GetParam());
  MujocoModel P(sc);
  const TwoLinkArm arm(sc.plant.arm);
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const RandomState x = random_state(rng);
    P.set_state(x.q, x.dq);
    mj_forward(P.model(), P.data());
    EXPECT_LT((P.jacobian() - arm.jacobian(x.q)).cwiseAbs().maxCoeff(), 1e-12) << "state " << i;
    EXPECT_LT((P.end_effector() - arm.end_effector(x.q)).norm(), 1e-12) << "state " << i;
    // θ = q1 + q2, modulo 2π.
    EXPECT_LT(std::abs(std::remainder(P.end_effector_angle() - (x.q[0] + x.q[1]), 2 * std::numbers::pi)), 1e-12);
  }
}

// Forward dynamics (3) without contact: MuJoCo's qacc for torques through the motors and a force at
// the end-effector through mj_applyFT, against M⁻¹(τ + J_pᵀ d − C q̇ − g). Relative to |q̈|, 1e-9:
// M's condition number near the singular states amplifies rounding, still far below any model error.
TEST_P(MujocoDynamics, ForwardDynamicsAgree) {
  const Scenario sc = asymmetric_arm(GetParam());
  MujocoModel P(sc);
  mjModel* m = P.model();
  mjData* d = P.data();
  m->opt.disableflags |= mjDSBL_CONTACT;
  const TwoLinkArm arm(sc.plant.arm);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> torque(-20.0, 20.0);
  for (int i = 0; i < 200; ++i) {
    const RandomState x = random_state(rng);
    const Vec2 tau(torque(rng), torque(rng)), f(torque(rng), torque(rng));
    P.set_state(x.q, x.dq);
    d->ctrl[0] = tau[0];
    d->ctrl[1] = tau[1];
    mj_forward(m, d);  // site position for the point of the force
    mju_zero(d->qfrc_applied, m->nv);
    const mjtNum force[3] = {f[0], f[1], 0}, torque0[3] = {0, 0, 0};
    mj_applyFT(m, d, force, torque0, d->site_xpos + 3 * P.end_effector_site(), P.tip_body(), d->qfrc_applied);
    mj_forward(m, d);
    const Vec2 ddq = arm.forward_dynamics(x.q, x.dq, tau + arm.jacobian(x.q).transpose() * f);
    const Vec2 ddq_mj(d->qacc[0], d->qacc[1]);
    EXPECT_LT((ddq_mj - ddq).norm(), 1e-9 * std::max(1.0, ddq.norm())) << "state " << i << ": " << ddq_mj.transpose()
                                                                        << " vs " << ddq.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Gravity, MujocoDynamics, ::testing::Values(0.0, 9.81),
                         [](const auto& info) { return info.param == 0.0 ? "Off" : "On"; });

// Elbow-down inverse kinematics of the two-link arm, for a tip at p.
Vec2 inverse_kinematics(const ArmParameters& a, const Vec2& p) {
  const double l1 = a.lengths[0], l2 = a.lengths[1];
  const double c2 = (p.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const double q2 = -std::acos(c2);
  const double q1 = std::atan2(p[1], p[0]) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  return Vec2(q1, q2);
}

// The tip held in the wall by the torque that balances k_ex · penetration: MuJoCo's contact force
// (mj_contactForce) equals k_ex · penetration to 0.1 %, at several depths, configurations and
// stiffnesses, and stays so over 2000 steps. It is the steady state of MuJoCo's soft contact, which
// S = k_ex (1 − d) Â makes exact up to the solver's tolerance; the 0.1 % the issue asks for is loose.
TEST(MujocoContact, SteadyForceIsStiffnessTimesPenetration) {
  double worst = 0;
  for (const double k_ex : {200.0, 2000.0}) {
    for (const double gravity : {0.0, 9.81}) {
      Scenario sc = load_scenario_file(kScenario, {"wall.stiffness=[" + std::to_string(k_ex) + ", 0]",
                                                    "arm.gravity=" + std::to_string(gravity), "simulation.plant=mujoco"});
      MujocoModel P(sc);
      mjModel* m = P.model();
      mjData* d = P.data();
      const TwoLinkArm arm(sc.plant.arm);
      const double x0 = sc.plant.wall.rest_point[0];
      for (const double pen : {1e-3, 0.01, 0.09}) {
        for (const double y : {0.15, 0.3, 0.4}) {
          const Vec2 q = inverse_kinematics(sc.plant.arm, Vec2(x0 - pen, y));
          const Vec2 F_expected(k_ex * pen, 0.0);
          const Vec2 tau_hold = arm.gravity(q) - arm.jacobian(q).transpose() * F_expected;
          P.set_state(q, Vec2::Zero());
          d->ctrl[0] = tau_hold[0];
          d->ctrl[1] = tau_hold[1];
          mj_forward(m, d);
          ASSERT_TRUE(P.has_contact()) << "pen " << pen << ", y " << y;
          const double measured_pen = x0 - P.end_effector()[0];
          ASSERT_NEAR(measured_pen, pen, 1e-12);
          Vec2 F = P.contact_force();
          const double err = std::abs(F[0] - k_ex * pen) / (k_ex * pen);
          worst = std::max(worst, err);
          EXPECT_LT(err, 1e-3) << "k_ex " << k_ex << ", pen " << pen << ", y " << y << ": F_x = " << F[0];
          EXPECT_LT(std::abs(F[1]), 1e-9 * k_ex * pen);  // frictionless: along the normal +X_w only
          // Held: the joints do not accelerate (to the same relative precision as the force).
          EXPECT_LT(std::abs(d->qacc[0]) + std::abs(d->qacc[1]), 1e-3 * std::abs(F[0]));
          for (int i = 0; i < 2000; ++i) mj_step(m, d);
          mj_forward(m, d);
          F = P.contact_force();
          const double pen_now = x0 - P.end_effector()[0];
          EXPECT_LT(std::abs(F[0] - k_ex * pen_now) / (k_ex * pen_now), 1e-3) << "after 2000 steps";
          EXPECT_NEAR(pen_now, pen, 1e-3 * pen) << "the tip stays where it is held";
        }
      }
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::cout << "worst relative error of the steady contact force: " << worst << "\n";
}

// Only the tip and the wall can touch; the contact is frictionless (condim 1).
TEST(MujocoContact, OnlyTheTipTouchesTheWall) {
  const Scenario sc = load_scenario_file(kScenario, {"simulation.plant=mujoco"});
  MujocoModel P(sc);
  const mjModel* m = P.model();
  for (int g = 0; g < m->ngeom; ++g) {
    if (g == P.tip_geom() || g == P.wall_geom()) {
      EXPECT_EQ(m->geom_condim[g], 1);
      continue;
    }
    EXPECT_EQ(m->geom_contype[g], 0) << "geom " << g;
    EXPECT_EQ(m->geom_conaffinity[g], 0) << "geom " << g;
  }
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->nu, 2);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  EXPECT_EQ(m->opt.timestep, sc.mujoco.timestep);
  EXPECT_DOUBLE_EQ(m->geom_solref[2 * P.tip_geom()], -P.solref_stiffness());
  EXPECT_DOUBLE_EQ(P.solref_stiffness(), sc.plant.wall.stiffness[0] * (1 - kMujocoImpedance) * P.inverse_weight());
}

// The exported MJCF loads from a file through MuJoCo's own loader, into the same model.
TEST(MujocoExport, WrittenModelLoadsWithMujoco) {
  const Scenario sc = load_scenario_file(kScenario, {"arm.gravity=9.81", "simulation.mujoco_integrator=rk4"});
  const std::string xml = export_mjcf(sc);
  const fs::path dir = fs::temp_directory_path() / ("visforce_mjcf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "plant.xml";
  std::ofstream(file) << xml;
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.string().c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  MujocoModel P(sc);
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_DOUBLE_EQ(m->opt.gravity[1], -9.81);
  EXPECT_DOUBLE_EQ(m->body_mass[2], sc.plant.arm.masses[1]);
  EXPECT_DOUBLE_EQ(m->geom_solref[2 * P.wall_geom()], -P.solref_stiffness());
  EXPECT_EQ(m->body_invweight0[2 * P.tip_body()], P.inverse_weight());
  mj_deleteModel(m);
  fs::remove_all(dir);
}

}  // namespace
