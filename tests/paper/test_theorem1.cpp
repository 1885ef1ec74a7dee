// Theorem 1 on the paper's stability run (Sec. IV-A), and the dissipation equality behind
// Theorem 2 with a moving target and a disturbance (w ≠ 0).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/simulation.hpp"
#include "visforce/core/storage.hpp"
#include "visforce/core/visual_force_error.hpp"

namespace {

using namespace visforce;

struct Run {
  Scenario sc;
  SimulationResult r;
};

const Run& stability_run() {
  static const Run run = [] {
    Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml");
    const ClosedLoop loop = make_closed_loop(sc);
    SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
    return Run{sc, std::move(r)};
  }();
  return run;
}

// Checks V̇ (central differences of the sampled V) against rate(k) at interior samples k not next to
// a breakpoint. The central difference's truncation error is (Δt²/6) V''' = (Δt²/6) rate'' ≈
// |Δ²rate| / 6 with Δ² the second difference of the sampled rate; 2x that covers the O(Δt⁴) rest and
// the estimate's own error (measured ratio ≤ 1.09). The integrator adds an error ≲ 10 rtol max V to
// each V sample, i.e. 10 rtol max V / Δt to the difference.
struct RateCheck {
  double worst_rel = 0;  // largest |V̇ − rate| / |rate| where |rate| is well above the noise
  double noise = 0;
};
RateCheck check_storage_rate(const std::vector<LoopSample>& S, double rtol, const std::function<double(std::size_t)>& rate,
                          const std::vector<double>& breakpoints = {}) {
  const double dt = S[1].t - S[0].t;
  double V_max = 0;
  for (const LoopSample& x : S) V_max = std::max(V_max, x.V);
  const double noise = 10 * rtol * V_max / dt;
  double worst_rel = 0;
  for (std::size_t k = 2; k + 2 < S.size(); ++k) {
    bool near_break = false;
    for (const double b : breakpoints) near_break |= std::abs(S[k].t - b) < 1.5 * dt;
    if (near_break) continue;  // V̇ jumps at a breakpoint: no central difference across it
    const double dV = (S[k + 1].V - S[k - 1].V) / (2 * dt);
    const double truncation = std::abs(rate(k + 1) - 2 * rate(k) + rate(k - 1)) / 6;
    const double err = std::abs(dV - rate(k));
    EXPECT_LE(err, 2 * truncation + noise) << "t = " << S[k].t << ": V̇ = " << dV << ", rate = " << rate(k);
    if (std::abs(rate(k)) > 1e3 * noise) worst_rel = std::max(worst_rel, err / std::abs(rate(k)));
  }
  return {worst_rel, noise};
}

TEST(Theorem1, StorageNonIncreasing) {
  const auto& [sc, r] = stability_run();
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.samples.size(), 10001u);
  double max_rise = -INFINITY;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const double rise = r.samples[k].V - r.samples[k - 1].V;
    max_rise = std::max(max_rise, rise);
    // V̇ = −xᵀNᵀKNx ≤ 0 exactly; the computed V carries the integrator's relative error rtol = 1e-9
    // of the state, so allow 10 rtol of V, plus a floor 1e-20 far above the V ≈ 1e-26 at which
    // atol = 1e-12 on q̇ leaves only rounding noise (measured rises there ≈ 1e-26).
    EXPECT_LE(rise, 10 * sc.simulation.rtol * r.samples[k - 1].V + 1e-20) << "t = " << r.samples[k].t;
  }
  std::printf("[ measured ] V(0) = %.6g, V(T) = %.3g, max V[k] - V[k-1] = %.3g\n", r.samples.front().V,
              r.samples.back().V, max_rise);
}

TEST(Theorem1, StorageRateEqualsSupplyRate) {
  const auto& [sc, r] = stability_run();
  const auto& S = r.samples;
  // (27): V̇ = uᵀν = −xᵀNᵀKNx. First, the sampled uv is that quadratic form.
  const TwoLinkArm arm(sc.plant.arm);
  const Mat4 K = gain_matrix(sc.controller.K_xi, sc.controller.K_p);
  for (std::size_t k = 0; k < S.size(); k += 10) {
    const Mat4 N = passivity_output_matrix(arm.jacobian(S[k].q), sc.controller.K_Fc);
    Vec4 x;
    x << S[k].xi, S[k].s;
    const double form = -x.dot(N.transpose() * K * N * x);
    EXPECT_NEAR(S[k].uv, form, 1e-12 * std::abs(form) + 1e-300);  // rounding of the same products
  }
  const RateCheck c = check_storage_rate(S, sc.simulation.rtol, [&](std::size_t k) { return S[k].uv; });
  std::printf("[ measured ] max |V̇ − uᵀν| / |uᵀν| = %.3g (central differences, Δt = 1 ms)\n", c.worst_rel);
}

