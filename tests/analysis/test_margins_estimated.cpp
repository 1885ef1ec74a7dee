// The estimated loop's linearisation and monodromy (analysis/margins.hpp, target_velocity:
// estimated) against closed forms of the measurement and the law, against the sampled loop the
// observer reduces to, and against the simulation of the nonlinear estimated sampled loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "visforce/analysis/margins.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "margin_runs.hpp"

namespace {

using namespace visforce;
using visforce::test::energy;
using visforce::test::max_abs;
using visforce::test::perturbed;

// camera_30hz (Gain A, 1 kHz, 30 Hz, 33 ms) with the observer; `depth`: observer.depth [m]
// (the true z_wo is 0.5 m), none for the true one.
Scenario estimated(const std::string& image, std::optional<double> depth = std::nullopt, const std::string& model = "cv") {
  std::vector<std::string> sets{"controller.target_velocity=estimated", "controller.image=" + image,
                                "controller.observer.model=" + model};
  if (depth) sets.push_back("controller.observer.depth=" + std::to_string(*depth));
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml", sets);
}


// The measurement p_wo,y = p_wc,y(q) + (ẑ/λ) c_y with the true image c_y = (λ/z)(p_wo,y − p_wc,y)
// (4), (7) is p_wc,y + (ẑ/z)(p_wo,y − p_wc,y): its gradient in q is (1 − ẑ/z) times the row y of
// J_p, and zero in q̇.
TEST(EstimatedLinearisation, MeasurementCouplingIsTheDepthError) {
  for (const double depth : {0.35, 0.5, 0.65}) {
    const Scenario sc = estimated("predicted", depth);
    const SampledLinearisation lin = linearise_sampled_loop(sc);
    ASSERT_TRUE(lin.observer);
    ArmData a;
    TwoLinkArm(sc.plant.arm).compute(lin.x_star.q, Vec2::Zero(), a);
    Eigen::Matrix<double, 1, 4> expected;
    expected << (1 - depth / 0.5) * a.J_p.row(1), 0.0, 0.0;
    // Central differences of a function of scale 0.4 m with steps of 1e-6 rad: rounding of about
    // 1e-16 · 0.4 / 1e-6 = 4e-11 m/rad; 1e-9 leaves room for the image's round trip through R(θ).
    EXPECT_LT(max_abs(lin.observer->C_m - expected), 1e-9) << "depth " << depth;
    EXPECT_NEAR(lin.observer->p_hat, lin.x_star.p_wo[1], 1e-15) << "c_dy = 0: the measurement is the target";
  }
}

// The law's partials at x* (q̇ = 0, s = 0): with image predicted s_2 = (λ/ẑ)(p̂_y − p_wc,y), so
// ∂τ/∂p̂_y = (λ/ẑ) ∂τ/∂s_2 = (λ/ẑ) G_c of the frame loop; ṗ̂_y enters only ṡ_2 = (λ/ẑ) ṗ̂_y in
// M u̇_d, so ∂τ/∂ṗ̂_y = M K_p J_pᵀ K_Fc (0, λ/ẑ) (19), (26).
TEST(EstimatedLinearisation, TorquePartialsAreTheLawsClosedForm) {
  const double depth = 0.45, scale = 1000.0 / depth;
  const SampledLinearisation predicted = linearise_sampled_loop(estimated("predicted", depth));
  const SampledLinearisation frame = linearise_sampled_loop(estimated("frame", depth));
  ASSERT_TRUE(predicted.observer && frame.observer);
  const Scenario sc = estimated("frame", depth);
  ArmData a;
  TwoLinkArm(sc.controller.arm).compute(predicted.x_star.q, Vec2::Zero(), a);
  const Vec2 G_v = a.M * sc.controller.K_p.cwiseProduct(a.J_p.transpose() * Vec2(0.0, sc.controller.K_Fc[1] * scale));
  // Torques of about 1e3 N m per m: the differences' relative 1e-10 is 1e-7 absolute; 1e-6.
  EXPECT_LT(max_abs(predicted.observer->G_p - scale * frame.G_c), 1e-6 * max_abs(predicted.observer->G_p));
  EXPECT_LT(max_abs(predicted.observer->G_v - G_v), 1e-6 * max_abs(G_v));
  EXPECT_LT(max_abs(frame.observer->G_v - G_v), 1e-6 * max_abs(G_v));
  EXPECT_EQ(max_abs(frame.observer->G_p), 0.0) << "the frame loop's s_2 is the frame's";
  EXPECT_EQ(max_abs(predicted.G_c), 0.0) << "the predicted loop does not use the frame's c_y";
}

// With the true depth a frame measures the target alone (C_m = 0 to rounding): nothing drives the
// observer, and with image predicted the law sees s_2 = (λ/z)(p_wo,y − p_wc,y(q_k)), the image at
// the tick. Locally that is the frame loop with the camera at the control rate and no latency,
// whatever the camera's latency, beside the observer's own, faster, modes.
TEST(EstimatedMonodromy, PredictedWithTheTrueDepthIsTheLoopWithoutCameraDelay) {
  const Scenario sc = estimated("predicted");
  const SampledLinearisation lin = linearise_sampled_loop(sc);
  SensingOptions at_tick = *sc.sensing;
  at_tick.camera.rate = at_tick.control_rate;
  at_tick.camera.latency = 0;
  const Scenario unknown = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml",
                                              {"controller.target_velocity=unknown"});
  const Monodromy one_tick = monodromy(linearise_sampled_loop(unknown), at_tick);
  ASSERT_EQ(one_tick.Phi.rows(), 4) << "δq, δq̇ alone: no frame in flight, no force filter";
  Eigen::Matrix4d over_period = Eigen::Matrix4d::Identity();
  for (int k = 0; k < 100; ++k) over_period = one_tick.Phi * over_period;  // P = 0.1 s: 100 ticks
  for (const double latency : {0.0, 0.033, 0.1, 0.3}) {
    SensingOptions s = *sc.sensing;
    s.camera.latency = latency;
    const Monodromy m = monodromy(lin, s);
    // δx → δx over the period. Two central-difference linearisations by different paths (the
    // predicted image's G_x against G_x + G_c C_c of the frame's), each to about 1e-10 relative,
    // through 100 steps of a contracting map: 1e-8 of |Φ| (2.2e-10 measured).
    EXPECT_LT(max_abs(m.Phi.topLeftCorner(4, 4) - over_period), 1e-8 * max_abs(over_period)) << "latency " << latency;
    // ρ: the plant's mode. The eigensolver meets the frames' and posteriors' shift, a nilpotent
    // block whose eigenvalues it perturbs to about (ε |Φ|)^(1/k), and this non-normal Φ (|Φ| about
    // 2e3) costs the dominant eigenvalue a few 1e-7 of itself (3.8e-7 measured at 0.3 s): 1e-6.
    EXPECT_NEAR(m.rho, one_tick.rho > 0 ? std::pow(one_tick.rho, 100) : 0.0, 1e-6 * m.rho) << "latency " << latency;
  }
  const Margin margin = camera_delay_margin(lin, *sc.sensing, 0.5);
  EXPECT_FALSE(margin.value);
  EXPECT_NE(margin.reason.find("stable for every camera latency up to 0.5 s"), std::string::npos) << margin.reason;
}

// With the true depth and image frame the observer's ṗ̂_wo enters ṡ but nothing drives it: locally
// the loop is the `unknown` one, whose ρ the observer's faster modes leave as it is.
TEST(EstimatedMonodromy, FrameWithTheTrueDepthIsTheUnknownLoop) {
  const Scenario unknown = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml",
                                              {"controller.target_velocity=unknown"});
  const SampledLinearisation a = linearise_sampled_loop(unknown), b = linearise_sampled_loop(estimated("frame"));
  EXPECT_FALSE(a.observer);
  for (const double latency : {0.0, 0.033, 0.1}) {
    SensingOptions s = *unknown.sensing;
    s.camera.latency = latency;
    // As above: the coupling moves ρ by far less than 1e-9.
    EXPECT_NEAR(monodromy(b, s).rho, monodromy(a, s).rho, 1e-9) << "latency " << latency;
  }
}

SimulationResult simulate(const Scenario& sc) {
  return simulate_sampled(make_closed_loop(sc), initial_state(sc), sc.simulation, *sc.sensing);
}

// x* with p̂_wo* = p_wo(q*, f*) is a fixed point of the nonlinear estimated loop, wrong depth and all.
TEST(EstimatedMonodromy, EquilibriumIsAFixedPointOfTheEstimatedLoop) {
  const Scenario sc = perturbed(estimated("predicted", 0.65), 0.033, 0.0, 1.0);
  const SimulationResult r = simulate(sc);
  ASSERT_EQ(r.status, RunStatus::ok);
  double worst = 0;
  for (const LoopSample& s : r.samples) worst = std::max({worst, (s.q - sc.q0).cwiseAbs().maxCoeff(), s.dq.cwiseAbs().maxCoeff()});
  // As for the loop without observer: s is zero to the rounding of p_wc* and of the measurement.
  EXPECT_LT(worst, 1e-12);
}