TEST(Theorem1, ErrorsConverge) {
  const auto& [sc, r] = stability_run();
  const LoopSample& first = r.samples.front();
  const LoopSample& last = r.samples.back();
  // Thresholds: 1e-6 N or px for s and 1e-6 rad/s for ξ are ≤ 3e-9 of the initial |s| = 310 px and
  // ≤ 3e-8 of |ξ(0)| = 45 rad/s, so a loop that stalls or converges with a rate below ~2/s fails;
  // and they are ~1e4 above what atol = 1e-12 lets the integrator resolve (s ≈ 1e-11 at t = 10).
  EXPECT_LT(last.s.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(last.xi.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(last.dq.cwiseAbs().maxCoeff(), 1e-6);  // q̇ = ξ + u_d → 0 (Control problem)
  EXPECT_GT(first.s.cwiseAbs().maxCoeff(), 300.0);
  EXPECT_GT(first.xi.cwiseAbs().maxCoeff(), 40.0);  // ξ(0) ≠ 0 (loose end 1)
  std::printf("[ measured ] final |s| = %.3g, |ξ| = %.3g, |q̇| = %.3g (∞-norms), F_x = %.15g N\n",
              last.s.cwiseAbs().maxCoeff(), last.xi.cwiseAbs().maxCoeff(), last.dq.cwiseAbs().maxCoeff(), last.F[0]);
}

TEST(Theorem1, PassivityResidualSmall) {
  const auto& [sc, r] = stability_run();
  const double V0 = r.samples.front().V, VT = r.samples.back().V, supply = r.final_state[kSupplyIntegral];
  ASSERT_EQ(r.final_time, 10.0);
  const double residual = VT - V0 - supply;
  // ∫uᵀν is a state of the ODE with rtol 1e-9 on its size ~V(0): 10 rtol V(0).
  EXPECT_LE(std::abs(residual), 1e-8 * V0);
  EXPECT_NEAR(supply, -V0, 1e-8 * V0);  // V(T) ≈ 0: everything was dissipated
  std::printf("[ measured ] passivity residual = %.3g (%.3g of V(0) = %.6g)\n", residual, residual / V0, V0);
}

TEST(Theorem1, DissipationEqualityWithMovingTarget) {
  // paper_l2_gain_a, target velocity known, plus a disturbance and a target velocity normal to the
  // wall. From (17)-(19): Mξ̇ = −Cξ + J_pᵀK_Fc s + u_ξ + J_pᵀd and ṡ = −K_xy J_p q̇ + K_o ṗ_wo, so
  // V̇ = uᵀν + ξᵀJ_pᵀd + sᵀK_Fc K_xy⁻¹K_o ṗ_wo.
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml",
                                         {"target.velocity=[0.02, 0.05]", "disturbance.force=[0.5, -0.3]",
                                          "disturbance.interval=[0.5, 3.0]", "simulation.duration=4"});
  ASSERT_EQ(sc.controller.target_velocity, TargetVelocity::known);
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
  ASSERT_EQ(r.status, RunStatus::ok);
  const auto& S = r.samples;
  const TwoLinkArm& arm = loop.plant().arm();
  const Mat2 KFc = sc.controller.K_Fc.asDiagonal();
  const Mat2 gain = KFc * K_xy(sc.plant.wall.stiffness[0], loop.plant().camera().scale()).inverse() *
                    K_o(loop.plant().camera().scale());
  double max_w_term = 0;
  auto rate = [&](std::size_t k) {
    const double w_term = S[k].xi.dot(arm.jacobian(S[k].q).transpose() * S[k].d) + S[k].s.dot(gain * S[k].dp_wo);
    max_w_term = std::max(max_w_term, std::abs(w_term));
    return S[k].uv + w_term;
  };
  const RateCheck c = check_storage_rate(S, sc.simulation.rtol, rate, {0.5, 2.0, 3.0});
  // Not vacuous: the w-terms are much larger than the noise floor of the check.
  EXPECT_GT(max_w_term, 1e3 * c.noise);
  std::printf("[ measured ] max |V̇ − (uᵀν + w-terms)| / |rate| = %.3g, max |w-terms| = %.3g, noise floor %.3g\n",
              c.worst_rel, max_w_term, c.noise);
}

}  // namespace