// The nonlinear estimated + predicted loop with observer.depth 30 % too large (0.65 m), 1e-4 rad
// off x*, at a latency 0.1 ms inside the last stable interval and 0.1 ms inside the first unstable
// one: it converges below the margin and diverges above it, at the exponential rate ln ρ / P. Both
// motion models: cv's posterior (p, ṗ), ca's (p, ṗ, p̈), whose margin is 30.33 ms.
TEST(EstimatedMonodromy, PredictsTheSimulatedGrowthAtTheDelayMargin) {
  for (const std::string model : {"cv", "ca"}) {
    // q = 1, not the default: its margins at ẑ = 0.65 m (63.67 ms cv, 30.33 ms ca) are measured
    // here to 1e-7 (cv) and 0.64 % (ca). At the default (159.3 ms, 64.33 ms) the growth 1e-4 s on
    // either side of the margin is slower (|log ρ|/P about 0.03 1/s) than what 2 s windows 18 s
    // apart resolve against the other modes: measured −0.062 against −0.027 1/s (cv).
    Scenario base = estimated("predicted", 0.65, model);
    base.controller.observer.process_noise = 1.0;
    const SampledLinearisation lin = linearise_sampled_loop(base);
    const Margin margin = camera_delay_margin(lin, *base.sensing, 0.5);
    ASSERT_TRUE(margin.value) << margin.reason;
    for (const double latency : {*margin.value - 1e-4, *margin.value + 1e-4}) {
      SensingOptions s = *base.sensing;
      s.camera.latency = latency;
      const Monodromy m = monodromy(lin, s);
      const double predicted = std::log(m.rho) / m.period.period;
      const Scenario sc = perturbed(base, latency, 1e-4, 24.0);
      const SimulationResult r = simulate(sc);
      ASSERT_EQ(r.status, RunStatus::ok) << model << ", latency " << latency;
      // Windows of 2 s after the start-up (frame 0 in use and the filter's gain still settling, a
      // dozen frames) has died out.
      const double window = 2.0, t1 = 6.0, t2 = 24.0;
      const Vec2 q_star = sc.q0 - Vec2(1e-4, 0);
      const double measured =
          std::log(energy(r, q_star, t2, window) / energy(r, q_star, t1, window)) / (2 * (t2 - t1));
      EXPECT_EQ(latency < *margin.value, m.rho < 1.0) << model;
      EXPECT_EQ(m.rho < 1.0, measured < 0.0) << model << ": converges exactly when rho < 1";
      // 1 %, as for the loop without observer: the deviation's second-order terms (1e-4 rad growing
      // to 3e-4) and the windows' ripple of the faster modes left after 6 s stay below it (measured:
      // cv 1e-7 relative on either side; ca 0.64 % below the margin, 4e-5 above).
      EXPECT_NEAR(measured, predicted, 0.01 * std::abs(predicted))
          << model << ", latency " << latency << ", rho " << m.rho;
    }
  }
}

// Far from the margin, the same loop at 33 ms (ρ about 0.42) returns to x* to rounding, and at
// 100 ms (ρ about 1.15: 1.4 1/s) diverges, |q̇| passing sensing.divergence_rate within 12 s.
TEST(EstimatedMonodromy, ConvergesWhereRhoIsBelowOneAndDivergesAbove) {
  const Scenario base = estimated("predicted", 0.65);
  const SampledLinearisation lin = linearise_sampled_loop(base);
  for (const double latency : {0.033, 0.1}) {
    SensingOptions s = *base.sensing;
    s.camera.latency = latency;
    const double rho = monodromy(lin, s).rho;
    const Scenario sc = perturbed(base, latency, 1e-4, 12.0);
    const SimulationResult r = simulate(sc);
    const Vec2 q_star = sc.q0 - Vec2(1e-4, 0);
    if (rho < 1) {
      ASSERT_EQ(r.status, RunStatus::ok);
      // 1e-4 ρ^(12 s / P) is 1e-49 rad: what is left is x*'s own rounding (1e-12 as a fixed point).
      EXPECT_LT((r.samples.back().q - q_star).norm(), 1e-10) << "latency " << latency << ", rho " << rho;
    } else {
      EXPECT_EQ(r.status, RunStatus::failed) << "latency " << latency << ", rho " << rho;
      ASSERT_FALSE(r.events.empty());
      EXPECT_EQ(r.events.back().kind, EventKind::diverged);
    }
  }
}

}  // namespace
